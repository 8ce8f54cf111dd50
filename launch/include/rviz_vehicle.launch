<!-- What rviz needs of one vehicle (included by the scenario launch files when rviz:=true; not a
     scenario of its own): its URDF as <ns>/robot_description, robot_state_publisher turning the
     simulator's joint_states (rotor angles) into tf <ns>/base_link -> <ns>/rotor_i (tf_prefix
     <ns>/, so one URDF serves every namespace; the simulator publishes world -> <ns>/base_link),
     and rviz_helper.py (the references as poses, the path flown). -->
<launch>
  <arg name="ns"/>
  <arg name="vehicle"/>
  <group ns="$(arg ns)">
    <param name="robot_description" textfile="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"
          clear_params="true">
      <!-- Debian's robot_state_publisher (1.15.2) prefixes with tf_prefix (frame_prefix is ROS 2) -->
      <!-- the vehicle's full namespace without its leading / (ROS_NAMESPACE=lab: lab/hex), as the
           simulator names <ns>/base_link -->
      <param name="tf_prefix" value="$(eval '/'.join([p for p in (optenv('ROS_NAMESPACE', '') + '/' + ns).split('/') if p]))"/>
      <param name="publish_frequency" value="30.0"/>
    </node>
    <node pkg="aerial_phri" type="rviz_helper.py" name="rviz_helper" clear_params="true"
          launch-prefix="/usr/bin/python3"/>
  </group>
</launch>
