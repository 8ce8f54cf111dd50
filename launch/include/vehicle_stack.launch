<!-- One vehicle's flight stack in namespace ns, as nodelets of an existing manager: controller,
     momentum observer, admittance and trajectory player (what flight.launch loads with
     observer:=momentum admittance:=true disturbance_feedback:=true), for launch files that put
     several vehicles into one simulator (quad_vs_hex.launch). Not a scenario of its own. The
     simulator's vehicle entry must declare controller, trajectory, observer and admittance as
     participants of node /manager (lockstep). -->
<launch>
  <arg name="ns"/>
  <arg name="vehicle"/>
  <arg name="law"/>
  <arg name="manager" doc="the nodelet manager: relative to the launch's namespace (ROS_NAMESPACE), or a full name"/>
  <!-- The namespace this launch runs in (ROS_NAMESPACE, default /), ending in /: participants and
       loaders compare full node names. -->
  <arg name="root" value="$(eval '/' + '/'.join([p for p in optenv('ROS_NAMESPACE', '').split('/') if p] + ['']))"/>
  <arg name="manager_full" value="$(eval manager if manager.startswith('/') else root + manager)"/>
  <arg name="timeline_file"/>
  <arg name="lockstep" default="true"/>
  <arg name="model_scale" default="1.0"/>
  <arg name="compliant" default="true"/>
  <include file="$(find aerial_phri)/launch/include/validate_args.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="require_ns" value="true"/>
    <arg name="booleans" value="lockstep=$(arg lockstep) compliant=$(arg compliant)"/>
    <arg name="positive" value="model_scale=$(arg model_scale)"/>
  </include>
  <arg name="urdf" value="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
  <group ns="$(arg ns)">
    <node pkg="nodelet" type="nodelet" name="controller" clear_params="true"
          args="load aerial_phri/multirotor_controller $(arg manager_full)" output="screen" required="true">
      <param name="law" value="$(arg law)"/>
      <param name="urdf" value="$(arg urdf)"/>
      <param name="model_mass_scale" value="$(arg model_scale)"/>
      <param name="model_inertia_scale" value="$(arg model_scale)"/>
      <param name="disturbance_feedback" value="true"/>
      <param name="state_source" value="$(arg manager_full)"/>
      <param name="reference_lockstep" value="$(arg lockstep)"/>
      <param name="estimate_lockstep" value="$(arg lockstep)"/>
      <rosparam command="load" file="$(find aerial_phri)/config/$(arg vehicle)_$(arg law).yaml"/>
      <!-- Disturbance feedback cancels the observer's untared estimate: a tare does not step it. -->
      <remap from="wrench/estimate" to="wrench/estimate/untared"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="observer" clear_params="true"
          args="load aerial_phri/wrench_observer $(arg manager_full)" output="screen">
      <param name="mode" value="momentum"/>
      <param name="urdf" value="$(arg urdf)"/>
      <param name="model_mass_scale" value="$(arg model_scale)"/>
      <param name="model_inertia_scale" value="$(arg model_scale)"/>
      <rosparam command="load" file="$(find aerial_phri)/config/$(arg vehicle)_observer.yaml"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="admittance" clear_params="true"
          args="load aerial_phri/admittance $(arg manager_full)" output="screen">
      <param name="urdf" value="$(arg urdf)"/>
      <rosparam command="load" file="$(find aerial_phri)/config/$(arg vehicle)_admittance.yaml"/>
      <param name="compliant" value="$(arg compliant)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="wait_for_tare" value="true"/>
      <!-- Shapes only while the controller (its controller/state) says armed, and airborne. -->
      <param name="require_controller_state" value="true"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="trajectory" clear_params="true"
          args="load aerial_phri/trajectory $(arg manager_full)" output="screen" required="true">
      <param name="timeline" value="$(arg timeline_file)"/>
      <param name="state_source" value="$(arg manager_full)"/>
    </node>
  </group>
</launch>
