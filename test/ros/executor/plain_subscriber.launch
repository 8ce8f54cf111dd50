<!-- One run for plain_subscriber_test.py (issue 20): the default flight (hexarotor, hover and
     reorient) in lockstep with executor:=inline, everything in one manager, plus the
     plain_subscriber_probe test nodelet (plain ros::Subscribers on odometry, motor_speed/command and,
     from ~late_from, imu), declared an optional participant answering on probe/ack so that the
     simulator starts only once it listens. -->
<launch>
  <arg name="stats_file"/>
  <arg name="stop_after" default="4.0"/>
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="report" value="false"/>
    <arg name="executor" value="inline"/>
    <!-- As in executor_flight.launch: a timeout would only say the machine starved the run. -->
    <arg name="lockstep_timeout" value="5.0"/>
    <arg name="stats_file" value="$(arg stats_file)"/>
    <arg name="stop_after" value="$(eval float(arg('stop_after')) + 0.1)"/>
    <arg name="extra_participants" value=", {name: probe, topic: probe/ack, node: /flight_manager, required: false}"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="plain_probe" ns="hex"
        args="load aerial_phri/plain_subscriber_probe /flight_manager" output="screen">
    <param name="stop_after" value="$(arg stop_after)"/>
    <param name="late_from" value="2.0"/>
    <param name="period" value="0.002"/>
  </node>
</launch>
