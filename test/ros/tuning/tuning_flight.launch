<!-- One run of the live-tuning determinism rostest (live_tuning_identical_test.py starts it twice):
     the interaction flight of the rostests (hexarotor_tilted, super_twisting, momentum observer,
     admittance, disturbance feedback, models 10 % light, seeded noise, lockstep), with the test
     node as its `recorder` participant. -->
<launch>
  <include file="$(find aerial_phri)/test/ros/interaction/interaction_common.launch">
    <arg name="vehicle" value="hexarotor_tilted"/>
    <arg name="law" value="super_twisting"/>
    <arg name="ns" value="hex"/>
  </include>
</launch>
