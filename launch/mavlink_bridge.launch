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
  <!-- Precedence (docs/mavlink_bridge.md "Parameters"): an argument given on the command line
       wins over the config file; the config file wins over the node's built-in defaults (which
       equal config/mavlink_bridge.yaml). These arguments are empty unless given, and an empty one
       sets nothing, so config:=my_board.yaml is used as written. -->
  <arg name="transport" default="" doc="udp | serial (empty: the config file's)"/>
  <arg name="bind_address" default="" doc="(empty: the config file's udp/bind_address)"/>
  <arg name="bind_port" default="" doc="(empty: the config file's udp/bind_port)"/>
  <arg name="remote_address" default="" doc="(empty: the config file's udp/remote_address)"/>
  <arg name="remote_port" default="" doc="0: answer the address the board sends from (empty: the config file's)"/>
  <arg name="device" default="" doc="(empty: the config file's serial/device)"/>
  <arg name="baud" default="" doc="(empty: the config file's serial/baud)"/>
  <arg name="command_level" default="" doc="motor | attitude (empty: the config file's)"/>
  <arg name="signing_key_file" default="" doc="MAVLink 2 signing key, mode 0600 (empty: the config file's signing/key_file)"/>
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
    <arg name="transport" value="$(eval transport or 'udp')"/>
    <arg name="command_level" value="$(eval command_level or 'motor')"/>
    <arg name="booleans" value="controller=$(arg controller) use_sim_time=$(arg use_sim_time)"/>
    <arg name="positive" value="$(eval ' '.join([k + '=' + str(v) for k, v in [('bind_port', bind_port), ('baud', baud)] if str(v) != ''] + ['model_scale=' + str(model_scale)]))"/>
  </include>
  <!-- remote_port may be 0 (learn the board's address), so it is checked here: an integer in [0, 65535]. -->
  <arg name="check_remote_port" value="$(eval str(remote_port) == '' or (str(remote_port).isdigit() and 0 &lt;= int(remote_port) &lt;= 65535) or {}['remote_port:=%s is not valid; valid: an integer in [0, 65535] (0: answer the address the board sends from)' % remote_port])"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" clear_params="true">
    <param name="num_worker_threads" value="4"/>
  </node>

  <group ns="$(arg ns)">
    <node pkg="nodelet" type="nodelet" name="mavlink_bridge"
          args="load aerial_phri/mavlink_bridge /$(arg manager)" output="screen" required="true" clear_params="true">
      <rosparam command="load" file="$(arg config)"/>
      <!-- After the file: a given argument overrides it; an empty one leaves the file's value. -->
      <param if="$(eval transport != '')" name="transport" type="str" value="$(arg transport)"/>
      <param if="$(eval bind_address != '')" name="udp/bind_address" type="str" value="$(arg bind_address)"/>
      <param if="$(eval str(bind_port) != '')" name="udp/bind_port" type="int" value="$(arg bind_port)"/>
      <param if="$(eval remote_address != '')" name="udp/remote_address" type="str" value="$(arg remote_address)"/>
      <param if="$(eval str(remote_port) != '')" name="udp/remote_port" type="int" value="$(arg remote_port)"/>
      <param if="$(eval device != '')" name="serial/device" type="str" value="$(arg device)"/>
      <param if="$(eval str(baud) != '')" name="serial/baud" type="int" value="$(arg baud)"/>
      <param if="$(eval command_level != '')" name="command_level" type="str" value="$(arg command_level)"/>
      <param if="$(eval signing_key_file != '')" name="signing/key_file" type="str" value="$(arg signing_key_file)"/>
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
