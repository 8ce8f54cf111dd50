<!-- Parse-time checks of the launch arguments with a fixed set of values, shared by flight.launch,
     sim.launch and mavlink_bridge.launch (included; not a scenario of its own). A bad value stops
     roslaunch before any node starts, with exit code 1 and the valid values listed, e.g.
       Invalid <arg> tag: 'vehicle:=hexarotr is not a vehicle; valid: hexarotor_tilted | ...'
     Why at parse time: Debian's roslaunch (1.15) exits 0 even when a required node dies, so a
     check in a node could print its error but could not fail the launch.
     How: roslaunch's $(eval) has no raise, so a failed check looks up its message in an empty
     dict; roslaunch reports the KeyError, i.e. the message, and exits non-zero.
     Empty values ('' for law, timeline, ...) are not checked: the caller does not use that argument.
     test/ros/launch/launch_args_test.py keeps these lists equal to urdf/ and config/. -->
<launch>
  <arg name="vehicle" default="hexarotor_tilted"/>
  <arg name="law" default=""/>
  <arg name="observer" default="none"/>
  <arg name="timeline" default=""/>
  <arg name="rotors" default="[]"/>
  <arg name="transport" default="udp"/>
  <arg name="command_level" default="motor"/>
  <arg name="executor" default=""/>
  <arg name="lockstep" default="true"/>
  <!-- realtime: how the run is paced (docs/launch_files.md "Pace"): false = lockstep as fast as it
       goes; true | paced = paced lockstep at real_time_factor (interactive); free = free-running
       wall clock (hardware-like). -->
  <arg name="realtime" default="false"/>
  <arg name="real_time_factor" default="1.0"/>
  <!-- ns: the vehicle namespace, one relative ROS name (empty: not checked unless require_ns);
       session: master | own (docs/launch_files.md "Sessions") -->
  <arg name="ns" default=""/>
  <arg name="require_ns" default="false"/>
  <arg name="session" default="master"/>
  <!-- space-separated booleans to check, each "name=value" -->
  <arg name="booleans" default=""/>
  <!-- space-separated numbers that must be finite and > 0, each "name=value" -->
  <arg name="positive" default=""/>

  <!-- The valid values: one list each (urdf/<vehicle>.urdf, config/<vehicle>_<law>.yaml,
       config/timeline_<timeline>.yaml). -->
  <arg name="quadrotors" value="crazyflie_x crazyflie_plus"/>
  <arg name="fully_actuated" value="hexarotor_tilted octorotor_tilted"/>
  <arg name="quadrotor_laws" value="cascaded_pid geometric"/>
  <arg name="fully_actuated_laws" value="feedback_linearization super_twisting"/>
  <arg name="observers" value="momentum acceleration none"/>
  <arg name="timelines" value="hover hover_and_reorient six_dof_tracking push_interaction crazyflie quad_vs_hex_hex quad_vs_hex_quad haptic"/>

  <arg name="vehicles" value="$(arg fully_actuated) $(arg quadrotors)"/>
  <arg name="check_vehicle" value="$(eval vehicle in vehicles.split() or {}['vehicle:=%s is not a vehicle; valid: %s' % (vehicle, ' | '.join(vehicles.split()))])"/>

  <arg name="is_quad" value="$(eval vehicle in quadrotors.split())"/>
  <arg name="laws" value="$(eval quadrotor_laws if is_quad else fully_actuated_laws)"/>
  <arg name="all_laws" value="$(arg fully_actuated_laws) $(arg quadrotor_laws)"/>
  <arg name="check_law" value="$(eval law == '' or law in all_laws.split() or {}['law:=%s is not a control law; valid: %s' % (law, ' | '.join(all_laws.split()))])"/>
  <arg name="check_law_vehicle" value="$(eval law == '' or law in laws.split() or {}[('law:=%s needs a fully-actuated vehicle (%s): %s is a quadrotor, its thrust is along body z only; its laws: %s' % (law, ' | '.join(fully_actuated.split()), vehicle, ' | '.join(laws.split()))) if is_quad else ('law:=%s is for quadrotors; %s is fully actuated, its laws: %s' % (law, vehicle, ' | '.join(laws.split())))])"/>

  <arg name="check_observer" value="$(eval observer in observers.split() or {}['observer:=%s is not an observer; valid: %s' % (observer, ' | '.join(observers.split()))])"/>
  <arg name="check_timeline" value="$(eval timeline == '' or timeline in timelines.split() or {}['timeline:=%s is not a timeline (config/timeline_NAME.yaml); valid: %s, or timeline_file:=PATH' % (timeline, ' | '.join(timelines.split()))])"/>

  <!-- rotors: [] (stopped), hover, or a list of speeds in rad/s such as [400, 400, 400, 400] -->
  <arg name="rotors_s" value="$(eval str(rotors).strip())"/>
  <arg name="check_rotors" value="$(eval rotors_s in ['[]', 'hover'] or (rotors_s[:1] == '[' and rotors_s[-1:] == ']' and rotors_s[1:-1].strip('0123456789.,+-eE ') == '' and rotors_s[1:-1].strip(', ') != '') or {}['rotors:=%s is not valid; valid: hover | [] (stopped) | [w1, w2, ...] (rad/s, one per rotor)' % rotors_s])"/>

  <arg name="check_transport" value="$(eval transport in ['udp', 'serial'] or {}['transport:=%s is not valid; valid: udp | serial' % transport])"/>
  <arg name="check_command_level" value="$(eval command_level in ['motor', 'attitude'] or {}['command_level:=%s is not valid; valid: motor | attitude' % command_level])"/>

  <!-- A vehicle namespace is one relative ROS name: the launch puts it under the namespace it
       runs in (ROS_NAMESPACE), and frames (<ns>/base_link) and participants' node names are built
       from it, so a leading / or a nested or illegal name would break them. -->
  <arg name="check_ns_empty" value="$(eval str(ns) != '' or not require_ns or {}['ns:= must not be empty: the vehicle namespace, e.g. ns:=hex'])"/>
  <arg name="check_ns_relative" value="$(eval str(ns)[:1] != '/' or {}['ns:=%s must be relative (no leading /): a launch puts its vehicle under the namespace it runs in (ROS_NAMESPACE, default /); use ns:=%s' % (ns, str(ns).strip('/'))])"/>
  <arg name="check_ns_name" value="$(eval str(ns) == '' or (str(ns).isascii() and str(ns)[:1].isalpha() and str(ns).replace('_', '').isalnum()) or {}['ns:=%s is not a valid vehicle namespace: one ROS name of letters, digits and _, starting with a letter (e.g. hexA, hex_2)' % ns])"/>
  <arg name="check_session" value="$(eval session in ['master', 'own'] or {}['session:=%s is not valid; valid: master (the only session on its master: /clock, /sim/*) | own (everything under the vehicle namespace, sim time on NS/clock: several sessions on one master)' % session])"/>

  <arg name="check_realtime" value="$(eval str(realtime).lower() in ['false', '0', 'true', '1', 'paced', 'free'] or {}['realtime:=%s is not valid; valid: false (lockstep, as fast as it goes) | true = paced (lockstep held to the wall clock at real_time_factor) | free (free-running wall clock, hardware-like)' % realtime])"/>
  <arg name="check_real_time_factor" value="$(eval (str(real_time_factor).replace('.', '', 1).isdigit() and 0 &lt; float(real_time_factor) &lt;= 1000) or {}['real_time_factor:=%s is not valid; valid: a number in (0, 1000] (1: real time; used with realtime:=paced)' % real_time_factor])"/>

  <!-- docs/executor.md: inline (the simulator's thread runs the manager's participants) needs lockstep -->
  <arg name="check_executor" value="$(eval executor in ['', 'inline', 'threads'] or {}['executor:=%s is not valid; valid: inline | threads | (empty: inline in lockstep, threads in real time)' % executor])"/>
  <arg name="check_executor_lockstep" value="$(eval executor != 'inline' or str(lockstep).lower() in ['true', '1'] or {}['executor:=inline needs lockstep; free-running real time (realtime:=free or lockstep:=false) uses executor:=threads'])"/>
  <arg name="check_booleans" value="$(eval [b for b in booleans.split() if b.split('=', 1)[1].lower() not in ['true', 'false', '1', '0']] == [] or {}['%s: not a boolean; valid: true | false' % ', '.join([b.replace('=', ':=', 1) for b in booleans.split() if b.split('=', 1)[1].lower() not in ['true', 'false', '1', '0']])])"/>
  <!-- A number: float() accepts it and it is finite (x == x rules out nan, abs < inf rules out inf). -->
  <arg name="numbers_bad" value="$(eval ' '.join([p.replace('=', ':=', 1) for p in positive.split() if p.split('=', 1)[1].lstrip('+-').replace('.', '', 1).replace('e', '', 1).replace('-', '', 1).replace('+', '', 1).isdigit() == False or not (0 &lt; float(p.split('=', 1)[1]) &lt; float('inf'))]))"/>
  <arg name="check_positive" value="$(eval numbers_bad == '' or {}['%s: must be a finite number &gt; 0' % numbers_bad])"/>
</launch>
