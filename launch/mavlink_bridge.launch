<!-- Fly a real flight board: the controller (and, optionally, the trajectory player) with the
     MAVLink bridge in place of the simulator, in one nodelet manager, on the wall clock.
       roslaunch aerial_phri mavlink_bridge.launch transport:=serial device:=/dev/ttyUSB0 baud:=921600
       roslaunch aerial_phri mavlink_bridge.launch controller:=false     # bridge alone (inspect topics)
     docs/mavlink_bridge.md: board setup, firmware versions, command levels, what does not work. -->
<launch>
  <arg name="ns" default="hex"/>
  <arg name="vehicle" default="hexarotor_tilted"/>
  <arg name="law" default="feedback_linearization"/>
  <arg name="config" default="$(find aerial_phri)/config/mavlink_bridge.yaml"/>
  <arg name="transport" default="udp"/>
  <arg name="bind_address" default="127.0.0.1"/>
  <arg name="bind_port" default="14540"/>
  <arg name="remote_address" default="127.0.0.1"/>
  <arg name="remote_port" default="14580"/>
  <arg name="device" default="/dev/ttyACM0"/>
  <arg name="baud" default="921600"/>
  <arg name="command_level" default="motor" doc="motor | attitude"/>
  <arg name="controller" default="true"/>
  <arg name="timeline" default="" doc="plays config/timeline_NAME.yaml (empty: none)"/>
  <arg name="timeline_file" default="$(eval '' if timeline == '' else find('aerial_phri') + '/config/timeline_' + timeline + '.yaml')"
       doc="path of a timeline YAML (overrides timeline)"/>
  <arg name="model_scale" default="1.0" doc="controller's model mass and inertia vs the URDF"/>
  <arg name="use_sim_time" default="false" doc="true only for a board on the ROS clock (simulator behind MAVLink)"/>
  <arg name="manager" default="board_manager"/>

  <!-- Parse-time checks (a bad value stops roslaunch with exit 1 and the valid values listed). -->
  <include file="$(find aerial_phri)/launch/include/validate_args.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(eval law if controller else '')"/>
    <arg name="timeline" value="$(eval timeline if timeline_file.endswith('/config/timeline_' + timeline + '.yaml') else '')"/>
    <arg name="transport" value="$(arg transport)"/>
    <arg name="command_level" value="$(arg command_level)"/>
    <arg name="booleans" value="controller=$(arg controller) use_sim_time=$(arg use_sim_time)"/>
    <arg name="positive" value="bind_port=$(arg bind_port) remote_port=$(arg remote_port) baud=$(arg baud) model_scale=$(arg model_scale)"/>
  </include>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" clear_params="true">
    <param name="num_worker_threads" value="4"/>
  </node>

  <group ns="$(arg ns)">
    <node pkg="nodelet" type="nodelet" name="mavlink_bridge"
          args="load aerial_phri/mavlink_bridge /$(arg manager)" output="screen" required="true" clear_params="true">
      <rosparam command="load" file="$(arg config)"/>
      <param name="transport" value="$(arg transport)"/>
      <param name="udp/bind_address" value="$(arg bind_address)"/>
      <param name="udp/bind_port" value="$(arg bind_port)"/>
      <param name="udp/remote_address" value="$(arg remote_address)"/>
      <param name="udp/remote_port" value="$(arg remote_port)"/>
      <param name="serial/device" value="$(arg device)"/>
      <param name="serial/baud" value="$(arg baud)"/>
      <param name="command_level" value="$(arg command_level)"/>
    </node>
    <node if="$(arg controller)" pkg="nodelet" type="nodelet" name="controller"
          args="load aerial_phri/multirotor_controller /$(arg manager)" output="screen" required="true" clear_params="true">
      <param name="law" value="$(arg law)"/>
      <param name="urdf" value="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
      <param name="model_mass_scale" value="$(arg model_scale)"/>
      <param name="model_inertia_scale" value="$(arg model_scale)"/>
      <rosparam command="load" file="$(find aerial_phri)/config/$(arg vehicle)_$(arg law).yaml"/>
      <remap from="reference" to="reference/nominal"/>
    </node>
    <node if="$(eval timeline_file != '')" pkg="nodelet" type="nodelet" name="trajectory"
          args="load aerial_phri/trajectory /$(arg manager)" output="screen" clear_params="true">
      <param name="timeline" value="$(arg timeline_file)"/>
    </node>
  </group>
</launch>
