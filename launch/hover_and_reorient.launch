<!-- Rajappa (thesis) §5.7.1 hover and reorient, tilted-propeller hexarotor, headless. -->
<launch>
  <!-- ns:=NAME: a session of its own under /NAME (session:=own, docs/launch_files.md "Sessions");
       empty: /hex, the master's only session. manager: the nodelet manager's name. -->
  <arg name="ns" default="" doc="empty: /hex (the master's only session); NAME: a session of its own under /NAME"/>
  <arg name="session" default="$(eval 'master' if ns == '' else 'own')" doc="master | own"/>
  <arg name="manager" default="flight_manager"/>
  <arg name="law" default="feedback_linearization"/>
  <arg name="report" default="true"/>
  <arg name="output_dir" default="output"/>
  <arg name="duration" default="80.0" doc="s of sim time (the report then ends the launch)"/>
  <arg name="realtime" default="false" doc="false: lockstep as fast as it goes; true (= paced): lockstep held to the wall clock at real_time_factor (to watch it); free: free-running wall clock"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="rviz" default="false" doc="true: watch it in rviz (rviz/hex.rviz)"/>
  <!-- recorder:=true: the simulator also awaits an optional recorder answering on recorder/ack
       (a test that must see every state; flight.launch) -->
  <arg name="recorder" default="$(arg report)"/>
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="vehicle" value="hexarotor_tilted"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="timeline" value="hover_and_reorient"/>
    <arg name="ns" value="$(eval ns if ns != '' else 'hex')"/>
    <arg name="session" value="$(arg session)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="recorder" value="$(arg recorder)"/>
    <arg name="report" value="$(arg report)"/>
    <arg name="output_dir" value="$(arg output_dir)"/>
  </include>
</launch>
