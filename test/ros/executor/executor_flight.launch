<!-- One run of the executor comparison (executor_identical_test.py starts it twice, with
     executor:=inline and executor:=threads): the push_interaction scenario of the main job
     (tilted hexarotor, super-twisting, momentum observer, admittance, disturbance feedback,
     models 10 % light, default seeded noise) in lockstep, everything in one manager, and the
     lockstep recorder writing the loop's messages to `bag` until stop_after. The push comes from
     the test node (latched, before the simulator starts), so it acts at its stamp in both runs. -->
<launch>
  <arg name="executor"/>
  <arg name="bag"/>
  <arg name="stats_file"/>
  <arg name="stop_after" default="20.0"/>
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="vehicle" value="hexarotor_tilted"/>
    <arg name="law" value="super_twisting"/>
    <arg name="timeline" value="push_interaction"/>
    <arg name="ns" value="hex"/>
    <arg name="report" value="false"/>
    <arg name="recorder" value="true"/>
    <arg name="model_mass_scale" value="0.9"/>
    <arg name="model_inertia_scale" value="0.9"/>
    <arg name="observer" value="momentum"/>
    <arg name="admittance" value="true"/>
    <arg name="disturbance_feedback" value="true"/>
    <arg name="executor" value="$(arg executor)"/>
    <!-- A timeout here would only say the machine starved the run for that long (a 1 s stall was
         seen once while a compiler shared the two cores): 5 s keeps the assertion of 0 timeouts
         about dead participants, not load. -->
    <arg name="lockstep_timeout" value="5.0"/>
    <arg name="stats_file" value="$(arg stats_file)"/>
    <arg name="stop_after" value="$(eval float(arg('stop_after')) + 0.1)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="recorder" ns="hex"
        args="load aerial_phri/lockstep_recorder /flight_manager" output="screen">
    <param name="bag" value="$(arg bag)"/>
    <param name="stop_after" value="$(arg stop_after)"/>
    <rosparam>
      topics: [odometry, motor_speed/command, reference/nominal, reference, wrench/estimate, wrench/estimate/untared, wrench/true]
    </rosparam>
  </node>
</launch>
