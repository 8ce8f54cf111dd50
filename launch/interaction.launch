<!-- Push a vehicle by hand, in real time: it takes off to 1 m and hovers; the momentum observer
     estimates your push (after its automatic tare, about 12 s in), the admittance yields like the
     mass-spring-damper of config/<vehicle>_admittance.yaml, and the controller cancels the
     estimated wrench. Then, from another terminal:
       rostopic pub -1 /hex/push aerial_phri/Push '{force: {x: 1.5}, duration: 3.0}'
       rosservice call /hex/admittance/compliant false        (stiff: rejects the push instead)
       rostopic echo /hex/wrench/estimate
     roslaunch aerial_phri interaction.launch [vehicle:=hexarotor_tilted|crazyflie_x] [compliant:=false] [rviz:=true]
       [realtime:=paced|free|false] [real_time_factor:=1.0]
     Namespace: /hex for the hexarotor, /quad for the Crazyflie; ns:=NAME for a session of its own
     (several on one master: ns:=hexA in one terminal, ns:=hexB in another). -->
<launch>
  <arg name="vehicle" default="hexarotor_tilted" doc="hexarotor_tilted | crazyflie_x | crazyflie_plus | octorotor_tilted"/>
  <!-- ns:=NAME (one ROS name) starts a session of its own (session:=own, docs/launch_files.md
       "Sessions"): the vehicle and every node of the run under /NAME, its sim time on /NAME/clock,
       so two of them (ns:=hexA, ns:=hexB) fly side by side on one master, each in its own world.
       Without ns the vehicle is /hex (/quad) and the run is the master's only session (/clock). -->
  <arg name="ns" default="" doc="empty: /hex (/quad), the master's only session; NAME: a session of its own under /NAME"/>
  <arg name="vehicle_ns" value="$(eval ns if ns != '' else ('quad' if vehicle.startswith('crazyflie') else 'hex'))"/>
  <arg name="session" default="$(eval 'master' if ns == '' else 'own')" doc="master | own"/>
  <arg name="manager" default="flight_manager" doc="the nodelet manager's name"/>
  <arg name="law" default="$(eval 'geometric' if vehicle.startswith('crazyflie') else 'super_twisting')"/>
  <arg name="compliant" default="true"/>
  <!-- Paced lockstep (realtime:=true = paced, the default): held to the wall clock at
       real_time_factor so a person can interact; on a loaded machine it runs slower than real time
       and says so, but never loses a state (no failsafe from the load). realtime:=false runs in
       lockstep as fast as it can (tests); realtime:=free free-running on the wall clock
       (hardware-like). rviz:=true to watch (rviz/hex.rviz or rviz/quad.rviz). -->
  <arg name="realtime" default="true" doc="true (= paced) | paced | false | free"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="lockstep" default="$(eval str(realtime).lower() != 'free')"/>
  <arg name="rviz" default="false"/>
  <!-- recorder:=true: the simulator also awaits an optional recorder answering on recorder/ack
       (a test that must see every state; flight.launch) -->
  <arg name="recorder" default="false"/>
  <!-- Measurements (bench/paced_interaction_load.py, test/ros/sim/sim_paced.test): the simulator
       stops stepping after stop_after s of sim time (0: never) and writes its statistics
       (achieved real-time factor, timeouts, rejected messages) to stats_file. -->
  <arg name="stop_after" default="0.0"/>
  <arg name="stats_file" default=""/>
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="timeline" value="hover"/>
    <arg name="ns" value="$(arg vehicle_ns)"/>
    <arg name="session" value="$(arg session)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="report" value="false"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="recorder" value="$(arg recorder)"/>
    <arg name="stop_after" value="$(arg stop_after)"/>
    <arg name="stats_file" value="$(arg stats_file)"/>
    <arg name="observer" value="momentum"/>
    <arg name="admittance" value="true"/>
    <arg name="compliant" value="$(arg compliant)"/>
    <arg name="disturbance_feedback" value="true"/>
  </include>
</launch>
