<!-- The experiments of "Flying robots used as haptic interfaces": Crazyflie-class quadrotor, take off, unsmoothed steps, land. -->
<launch>
  <!-- ns:=NAME: a session of its own under /NAME (session:=own, docs/launch_files.md "Sessions");
       empty: /quad, the master's only session. manager: the nodelet manager's name. -->
  <arg name="ns" default="" doc="empty: /quad (the master's only session); NAME: a session of its own under /NAME"/>
  <arg name="session" default="$(eval 'master' if ns == '' else 'own')" doc="master | own"/>
  <arg name="manager" default="flight_manager"/>
  <arg name="law" default="cascaded_pid"/>
  <arg name="vehicle" default="crazyflie_plus"/>
  <arg name="report" default="true"/>
  <arg name="output_dir" default="output"/>
  <arg name="duration" default="60.0" doc="s of sim time (the report then ends the launch)"/>
  <arg name="realtime" default="false" doc="false: lockstep as fast as it goes; true (= paced): lockstep held to the wall clock at real_time_factor (to watch it); free: free-running wall clock"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="rviz" default="false" doc="true: watch it in rviz (rviz/quad.rviz)"/>
  <!-- recorder:=true: the simulator also awaits an optional recorder answering on recorder/ack
       (a test that must see every state; flight.launch) -->
  <arg name="recorder" default="$(arg report)"/>
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="timeline" value="crazyflie"/>
    <arg name="ns" value="$(eval ns if ns != '' else 'quad')"/>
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
