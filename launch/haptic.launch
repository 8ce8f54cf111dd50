<!-- The flying haptic interface (docs/haptics.md), headless: the vehicle takes off to 1 m and
     hovers; a hand grabs its handle (the simulator's hand coupling, a spring-damper between
     hand/pose and the handle point); from haptic_start the controller renders the wrench the
     virtual environment asks for on the hand (haptic/wrench_desired) and holds its pose loosely.
       roslaunch aerial_phri haptic.launch                             # hexarotor, wall, scripted hand
       roslaunch aerial_phri haptic.launch environment:=spring         # hexarotor, 6-DoF spring
       roslaunch aerial_phri haptic.launch vehicle:=crazyflie_x        # quadrotor, spring
       roslaunch aerial_phri haptic.launch hand:=interactive           # paced real time: you publish hand/pose
     Arguments: vehicle (hexarotor_tilted | crazyflie_x), law (default feedback_linearization for
     the hexarotor, geometric for the Crazyflie), ns (hex | quad), environment (config/<vehicle>_
     haptic_<environment>.yaml: its virtual_environment and, scripted, its hand_script), hand
     (scripted: scripts/haptic_hand.py moves the hand; interactive: nobody does, real time),
     handle_point (m, body, from the CoM; one value for the simulator's grip, the virtual
     environment and the controller), hand_* (the grip: N/m, N s/m, N m/rad, N m s/rad),
     quad_lateral (force | moment), haptic_start (s sim), timeline_file (config/timeline_haptic.yaml), realtime (false | true = paced | free; default: false when
     scripted, paced when interactive), real_time_factor, lockstep (false = realtime:=free),
     noise, recorder (a test's Python recorder answers recorder/ack), virtual_environment (false:
     no virtual_environment node; someone else publishes haptic/wrench_desired, not awaited),
     rviz (true: rviz with rviz/haptic.rviz for the hexarotor, rviz/quad.rviz for the Crazyflie;
     the hand, its force and the virtual walls drawn by scripts/haptic_markers.py), report (default
     with the scripted hand: bag, felt vs desired per component, plots; ends the launch at
     duration), duration (17 s), output_dir, executor, stats_file, ns / session / manager
     (docs/launch_files.md "Sessions"). Built on flight.launch, as every scenario. -->
