<!-- The tilted hexarotor (/hex, y = +0.6 m) and a Crazyflie-class quadrotor (/quad, y = -0.6 m)
     side by side in one simulated world, each with the momentum observer, the admittance and
     disturbance feedback, pushed by the same scripted person at the same times
     (config/pushes_interaction.yaml for the hexarotor, config/pushes_quad.yaml: the same script
     scaled to the quadrotor's mass and size). The hexarotor holds its attitude under the roll
     torque and yields to the twist on SO(3); the quadrotor shapes x, y, z and yaw only (its thrust
     is along body z), so the roll torque is only rejected. Headless and in lockstep by default;
     the report prints both namespaces.
       roslaunch aerial_phri quad_vs_hex.launch [rviz:=true realtime:=true] [compliant:=false]
     Arguments: hex_law (feedback_linearization | super_twisting), quad_law (cascaded_pid |
     geometric), quad (crazyflie_x | crazyflie_plus), compliant, model_scale (the controllers' and
     observers' model vs the URDF), noise, duration (s sim), report, output_dir, realtime, rviz. -->
<launch>
  <arg name="hex_law" default="super_twisting"/>
  <arg name="quad" default="crazyflie_x"/>
  <arg name="quad_law" default="geometric"/>
  <arg name="compliant" default="true"/>
  <arg name="model_scale" default="0.9"/>
  <arg name="noise" default="true"/>
  <arg name="duration" default="42.0"/>
  <arg name="report" default="true"/>
  <arg name="output_dir" default="output"/>
  <arg name="realtime" default="false" doc="false | true (= paced) | paced | free (docs/launch_files.md)"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="lockstep" default="$(eval str(realtime).lower() != 'free')"/>
  <arg name="paced" value="$(eval str(lockstep).lower() in ['true', '1'] and str(realtime).lower() in ['true', '1', 'paced'])"/>
  <arg name="rviz" default="false"/>
  <arg name="lockstep_timeout" default="1.0"/>
  <arg name="manager" default="flight_manager" doc="the nodelet manager's name"/>
  <!-- The namespace this launch runs in (ROS_NAMESPACE, default /), ending in /: participants and
       loaders compare full node names. -->
  <arg name="root" value="$(eval '/' + '/'.join([p for p in optenv('ROS_NAMESPACE', '').split('/') if p] + ['']))"/>
  <arg name="manager_full" value="$(arg root)$(arg manager)"/>
  <!-- The simulator stops stepping at stop_after s (default: once the recorders have closed their
       bags; scripts/screenshot_rviz.sh freezes the scene with it). -->
  <arg name="stop_after" default="$(eval float(arg('duration')) + 0.05)"/>

  <include file="$(find aerial_phri)/launch/include/validate_args.launch">
    <arg name="booleans" value="compliant=$(arg compliant) noise=$(arg noise) report=$(arg report) lockstep=$(arg lockstep) rviz=$(arg rviz)"/>
    <arg name="positive" value="model_scale=$(arg model_scale) duration=$(arg duration) lockstep_timeout=$(arg lockstep_timeout)"/>
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>
  <!-- The quadrotor slot takes a quadrotor (and vehicle_stack.launch checks each law). -->
  <arg name="check_quad" value="$(eval quad in ['crazyflie_x', 'crazyflie_plus'] or {}['quad:=%s is not a quadrotor; valid: crazyflie_x | crazyflie_plus' % quad])"/>

  <arg name="recorder" value="$(eval report and lockstep)"/>
  <arg name="recorder_participant" value="$(eval ', {name: recorder, topic: recorder/ack, required: false}' if recorder else '')"/>
  <arg name="stack" value="{name: controller, topic: motor_speed/command, node: $(arg manager_full), required: true},
                           {name: trajectory, topic: reference/nominal, node: $(arg manager_full), required: true},
                           {name: observer, topic: wrench/estimate, node: $(arg manager_full), required: false},
                           {name: admittance, topic: reference, node: $(arg manager_full), required: false}"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" clear_params="true">
    <!-- two trajectory players may block in a service call to their controller -->
    <param name="num_worker_threads" value="6"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="sim" args="load aerial_phri/multirotor_sim $(arg manager)"
        output="screen" required="true" clear_params="true">
    <param name="noise" value="$(arg noise)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(eval float(real_time_factor) if paced else 0.0)"/>
    <param name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <param name="stop_after" value="$(arg stop_after)"/>
    <rosparam subst_value="true">
      vehicles:
        - name: hex
          urdf: $(find aerial_phri)/urdf/hexarotor_tilted.urdf
          initial_position: [0.0, 0.6, 0.0]
          participants: [$(arg stack) $(arg recorder_participant)]
        - name: quad
          urdf: $(find aerial_phri)/urdf/$(arg quad).urdf
          initial_position: [0.0, -0.6, 0.0]
          participants: [$(arg stack) $(arg recorder_participant)]
    </rosparam>
  </node>

  <include file="$(find aerial_phri)/launch/include/vehicle_stack.launch">
    <arg name="ns" value="hex"/>
    <arg name="vehicle" value="hexarotor_tilted"/>
    <arg name="law" value="$(arg hex_law)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="timeline_file" value="$(find aerial_phri)/config/timeline_quad_vs_hex_hex.yaml"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="model_scale" value="$(arg model_scale)"/>
    <arg name="compliant" value="$(arg compliant)"/>
  </include>
  <include file="$(find aerial_phri)/launch/include/vehicle_stack.launch">
    <arg name="ns" value="quad"/>
    <arg name="vehicle" value="$(arg quad)"/>
    <arg name="law" value="$(arg quad_law)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="timeline_file" value="$(find aerial_phri)/config/timeline_quad_vs_hex_quad.yaml"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="model_scale" value="$(arg model_scale)"/>
    <arg name="compliant" value="$(arg compliant)"/>
  </include>

  <!-- The same person for both: every push at the same sim time. -->
  <node ns="hex" pkg="aerial_phri" type="push_script.py" name="person" output="screen"
        launch-prefix="/usr/bin/python3" clear_params="true">
    <rosparam command="load" file="$(find aerial_phri)/config/pushes_interaction.yaml"/>
  </node>
  <node ns="quad" pkg="aerial_phri" type="push_script.py" name="person" output="screen"
        launch-prefix="/usr/bin/python3" clear_params="true">
    <rosparam command="load" file="$(find aerial_phri)/config/pushes_quad.yaml"/>
  </node>

  <!-- One report for both namespaces. Its per-push lines take one push list and one stiffness,
       and the two vehicles have their own, so it scores deviations only; the per-push figures of
       both vehicles (displacement vs F/K) are checked by test/ros/launch/quad_vs_hex.test. -->
  <!-- true: the report ends the launch quietly when done (~end_launch, see flight.launch);
       false: a test reads the report's files after it (the report then does not end the launch) -->
  <arg name="report_required" default="true"/>
  <node if="$(arg report)" pkg="aerial_phri" type="scenario_report.py" name="report" output="screen"
        launch-prefix="/usr/bin/python3" clear_params="true">
    <param name="end_launch" value="$(arg report_required)"/>
    <param name="compliant" value="$(arg compliant)"/>
    <rosparam subst_value="true">
      namespaces: [hex, quad]
      duration: $(arg duration)
      settle_after: 8.0
      output_dir: $(arg output_dir)
      title: quad_vs_hex
      await_push: true
      manager: $(arg manager_full)
    </rosparam>
  </node>

  <group if="$(arg rviz)">
    <include file="$(find aerial_phri)/launch/include/rviz_vehicle.launch">
      <arg name="ns" value="hex"/>
      <arg name="vehicle" value="hexarotor_tilted"/>
    </include>
    <include file="$(find aerial_phri)/launch/include/rviz_vehicle.launch">
      <arg name="ns" value="quad"/>
      <arg name="vehicle" value="$(arg quad)"/>
    </include>
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(find aerial_phri)/rviz/quad_vs_hex.rviz" clear_params="true"/>
  </group>
</launch>
