<!-- Fly a Crazyflie 2.x: the controller (and, optionally, the trajectory player) with the
     crazyflie_bridge in place of the simulator, on the wall clock.
       roslaunch aerial_phri crazyflie_bridge.launch uri:=radio://0/80/2M/E7E7E7E7E7
       roslaunch aerial_phri crazyflie_bridge.launch uri:=udp://127.0.0.1:19850 controller:=false
     then: rosservice call /cf/crazyflie_bridge/arm true; rosservice call /cf/controller/takeoff;
     emergency stop: rosservice call /cf/crazyflie_bridge/emergency_stop.
     docs/crazyflie_bridge.md. Values: the config file (config:=) wins over the defaults; an
     argument given on the command line (non-empty) wins over the file. -->
<launch>
  <arg name="ns" default="cf"/>
  <arg name="vehicle" default="crazyflie_x"/>
  <arg name="law" default="cascaded_pid"/>
  <arg name="config" default="$(find aerial_phri)/config/crazyflie_bridge.yaml"/>
  <arg name="uri" default="" doc="overrides the config's uri (radio://... | udp://...)"/>
  <arg name="command_level" default="" doc="overrides the config's: attitude | motor (bench only)"/>
  <arg name="arm_on_connect" default="" doc="overrides the config's: true | false"/>
  <arg name="controller" default="true"/>
  <arg name="timeline" default="" doc="plays config/timeline_NAME.yaml (empty: none)"/>
  <arg name="timeline_file" default="$(eval '' if timeline == '' else find('aerial_phri') + '/config/timeline_' + timeline + '.yaml')"/>
  <arg name="model_scale" default="1.0" doc="controller's model mass and inertia vs the URDF"/>
  <arg name="use_sim_time" default="false" doc="true only for a Crazyflie on the ROS clock (the fake with the simulator)"/>
  <arg name="stamps" default="" doc="overrides the config's: synced | board | arrival"/>
  <arg name="manager" default="crazyflie_manager"/>

  <!-- Parse-time checks (a bad value stops roslaunch with exit 1 and the valid values listed). -->
  <include file="$(find aerial_phri)/launch/include/validate_args.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(eval law if controller else '')"/>
    <arg name="timeline" value="$(eval timeline if timeline_file.endswith('/config/timeline_' + timeline + '.yaml') else '')"/>
    <arg name="command_level" value="$(eval command_level if command_level != '' else 'attitude')"/>
    <arg name="booleans" value="controller=$(arg controller) use_sim_time=$(arg use_sim_time)"/>
    <arg name="positive" value="model_scale=$(arg model_scale)"/>
  </include>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <group ns="$(arg ns)">
    <node pkg="aerial_phri" type="crazyflie_bridge" name="crazyflie_bridge" output="screen" required="true" clear_params="true">
      <rosparam command="load" file="$(arg config)"/>
      <param if="$(eval uri != '')" name="uri" value="$(arg uri)"/>
      <param if="$(eval command_level != '')" name="command_level" value="$(arg command_level)"/>
      <param if="$(eval arm_on_connect != '')" name="arm_on_connect" value="$(arg arm_on_connect)"/>
      <param if="$(eval stamps != '')" name="stamps" value="$(arg stamps)"/>
    </node>
  </group>
  <node if="$(arg controller)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" clear_params="true">
    <param name="num_worker_threads" value="4"/>
  </node>
  <group ns="$(arg ns)" if="$(arg controller)">
    <node pkg="nodelet" type="nodelet" name="controller"
          args="load aerial_phri/multirotor_controller /$(arg manager)" output="screen" required="true" clear_params="true">
      <param name="law" value="$(arg law)"/>
      <param name="urdf" value="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
      <param name="model_mass_scale" value="$(arg model_scale)"/>
      <param name="model_inertia_scale" value="$(arg model_scale)"/>
      <param name="publish_attitude_thrust" value="true"/>
      <!-- The Crazyflie's log blocks run at 100 Hz: states 10 ms apart. -->
      <param name="max_state_step" value="0.012"/>
      <rosparam command="load" file="$(find aerial_phri)/config/$(arg vehicle)_$(arg law).yaml"/>
      <remap from="reference" to="reference/nominal"/>
    </node>
    <node if="$(eval timeline_file != '')" pkg="nodelet" type="nodelet" name="trajectory"
          args="load aerial_phri/trajectory /$(arg manager)" output="screen" clear_params="true">
      <param name="timeline" value="$(arg timeline_file)"/>
    </node>
  </group>
</launch>
