<!-- One run of the haptic determinism test (haptic_identical_test.py starts it twice with the same
     arguments): launch/haptic.launch (default: hexarotor, wall, scripted hand, lockstep, default
     seeded noise) with the lockstep recorder writing the loop's and the hand's messages to `bag`
     until stop_after. -->
<launch>
  <arg name="bag"/>
  <arg name="stats_file"/>
  <arg name="stop_after" default="9.0"/>
  <arg name="vehicle" default="hexarotor_tilted"/>
  <arg name="ns" default="$(eval {'hexarotor_tilted': 'hex', 'crazyflie_x': 'quad'}[vehicle])"/>
  <include file="$(find aerial_phri)/launch/haptic.launch">
    <arg name="report" value="false"/>
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="recorder" value="true"/>
    <arg name="stats_file" value="$(arg stats_file)"/>
    <arg name="stop_after" value="$(eval float(arg('stop_after')) + 0.1)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="recorder" ns="$(arg ns)"
        args="load aerial_phri/lockstep_recorder /haptic_manager" output="screen">
    <param name="bag" value="$(arg bag)"/>
    <param name="stop_after" value="$(arg stop_after)"/>
    <rosparam>
      topics: [odometry, motor_speed/command, haptic/wrench_desired, hand/pose, hand/wrench]
    </rosparam>
  </node>
</launch>
