<!-- Push a vehicle by hand, in real time: it takes off to 1 m and hovers; the momentum observer
     estimates your push (after its automatic tare, about 12 s in), the admittance yields like the
     mass-spring-damper of config/<vehicle>_admittance.yaml, and the controller cancels the
     estimated wrench. Then, from another terminal:
       rostopic pub -1 /hex/push aerial_phri/Push '{force: {x: 1.5}, duration: 3.0}'
       rosservice call /hex/admittance/compliant false        (stiff: rejects the push instead)
       rostopic echo /hex/wrench/estimate
     roslaunch aerial_phri interaction.launch [vehicle:=hexarotor_tilted|crazyflie_x] [compliant:=false] [rviz:=true]
     Namespace: /hex for the hexarotor, /quad for the Crazyflie. -->
<launch>
  <arg name="vehicle" default="hexarotor_tilted" doc="hexarotor_tilted | crazyflie_x | crazyflie_plus | octorotor_tilted"/>
  <arg name="ns" default="$(eval 'quad' if vehicle.startswith('crazyflie') else 'hex')"/>
  <arg name="law" default="$(eval 'geometric' if vehicle.startswith('crazyflie') else 'super_twisting')"/>
  <arg name="compliant" default="true"/>
  <!-- Paced to the wall clock so a person can interact; realtime:=false runs in lockstep as fast
       as it can (tests). rviz:=true to watch (rviz/hex.rviz or rviz/quad.rviz). -->
  <arg name="realtime" default="true"/>
  <arg name="lockstep" default="$(eval not realtime)"/>
  <arg name="rviz" default="false"/>
  <!-- recorder:=true: the simulator also awaits an optional recorder answering on recorder/ack
       (a test that must see every state; flight.launch) -->
  <arg name="recorder" default="false"/>
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="timeline" value="hover"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="report" value="false"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="recorder" value="$(arg recorder)"/>
    <arg name="observer" value="momentum"/>
    <arg name="admittance" value="true"/>
    <arg name="compliant" value="$(arg compliant)"/>
    <arg name="disturbance_feedback" value="true"/>
  </include>
</launch>
