<!-- The main job: physical interaction ("Feel and yield"). The tilted hexarotor hovers at 1 m in
     simulation (default sensor noise, controller and observer models 10 % light) while a scripted
     person pushes, pushes off-centre and twists it (config/pushes_interaction.yaml, sent as
     aerial_phri/Push exactly as `rostopic pub` would). The momentum observer estimates the wrench;
     the admittance shapes the reference from it: compliant:=true yields like the mass-spring-damper
     of config/hexarotor_tilted_admittance.yaml, compliant:=false flies the nominal reference
     (stiff). In lockstep at full speed, recorded by the C++ lockstep_recorder (a few s of wall time). The report prints, per push, the estimated vs
     the true wrench and the displacement vs F/K, and writes output/hex_<title>.csv and .png.
       roslaunch aerial_phri push_interaction.launch [compliant:=false] [law:=feedback_linearization]
     observer:=none estimate_topic:=wrench/true: the admittance reads the simulator's true
     wrench instead (development without an observer). -->
<launch>
  <arg name="vehicle" default="hexarotor_tilted" doc="hexarotor_tilted | octorotor_tilted (fully actuated: the script includes a roll torque)"/>
  <arg name="law" default="super_twisting"/>
  <arg name="compliant" default="true"/>
  <arg name="observer" default="momentum"/>
  <arg name="estimate_topic" default="wrench/estimate"/>
  <arg name="model_scale" default="0.9"/>
  <!-- The controller cancels the estimated wrench, so it tracks the shaped reference (the
       admittance's displacement) instead of fighting the push with its integrators. -->
  <arg name="disturbance_feedback" default="true"/>
  <arg name="output_dir" default="output"/>
  <arg name="duration" default="42.0"/>
  <!-- The scripted person (t, wrench, duration per push) -->
  <arg name="pushes_file" default="$(find aerial_phri)/config/pushes_interaction.yaml"/>
  <!-- Lockstep (deterministic, not at the mercy of machine load); the report's C++ recorder answers
       each state as an optional participant so it loses nothing. realtime:=true (= paced) holds
       the same lockstep to the wall clock at real_time_factor (to watch it); realtime:=free (or
       lockstep:=false) runs free on the wall clock. -->
  <arg name="realtime" default="false" doc="false | true (= paced) | paced | free"/>
  <arg name="real_time_factor" default="1.0"/>
  <!-- The simulator stops stepping at stop_after s of sim time (default: once the report has its
       data); scripts/screenshot_rviz.sh freezes the scene with it to take its picture. -->
  <arg name="stop_after" default="$(eval float(arg('duration')) + 0.05)"/>
  <arg name="lockstep" default="$(eval str(realtime).lower() != 'free')"/>
  <arg name="rviz" default="false" doc="true: watch it in rviz (rviz/hex.rviz); best with realtime:=true"/>
  <arg name="manager" default="flight_manager" doc="the nodelet manager's name"/>
  <arg name="title" default="$(eval 'push_interaction_' + ('compliant' if str(compliant).lower() == 'true' else 'stiff'))"/>
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="timeline" value="push_interaction"/>
    <arg name="ns" value="hex"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="report" value="false"/>
    <arg name="model_mass_scale" value="$(arg model_scale)"/>
    <arg name="model_inertia_scale" value="$(arg model_scale)"/>
    <arg name="observer" value="$(arg observer)"/>
    <arg name="admittance" value="true"/>
    <arg name="compliant" value="$(arg compliant)"/>
    <arg name="estimate_topic" value="$(arg estimate_topic)"/>
    <arg name="disturbance_feedback" value="$(arg disturbance_feedback)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="recorder" value="$(arg lockstep)"/>
    <!-- The simulator stops stepping once the recorder has closed its bag (the report plots meanwhile). -->
    <arg name="stop_after" value="$(arg stop_after)"/>
  </include>
  <group ns="hex">
    <node pkg="aerial_phri" type="push_script.py" name="person" output="screen"
          launch-prefix="/usr/bin/python3" clear_params="true">
      <rosparam command="load" file="$(arg pushes_file)"/>
    </node>
  </group>
  <!-- true: the report ends the launch quietly when done (~end_launch, see flight.launch);
       false: a test reads the report's files after it (the report then does not end the launch) -->
  <arg name="report_required" default="true"/>
  <node pkg="aerial_phri" type="scenario_report.py" name="report" output="screen"
        launch-prefix="/usr/bin/python3" clear_params="true">
    <param name="end_launch" value="$(arg report_required)"/>
    <rosparam command="load" file="$(arg pushes_file)"/>
    <rosparam command="load" ns="admittance" file="$(find aerial_phri)/config/$(arg vehicle)_admittance.yaml"/>
    <param name="compliant" value="$(arg compliant)"/>
    <param name="manager" value="$(arg manager)"/>
    <rosparam subst_value="true">
      namespaces: [hex]
      duration: $(arg duration)
      settle_after: 8.0
      output_dir: $(arg output_dir)
      title: $(arg title)
    </rosparam>
  </node>
</launch>
