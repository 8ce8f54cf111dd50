<!-- Rajappa (thesis) §5.7.2 6-DoF trajectory tracking, tilted-propeller hexarotor, headless.
     The trajectory node stretches the moves made while tilted until they fit 80 % of the rotor
     envelope at the reference attitude (docs/timelines.md) and logs each stretch.
     Arguments: law, report, output_dir, recorder (a recorder lockstep participant; default: with
     the report), model_scale (the controller's model mass and inertia vs the URDF),
     envelope_share (the trajectory node's ~envelope_share). -->
<launch>
  <!-- ns:=NAME: a session of its own under /NAME (session:=own, docs/launch_files.md "Sessions");
       empty: /hex, the master's only session. manager: the nodelet manager's name. -->
  <arg name="ns" default="" doc="empty: /hex (the master's only session); NAME: a session of its own under /NAME"/>
  <arg name="session" default="$(eval 'master' if ns == '' else 'own')" doc="master | own"/>
  <arg name="manager" default="flight_manager"/>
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
    <arg name="ns" value="$(eval ns if ns != '' else 'hex')"/>
    <arg name="session" value="$(arg session)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="duration" value="55.0"/>
    <arg name="report" value="$(arg report)"/>
    <arg name="recorder" value="$(arg recorder)"/>
    <arg name="output_dir" value="$(arg output_dir)"/>
    <arg name="model_mass_scale" value="$(arg model_scale)"/>
    <arg name="model_inertia_scale" value="$(arg model_scale)"/>
    <arg name="envelope_share" value="$(arg envelope_share)"/>
  </include>
</launch>