<launch>
  <arg name="vehicle" default="hexarotor_tilted" doc="hexarotor_tilted | crazyflie_x"/>
  <!-- Bad values stop roslaunch with the valid ones listed (the pattern of include/validate_args.launch). -->
  <arg name="_check_vehicle" value="$(eval vehicle in ['hexarotor_tilted', 'crazyflie_x'] or {}['vehicle:=%s is not valid for haptic.launch; valid: hexarotor_tilted | crazyflie_x' % vehicle])"/>
  <arg name="law" default="$(eval {'hexarotor_tilted': 'feedback_linearization', 'crazyflie_x': 'geometric'}[vehicle])"/>
  <!-- ns:=NAME: a session of its own under /NAME (session:=own, docs/launch_files.md "Sessions");
       empty: /hex (/quad), the master's only session. -->
  <arg name="ns" default="" doc="empty: /hex (/quad), the master's only session; NAME: a session of its own"/>
  <arg name="vehicle_ns" value="$(eval ns if ns != '' else {'hexarotor_tilted': 'hex', 'crazyflie_x': 'quad'}[vehicle])"/>
  <arg name="session" default="$(eval 'master' if ns == '' else 'own')" doc="master | own"/>
  <arg name="environment" default="$(eval {'hexarotor_tilted': 'wall', 'crazyflie_x': 'spring'}[vehicle])"/>
  <arg name="environment_file" default="$(find aerial_phri)/config/$(arg vehicle)_haptic_$(arg environment).yaml"/>
  <arg name="hand" default="scripted" doc="scripted | interactive"/>
  <arg name="_check_hand" value="$(eval hand in ['scripted', 'interactive'] or {}['hand:=%s is not valid; valid: scripted | interactive' % hand])"/>
  <arg name="environments" value="$(eval {'hexarotor_tilted': 'wall spring', 'crazyflie_x': 'spring'}[vehicle])"/>
  <arg name="_check_environment" value="$(eval environment in environments.split() or {}['environment:=%s is not valid for %s; valid: %s (config/%s_haptic_NAME.yaml), or environment_file:=PATH' % (environment, vehicle, ' | '.join(environments.split()), vehicle)])"/>
  <arg name="scripted" value="$(eval hand == 'scripted')"/>
  <arg name="handle_point" default="$(eval {'hexarotor_tilted': '[0.0, 0.0, -0.10]', 'crazyflie_x': '[0.0, 0.0, 0.0]'}[vehicle])"/>
  <!-- The grip: firm for the hexarotor (it holds the couples the vehicle renders), a pivot for
       the Crazyflie (force mode: the vehicle tilts about the handle to render f_x, f_y). -->
  <arg name="hand_stiffness" default="$(eval {'hexarotor_tilted': 300.0, 'crazyflie_x': 20.0}[vehicle])"/>
  <arg name="hand_damping" default="$(eval {'hexarotor_tilted': 20.0, 'crazyflie_x': 0.3}[vehicle])"/>
  <arg name="hand_rotational_stiffness" default="$(eval {'hexarotor_tilted': 5.0, 'crazyflie_x': 0.0}[vehicle])"/>
  <arg name="hand_rotational_damping" default="$(eval {'hexarotor_tilted': 0.5, 'crazyflie_x': 0.0}[vehicle])"/>
  <arg name="quad_lateral" default="force" doc="force | moment (quadrotor only)"/>
  <arg name="_check_quad_lateral" value="$(eval quad_lateral in ['force', 'moment'] or {}['quad_lateral:=%s is not valid; valid: force | moment' % quad_lateral])"/>
  <arg name="haptic_start" default="6.0"/>
  <!-- The timeline (flight.launch's timeline_file): take off and hover where the hand grabs. -->
  <arg name="timeline_file" default="$(find aerial_phri)/config/timeline_haptic.yaml"/>
  <!-- Pace (docs/launch_files.md): scripted runs in lockstep as fast as it goes; hand:=interactive
       in paced lockstep (held to the wall clock at real_time_factor: a person's hand/pose acts in
       real time, and a loaded machine slows the run instead of making it fall); realtime:=free is
       the free-running wall clock (hardware-like). -->
  <arg name="realtime" default="$(eval 'false' if scripted else 'paced')" doc="false | true (= paced) | paced | free"/>
  <arg name="real_time_factor" default="1.0"/>
  <include file="$(find aerial_phri)/launch/include/validate_args.launch">
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>
  <arg name="lockstep" default="$(eval str(realtime).lower() != 'free')"/>
  <arg name="paced" value="$(eval str(lockstep).lower() in ['true', '1'] and str(realtime).lower() in ['true', '1', 'paced'])"/>
  <arg name="noise" default="true"/>
  <arg name="lockstep_timeout" default="1.0"/>
  <arg name="manager" default="haptic_manager"/>
  <arg name="executor" default="" doc="inline | threads (empty: inline in lockstep, threads in real time)"/>
  <arg name="recorder" default="false"/>
  <!-- The report (scripts/scenario_report.py, as every scenario's): records the run to
       <output_dir>/<ns>_haptic_<environment>_<law>.bag, prints per rendered component the felt
       (hand/wrench) vs the desired wrench over the hold, the error against the 10 % budget and the
       stability, writes the plots (..._haptic.png among them) and ends the launch at duration.
       Default: with the scripted hand; the interactive hand runs until you stop it. -->
  <arg name="report" default="$(arg scripted)"/>
  <arg name="report_required" default="true"/>
  <arg name="duration" default="17.0" doc="s sim: the report closes the bag here (scripted: the hand lets go at 12 s)"/>
  <arg name="output_dir" default="output"/>
  <!-- stop_after (s sim, 0: never) and stats_file: the simulator's (a test's two identical runs). -->
  <arg name="stop_after" default="$(eval float(arg('duration')) + 0.05 if arg('report') else 0.0)"/>
  <arg name="stats_file" default=""/>
  <arg name="virtual_environment" default="true"/>
  <arg name="haptic_lockstep" value="$(eval lockstep and virtual_environment)"/>
  <arg name="rviz" default="false" doc="true: watch it in rviz"/>
  <arg name="rviz_config" value="$(eval 'haptic' if vehicle == 'hexarotor_tilted' else 'quad')"/>

  <!-- Full names (ROS_NAMESPACE; an own session's nodes live under the vehicle namespace), as
       flight.launch builds them: the controller takes haptic/wrench_desired only from the manager. -->
  <arg name="root" value="$(eval '/' + '/'.join([p for p in optenv('ROS_NAMESPACE', '').split('/') if p] + ['']))"/>
  <arg name="own_session" value="$(eval session == 'own')"/>
  <arg name="ns_full" value="$(arg root)$(arg vehicle_ns)"/>
  <arg name="manager_full" value="$(eval root + (vehicle_ns + '_' if own_session else '') + manager)"/>
  <!-- Only the environment nodelet (in this manager) may ask for a wrench. -->
  <arg name="haptic_source" value="$(eval manager_full if virtual_environment else '')"/>
  <arg name="ve_participant" if="$(arg virtual_environment)"
       value=", {name: virtual_environment, topic: haptic/wrench_desired, node: $(arg manager_full), required: false}"/>
  <arg name="ve_participant" unless="$(arg virtual_environment)" value=""/>
  <!-- The scripted hand's lockstep answer is its pose (hand/pose stamped t_k, frame none while it
       holds nothing), applied from the physics step at t_k. -->
  <arg name="hand_participant" if="$(arg scripted)" value=", {name: hand, topic: hand/pose, node: $(arg ns_full)/hand, required: false}"/>
  <arg name="hand_participant" unless="$(arg scripted)" value=""/>

  <!-- The simulator, the manager, the controller (haptic mode), the trajectory, the report and
       rviz: flight.launch, as every scenario. -->
  <include file="$(find aerial_phri)/launch/flight.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="timeline" value="haptic"/>
    <arg name="timeline_file" value="$(arg timeline_file)"/>
    <arg name="ns" value="$(arg vehicle_ns)"/>
    <arg name="session" value="$(arg session)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <arg name="executor" value="$(arg executor)"/>
    <arg name="stop_after" value="$(arg stop_after)"/>
    <arg name="stats_file" value="$(arg stats_file)"/>
    <arg name="recorder" value="$(eval recorder or report)"/>
    <arg name="report" value="$(arg report)"/>
    <arg name="report_required" value="$(arg report_required)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="output_dir" value="$(arg output_dir)"/>
    <arg name="title" value="haptic_$(arg environment)_$(arg law)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_config" value="$(arg rviz_config)"/>
    <arg name="extra_participants" value="$(arg ve_participant) $(arg hand_participant)"/>
    <arg name="sim_vehicle_params" value="hand: {stiffness: $(arg hand_stiffness), damping: $(arg hand_damping), rotational_stiffness: $(arg hand_rotational_stiffness), rotational_damping: $(arg hand_rotational_damping), handle_point: $(arg handle_point)}"/>
    <arg name="controller_params" value="{haptic: true, haptic_start: $(arg haptic_start), haptic_lockstep: $(arg haptic_lockstep),
        haptic_source: '$(arg haptic_source)', haptic_quad_lateral: $(arg quad_lateral),
        haptic_hand_stiffness: $(arg hand_stiffness), haptic_hand_damping: $(arg hand_damping),
        haptic_environment: virtual_environment/virtual_environment, haptic_handle_point: $(arg handle_point)}"/>
    <!-- The report's haptic part: the hand script (its hold window) and the handle point. -->
    <arg name="report_params_file" value="$(arg environment_file)"/>
    <arg name="report_params" value="{haptic: {handle_point: $(arg handle_point), virtual_environment: $(arg virtual_environment), hand: $(arg hand)}}"/>
  </include>

  <!-- An own session's sim time: these nodes follow <ns>/clock too (flight.launch's remappings do
       not reach past its include). -->
  <remap if="$(arg own_session)" from="/clock" to="$(arg ns_full)/clock"/>
  <group ns="$(arg vehicle_ns)">
    <node clear_params="true" if="$(arg virtual_environment)" pkg="nodelet" type="nodelet" name="virtual_environment"
          args="load aerial_phri/virtual_environment $(arg manager_full)" output="screen" required="true">
      <rosparam command="load" file="$(arg environment_file)"/>
      <rosparam subst_value="true">handle_point: $(arg handle_point)</rosparam>
    </node>
    <node clear_params="true" if="$(arg scripted)" pkg="aerial_phri" type="haptic_hand.py" name="hand" output="screen"
          launch-prefix="/usr/bin/python3">
      <rosparam command="load" file="$(arg environment_file)"/>
      <rosparam subst_value="true">handle_point: $(arg handle_point)</rosparam>
    </node>
    <!-- rviz:=true: the hand with the force it feels and the virtual walls (flight.launch draws the
         vehicle, its wrench arrows and references). -->
    <node clear_params="true" if="$(arg rviz)" pkg="aerial_phri" type="haptic_markers.py" name="haptic_markers"
          launch-prefix="/usr/bin/python3">
      <rosparam command="load" file="$(arg environment_file)"/>
    </node>
  </group>
</launch>
