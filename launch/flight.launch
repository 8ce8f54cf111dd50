<!-- One vehicle flying a timeline, headless and in lockstep: simulator, controller and trajectory
     player share one nodelet manager (intra-process hops: 24-35 us instead of ~150 us over TCP).
     roslaunch aerial_phri flight.launch vehicle:=hexarotor_tilted law:=feedback_linearization \
       timeline:=hover_and_reorient ns:=hex duration:=80
     Arguments: vehicle (urdf/<vehicle>.urdf, config/<vehicle>_<law>.yaml), law, timeline
     (config/timeline_<timeline>.yaml), ns (vehicle namespace), model_mass_scale /
     model_inertia_scale (controller's model vs the URDF), noise, duration (s sim: the report
     prints metrics and ends the launch), report, output_dir, observer (momentum | acceleration |
     none: the wrench_observer nodelet, config/<vehicle>_observer.yaml), admittance (true: the
     admittance nodelet shapes reference/nominal into reference, config/<vehicle>_admittance.yaml),
     disturbance_feedback (the controller subtracts the estimated wrench), compliant (the
     admittance's start mode; false: stiff), estimate_topic (the topic the admittance and the
     controller's disturbance feedback read as the estimate: wrench/estimate, or wrench/true for
     development without an observer), realtime (false | true = paced | free) and real_time_factor
     (the pace above). With realtime:=free (or lockstep:=false) no participant waits for
     another's answer. -->
