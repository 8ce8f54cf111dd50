<!-- Rajappa (thesis) §5.7.2 6-DoF trajectory tracking, tilted-propeller hexarotor, headless.
     The trajectory node stretches the moves made while tilted until they fit 80 % of the rotor
     envelope at the reference attitude (docs/timelines.md) and logs each stretch.
     Arguments: law, report, output_dir, recorder (a recorder lockstep participant; default: with
     the report), model_scale (the controller's model mass and inertia vs the URDF),
     envelope_share (the trajectory node's ~envelope_share). -->
<launch>
  <arg name="law" default="feedback_linearization"/>
  <arg name="report" default="true"/>
  <arg name="recorder" default="$(arg report)"/>
  <arg name="output_dir" default="output"/>
  <arg name="model_scale" default="1.0"/>
  <arg name="envelope_share" default="0.8"/>
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="vehicle" value="hexarotor_tilted"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="timeline" value="six_dof_tracking"/>
    <arg name="ns" value="hex"/>
    <arg name="duration" value="55.0"/>
    <arg name="report" value="$(arg report)"/>
    <arg name="recorder" value="$(arg recorder)"/>
    <arg name="output_dir" value="$(arg output_dir)"/>
    <arg name="model_mass_scale" value="$(arg model_scale)"/>
    <arg name="model_inertia_scale" value="$(arg model_scale)"/>
    <arg name="envelope_share" value="$(arg envelope_share)"/>
  </include>
</launch>
