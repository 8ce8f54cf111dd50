<!-- Push a vehicle by hand (docs/push_teleop.md): the rviz interactive marker of push_teleop on
     the vehicle <ns> of a running simulation (start a scenario first, best with realtime:=true,
     e.g. roslaunch aerial_phri interaction.launch realtime:=true rviz:=true; add an
     InteractiveMarkers display on /<ns>/push_marker/update). Drag a handle: the vehicle is pushed
     with gain x the drag displacement (N/m; default the vehicle's weight per metre), turned with
     torque_gain x the angle (N m/rad); let go and the push is released.
       roslaunch aerial_phri push_teleop.launch [ns:=hex] [gain:=20]
     The keyboard front end needs a terminal of its own: rosrun aerial_phri push_teleop __ns:=hex.
     Each front end is its own push source (node push_marker, push_keyboard): they add up. -->
<launch>
  <arg name="ns" default="hex"/>
  <arg name="gain" default="" doc="N/m, >= 0; empty: the vehicle's weight per metre"/>
  <arg name="torque_gain" default="" doc="N m/rad, >= 0; empty: 5 torque steps per rad"/>
  <arg name="marker_scale" default="0.5" doc="m: size of the marker in rviz"/>
  <!-- ns checked at parse time (one relative ROS name), as in every launch file; the tool checks
       its gains itself and names a bad one. -->
  <include file="$(find aerial_phri)/launch/include/validate_args.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="require_ns" value="true"/>
  </include>
  <group ns="$(arg ns)">
    <node pkg="aerial_phri" type="push_teleop" name="push_marker" args="--marker" output="screen"
          launch-prefix="/usr/bin/python3" clear_params="true">
      <param if="$(eval gain != '')" name="gain" value="$(arg gain)"/>
      <param if="$(eval torque_gain != '')" name="torque_gain" value="$(arg torque_gain)"/>
      <param name="marker_scale" value="$(arg marker_scale)"/>
    </node>
  </group>
</launch>