<launch>
  <arg name="vehicle" default="hexarotor_tilted"/>
  <arg name="law" default="feedback_linearization"/>
  <arg name="timeline" default="hover_and_reorient"/>
  <arg name="timeline_file" default="$(find aerial_phri)/config/timeline_$(arg timeline).yaml"/>
  <arg name="ns" default="hex"/>
  <arg name="model_mass_scale" default="1.0"/>
  <arg name="model_inertia_scale" default="1.0"/>
  <arg name="noise" default="true"/>
  <arg name="duration" default="80.0"/>
  <arg name="settle_after" default="10.0"/>
  <arg name="report" default="true"/>
  <arg name="output_dir" default="output"/>
  <arg name="lockstep_timeout" default="1.0"/>
  <!-- Pace (docs/launch_files.md): realtime:=false lockstep as fast as it goes (reports, tests);
       realtime:=true (= paced) lockstep held to the wall clock at real_time_factor (rviz,
       interactive pushes: slower than real time under load, never loses a state);
       realtime:=free (or lockstep:=false) free-running wall clock, participants act on the newest
       state (hardware-like). -->
  <arg name="realtime" default="false" doc="false | true (= paced) | paced | free"/>
  <arg name="real_time_factor" default="1.0" doc="paced: target sim seconds per wall second"/>
  <arg name="lockstep" default="$(eval str(realtime).lower() != 'free')"/>
  <arg name="paced" value="$(eval str(lockstep).lower() in ['true', '1'] and str(realtime).lower() in ['true', '1', 'paced'])"/>
  <arg name="manager" default="flight_manager" doc="the nodelet manager's name (in the session's namespace)"/>
  <!-- Sessions (docs/launch_files.md "Sessions"): master = the only session on its master (nodes
       /sim, /<manager>, /report at the launch's namespace; sim time on /clock; /sim/* statistics),
       as every tool expects; own = a session of its own, everything under the vehicle namespace
       (<ns>/report, sim time on <ns>/clock, <ns>/sim/*; the manager <ns>_<manager>, the simulator <ns>_sim),
       so several sessions share one master, each in its own world and sim time. -->
  <arg name="session" default="master" doc="master | own"/>
  <arg name="own_session" value="$(eval session == 'own')"/>
  <!-- The namespace this launch runs in (ROS_NAMESPACE, default /), ending in /: names are
       relative to it; the full names below are what participants and loaders compare. -->
  <arg name="root" value="$(eval '/' + '/'.join([p for p in optenv('ROS_NAMESPACE', '').split('/') if p] + ['']))"/>
  <arg name="ns_full" value="$(arg root)$(arg ns)"/>
  <arg name="session_ns" value="$(eval ns if own_session else root)"/>
  <!-- The manager and the simulator sit at the launch's namespace, an own session's named after it
       (<ns>_<manager>, <ns>_sim): a nodelet's topics are relative to its manager's namespace when
       the nodelet itself is at the top of it, and the simulator's vehicle topics are <ns>/... . -->
  <arg name="manager_name" value="$(eval ns + '_' + manager if own_session else manager)"/>
  <arg name="manager_full" value="$(arg root)$(arg manager_name)"/>
  <arg name="sim_name" value="$(eval ns + '_sim' if own_session else 'sim')"/>
  <arg name="realtime_priority" default="0" doc="controller: SCHED_FIFO priority of its callback thread, 0 off"/>
  <arg name="lock_memory" default="false" doc="controller: mlockall"/>
  <!-- docs/executor.md: inline = the simulator's thread runs the manager's participants; empty = inline in lockstep, threads in real time -->
  <arg name="executor" default="" doc="inline | threads (empty: inline in lockstep, threads in real time)"/>
  <!-- Benchmarks (bench/interaction_loop_benchmark.py): the simulator stops stepping after
       stop_after s of sim time (0: never) and writes real-time factor and answer latency to
       stats_file. -->
  <!-- With the report: just past duration, so the simulator idles while the report plots. -->
  <arg name="stop_after" default="$(eval float(arg('duration')) + 0.05 if arg('report') else 0.0)"/>
  <arg name="stats_file" default=""/>
  <arg name="observer" default="none" doc="momentum | acceleration | none"/>
  <arg name="admittance" default="false" doc="true: reference = admittance(reference/nominal, wrench/estimate)"/>
  <arg name="disturbance_feedback" default="false" doc="true: the controller subtracts wrench/estimate"/>
  <arg name="compliant" default="true" doc="admittance start mode: true compliant, false stiff"/>
  <arg name="estimate_topic" default="wrench/estimate" doc="the wrench estimate the admittance reads (and disturbance feedback, unless it is the observer's: then its untared twin)"/>
  <!-- rviz:=true: watch it (rviz/<rviz_config>.rviz; robot_state_publisher spins the rotors). -->
  <arg name="rviz" default="false"/>
  <!-- For scenarios built on this one (haptic.launch): extra YAML for the controller's private
       parameters, for the simulator's vehicle entry (e.g. its hand grip), extra lockstep
       participants (", {name: ..., topic: ..., node: ..., required: false}"), the report's title,
       extra parameters (YAML) and a parameter file for the report. -->
  <arg name="controller_params" default="{}"/>
  <arg name="sim_vehicle_params" default=""/>
  <arg name="extra_participants" default=""/>
  <arg name="title" default="$(arg timeline)_$(arg law)"/>
  <arg name="report_params" default="{}"/>
  <arg name="report_params_file" default=""/>
  <arg name="rviz_config" default="$(eval 'quad' if vehicle.startswith('crazyflie') else 'hex')"/>

  <!-- Every argument with a fixed set of values is checked here, before any node starts: a bad
       one stops roslaunch (exit 1) with the valid values listed (launch/include/validate_args.launch). -->
  <include file="$(find aerial_phri)/launch/include/validate_args.launch">
    <arg name="vehicle" value="$(arg vehicle)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="observer" value="$(arg observer)"/>
    <arg name="executor" value="$(arg executor)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="require_ns" value="true"/>
    <arg name="session" value="$(arg session)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <!-- timeline is only used (and checked) when timeline_file is not given -->
    <arg name="timeline" value="$(eval timeline if timeline_file.endswith('/config/timeline_' + timeline + '.yaml') else '')"/>
    <arg name="booleans" value="noise=$(arg noise) report=$(arg report) lockstep=$(arg lockstep) admittance=$(arg admittance) disturbance_feedback=$(arg disturbance_feedback) compliant=$(arg compliant) rviz=$(arg rviz)"/>
    <arg name="positive" value="duration=$(arg duration) lockstep_timeout=$(arg lockstep_timeout) model_mass_scale=$(arg model_mass_scale) model_inertia_scale=$(arg model_inertia_scale)"/>
  </include>

  <arg name="use_observer" value="$(eval observer != 'none')"/>
  <!-- Disturbance feedback cancels the observer's untared estimate (the model error included), so
       the observer's tare, which moves the model error into its bias, does not step the feedback;
       the admittance reads the tared one (interaction only). Another estimate_topic: both read it. -->
  <arg name="feedback_estimate_topic"
       value="$(eval 'wrench/estimate/untared' if use_observer and estimate_topic == 'wrench/estimate' else estimate_topic)"/>
  <!-- Lockstep participants: the controller and the trajectory are required (a missing answer
       stops the run), the observer and the admittance optional (dropped with a warning). -->
  <arg name="observer_participant" if="$(arg use_observer)"
       value=", {name: observer, topic: wrench/estimate, node: $(arg manager_full), required: false}"/>
  <arg name="observer_participant" unless="$(arg use_observer)" value=""/>
  <arg name="admittance_participant" if="$(arg admittance)"
       value=", {name: admittance, topic: reference, node: $(arg manager_full), required: false}"/>
  <arg name="admittance_participant" unless="$(arg admittance)" value=""/>
  <!-- recorder:=true: a recorder answers each state on recorder/ack (any stamped message), so the
       lockstep run cannot outpace it and it loses no message. Optional participant. The report
       below loads the C++ lockstep_recorder nodelet into this manager (a test may answer from
       Python instead). On by default when the report runs. -->
  <arg name="recorder" default="$(arg report)"/>
  <arg name="recorder_participant" if="$(arg recorder)"
       value=", {name: recorder, topic: recorder/ack, required: false}"/>
  <arg name="recorder_participant" unless="$(arg recorder)" value=""/>

  <param name="/use_sim_time" value="true"/>
  <!-- An own session's sim time and statistics: every node of it below (and the manager process,
       whose remappings the simulator's /clock and /sim/* publishers and roscpp's clock follow). -->
  <remap if="$(arg own_session)" from="/clock" to="$(arg ns_full)/clock"/>
  <remap if="$(arg own_session)" from="/sim/lockstep_timeouts" to="$(arg ns_full)/sim/lockstep_timeouts"/>
  <remap if="$(arg own_session)" from="/sim/rejected_messages" to="$(arg ns_full)/sim/rejected_messages"/>
  <remap if="$(arg own_session)" from="/sim/rejected_messages/by_topic" to="$(arg ns_full)/sim/rejected_messages/by_topic"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager_name)" args="manager" output="screen" clear_params="true">
    <!-- The trajectory player blocks in a service call to the controller (takeoff, land): the
         manager needs more threads than nodelets that may block. -->
    <param name="num_worker_threads" value="4"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="$(arg sim_name)" args="load aerial_phri/multirotor_sim $(arg manager_full)"
        output="screen" required="true" clear_params="true">
    <param name="noise" value="$(arg noise)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(eval float(real_time_factor) if paced else 0.0)"/>
    <param name="executor" type="str" value="$(arg executor)"/>
    <param name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <param name="stop_after" value="$(arg stop_after)"/>
    <param name="stats_file" value="$(arg stats_file)"/>
    <rosparam subst_value="true">
      vehicles:
        - name: $(arg ns)
          urdf: $(find aerial_phri)/urdf/$(arg vehicle).urdf
          initial_position: [0.0, 0.0, 0.0]
          $(arg sim_vehicle_params)
          participants: [{name: controller, topic: motor_speed/command, node: $(arg manager_full), required: true},
                         {name: trajectory, topic: reference/nominal, node: $(arg manager_full), required: true}
                         $(arg observer_participant) $(arg admittance_participant) $(arg extra_participants) $(arg recorder_participant)]
    </rosparam>
  </node>

  <arg name="envelope_share" default="0.8" doc="trajectory: peak demand allowed, share of the rotor envelope"/>
  <group ns="$(arg ns)">
    <node pkg="nodelet" type="nodelet" name="controller"
          args="load aerial_phri/multirotor_controller $(arg manager_full)" output="screen" required="true" clear_params="true">
      <param name="law" value="$(arg law)"/>
      <param name="urdf" value="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
      <param name="model_mass_scale" value="$(arg model_mass_scale)"/>
      <param name="model_inertia_scale" value="$(arg model_inertia_scale)"/>
      <param name="disturbance_feedback" value="$(arg disturbance_feedback)"/>
      <!-- States come only from the simulator (a nodelet of this manager): others are counted, ignored. -->
      <param name="state_source" value="$(arg manager_full)"/>
      <!-- Real time: the sim awaits nobody, so the controller must not wait for the reference. -->
      <param name="reference_lockstep" value="$(arg lockstep)"/>
      <param name="estimate_lockstep" value="$(arg lockstep)"/>
      <!-- Free-running (lockstep false): act on each state as it arrives, by its age, never wait for /clock. -->
      <param name="lockstep" value="$(arg lockstep)"/>
      <!-- realtime_priority (SCHED_FIFO 1-99 of the controller's callback thread, 0 off) and
           lock_memory (mlockall): applied when permitted, a named warning when not. -->
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
      <param name="lock_memory" value="$(arg lock_memory)"/>
      <rosparam subst_value="true">$(arg controller_params)</rosparam>
      <rosparam command="load" file="$(find aerial_phri)/config/$(arg vehicle)_$(arg law).yaml"/>
      <remap unless="$(arg admittance)" from="reference" to="reference/nominal"/>
      <remap from="wrench/estimate" to="$(arg feedback_estimate_topic)"/>
    </node>
    <node if="$(arg use_observer)" pkg="nodelet" type="nodelet" name="observer"
          args="load aerial_phri/wrench_observer $(arg manager_full)" output="screen" clear_params="true">
      <param name="mode" value="$(arg observer)"/>
      <param name="urdf" value="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
      <param name="model_mass_scale" value="$(arg model_mass_scale)"/>
      <param name="model_inertia_scale" value="$(arg model_inertia_scale)"/>
      <rosparam command="load" file="$(find aerial_phri)/config/$(arg vehicle)_observer.yaml"/>
    </node>
    <node if="$(arg admittance)" pkg="nodelet" type="nodelet" name="admittance"
          args="load aerial_phri/admittance $(arg manager_full)" output="screen" clear_params="true">
      <param name="urdf" value="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
      <rosparam command="load" file="$(find aerial_phri)/config/$(arg vehicle)_admittance.yaml"/>
      <param name="compliant" value="$(arg compliant)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <!-- With an observer: stiff until its automatic tare (a model error is a false wrench). -->
      <param name="wait_for_tare" value="$(arg use_observer)"/>
      <!-- Shapes only while the controller (its controller/state) says armed, and airborne. -->
      <param name="require_controller_state" value="true"/>
      <remap from="wrench/estimate" to="$(arg estimate_topic)"/>
    </node>
    <!-- The trajectory checks the timeline against the rotor envelope of the vehicle and
         stretches segments that ask for more than envelope_share of it (docs/timelines.md). -->
    <node pkg="nodelet" type="nodelet" name="trajectory"
          args="load aerial_phri/trajectory $(arg manager_full)" output="screen" required="true" clear_params="true">
      <param name="timeline" value="$(arg timeline_file)"/>
      <param name="state_source" value="$(arg manager_full)"/>
      <param name="urdf" value="$(find aerial_phri)/urdf/$(arg vehicle).urdf"/>
      <param name="envelope_share" value="$(arg envelope_share)"/>
    </node>
  </group>

  <!-- The report: records the run with the C++ lockstep_recorder (loaded into this manager as
       <ns>/recorder, bag <output_dir>/<ns>_<title>.bag, closed at duration), then reads the bag,
       prints the figures, writes the plots and ends the launch. /usr/bin/python3: the ROS Python,
       whatever python3 comes first on PATH. output_dir relative: to the caller's directory. -->
  <!-- report_required (true): the report, when done (or failed), ends the launch quietly (its
       ~end_launch: SIGINT to roslaunch, as Ctrl-C; not required="true", which would print a red
       "REQUIRED process [report] has died!" after every good run); false: it only exits (a test
       reads its files). -->
  <arg name="report_required" default="true"/>
  <node if="$(arg report)" ns="$(arg session_ns)" pkg="aerial_phri" type="scenario_report.py" name="report"
        output="screen" launch-prefix="/usr/bin/python3" clear_params="true">
    <param name="end_launch" value="$(arg report_required)"/>
    <rosparam subst_value="true">
      namespaces: [$(arg ns_full)]
      duration: $(arg duration)
      settle_after: $(arg settle_after)
      output_dir: $(arg output_dir)
      title: $(arg title)
      manager: $(arg manager_full)
    </rosparam>
    <rosparam if="$(eval report_params_file != '')" command="load" file="$(arg report_params_file)"/>
    <rosparam subst_value="true">$(arg report_params)</rosparam>
  </node>
  <!-- rviz:=true: the vehicle from its URDF, tf, true and estimated wrench, references, path. -->
  <group if="$(arg rviz)">
    <include file="$(find aerial_phri)/launch/include/rviz_vehicle.launch">
      <arg name="ns" value="$(arg ns)"/>
      <arg name="vehicle" value="$(arg vehicle)"/>
    </include>
    <node ns="$(arg session_ns)" pkg="rviz" type="rviz" name="rviz" args="-d $(find aerial_phri)/rviz/$(arg rviz_config).rviz"
          clear_params="true"/>
  </group>
</launch>
