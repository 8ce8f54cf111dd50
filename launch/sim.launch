<launch>
  <!-- The ODE simulator for one chosen vehicle, headless. Examples:
         roslaunch aerial_phri sim.launch                               (hexarotor on the ground, real time)
         roslaunch aerial_phri sim.launch vehicle:=crazyflie_x ns:=quad z:=1 rotors:=hover
         roslaunch aerial_phri sim.launch lockstep:=true participant:=controller   (awaits a controller)
       then e.g.  rostopic pub -1 /hex/push aerial_phri/Push '{force: {x: 5.0}, duration: 0.5}'
       With manager:=<name> the simulator is loaded as a nodelet into that manager. -->
  <arg name="vehicle" default="hexarotor_tilted" doc="urdf/VEHICLE.urdf"/>
  <arg name="ns" default="hex" doc="vehicle namespace"/>
  <arg name="x" default="0"/> <arg name="y" default="0"/> <arg name="z" default="0"/>
  <arg name="yaw" default="0"/>
  <arg name="rotors" default="[]" doc="initial rotor speeds: [] (stopped), hover, or a list in rad/s"/>
  <arg name="lockstep" default="false"/>
  <arg name="participant" default="" doc="name of the participant answering on motor_speed/command (lockstep)"/>
  <arg name="participant_node" default=""
       doc="its publisher node name, e.g. /flight_manager for a nodelet in that manager; empty = any publisher"/>
  <arg name="noise" default="true"/>
  <arg name="gravity" default="9.81"/>
  <arg name="control_rate" default="500"/>
  <arg name="physics_rate" default="1000"/>
  <arg name="manager" default="" doc="nodelet manager to load into; empty = own process"/>
  <arg name="state_publisher" default="false" doc="robot_state_publisher for the rotor links"/>

  <!-- Parse-time checks (a bad value stops roslaunch with exit 1 and the valid values listed). -->
  <include file="$(find aerial_phri)/launch/include/validate_args.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="rotors" value="$(arg rotors)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="require_ns" value="true"/>
    <arg name="booleans" value="lockstep=$(arg lockstep) noise=$(arg noise) state_publisher=$(arg state_publisher)"/>
    <arg name="positive" value="control_rate=$(arg control_rate) physics_rate=$(arg physics_rate)"/>
  </include>

  <param name="/use_sim_time" value="true"/>
  <arg name="participant_node_yaml" value="$(eval '' if participant_node == '' else ', node: ' + participant_node)"/>
  <arg name="participants" if="$(eval participant != '')"
       value="[{name: $(arg participant), topic: motor_speed/command, required: true $(arg participant_node_yaml)}]"/>
  <arg name="participants" value="[]" if="$(eval participant == '')"/>
  <arg name="rotors_yaml" value="initial_rotor_speeds: $(arg rotors)," if="$(eval rotors != '[]')"/>
  <arg name="rotors_yaml" value="" if="$(eval rotors == '[]')"/>

  <!-- One node element for both forms (the parameters are written once): its own process, or a
       nodelet loaded into $(arg manager). -->
  <arg name="sim_pkg" value="$(eval 'aerial_phri' if manager == '' else 'nodelet')"/>
  <arg name="sim_type" value="$(eval 'multirotor_sim' if manager == '' else 'nodelet')"/>
  <arg name="sim_args" value="$(eval '' if manager == '' else 'load aerial_phri/multirotor_sim ' + manager)"/>
  <node pkg="$(arg sim_pkg)" type="$(arg sim_type)" name="multirotor_sim" args="$(arg sim_args)"
        output="screen" required="true" clear_params="true">
    <rosparam command="load" file="$(find aerial_phri)/config/sim.yaml"/>
    <rosparam subst_value="true">
      lockstep: $(arg lockstep)
      noise: $(arg noise)
      gravity: $(arg gravity)
      control_rate: $(arg control_rate)
      physics_rate: $(arg physics_rate)
      vehicles:
        - {name: $(arg ns), urdf: $(find aerial_phri)/urdf/$(arg vehicle).urdf, $(arg rotors_yaml)
           initial_position: [$(arg x), $(arg y), $(arg z)], initial_rpy: [0, 0, $(arg yaw)],
           participants: $(arg participants)}
    </rosparam>
  </node>

  <node if="$(arg state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher" ns="$(arg ns)" clear_params="true">
    <param name="robot_description" textfile="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
    <param name="tf_prefix" value="$(arg ns)"/>  <!-- Debian's robot_state_publisher 1.15.2: tf_prefix, not frame_prefix -->
  </node>
</launch>
