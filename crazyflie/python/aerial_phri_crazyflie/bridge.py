"""crazyflie_bridge: the vehicle side of the topic contract (docs/conventions.md) for a Crazyflie 2.x
over a Crazyradio (radio://0/80/2M/E7E7E7E7E7) or UDP (udp://127.0.0.1:19850, the firmware's SITL
build, the fake Crazyflie), on Bitcraze's cflib. docs/crazyflie_bridge.md; parameters in
config/crazyflie_bridge.yaml.

  Crazyflie --log blocks (stateEstimate, gyro, acc, motor; 100 Hz)--> bridge
  bridge --odometry, imu, motor_speed/measured, tf, crazyflie_bridge/status--> ROS (vehicle ns)
  ROS --command/attitude_thrust (attitude level) | motor_speed/command (bench motor level)--> bridge
  bridge --commander RPYT setpoints, supervisor arming / emergency stop, motorPowerSet.*--> Crazyflie
"""
import collections
import math
import threading
import time

import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu
from std_msgs.msg import String
from std_srvs.srv import SetBool, SetBoolResponse, Trigger, TriggerResponse

from aerial_phri.msg import AttitudeThrust, RotorSpeeds
from . import crtp
from .board_clock import BoardClock, TimestampUnwrapper
from .conversions import (SetpointParams, StateLimits, check_state, rpy_from_matrix, quat_to_matrix,
                          setpoint_from_attitude, state_from_log)
from .thrust_curve import ThrustCurve

# The log blocks (each <= 26 bytes: cflib LogConfig.MAX_LEN). Motor ratios are fetched as uint16
# (the firmware stores uint32 <= 65535 and converts on fetch), so quaternion + motors fit one block.
BLOCKS = (
    ('pose', [('stateEstimate.' + k, 'float') for k in ('x', 'y', 'z', 'vx', 'vy', 'vz')]),
    ('attitude', [('stateEstimate.q' + k, 'float') for k in 'xyzw'] + [('motor.m%d' % i, 'uint16_t') for i in range(1, 5)]),
    ('imu', [('gyro.' + k, 'float') for k in 'xyz'] + [('acc.' + k, 'float') for k in 'xyz']),
)
TYPE_SIZE = {'float': 4, 'uint16_t': 2}


class ValidatingLink(object):
    """Wraps cflib's link driver: every packet the Crazyflie side sends passes a check before cflib
    dispatches it; malformed ones (longer than CRTP's 30 payload bytes, on a port only a client
    sends on, or log data that is not exactly one of our started blocks) are dropped and counted,
    so cflib's handlers never see them. Everything else is delegated unchanged."""

    def __init__(self, inner, bridge):
        self._inner, self._bridge = inner, bridge

    def __getattr__(self, name):
        return getattr(self._inner, name)

    def receive_packet(self, wait=0):
        deadline = time.monotonic() + wait if wait and wait > 0 else None
        while True:
            remaining = wait if deadline is None else max(0.0, deadline - time.monotonic())
            pk = self._inner.receive_packet(remaining)
            if pk is None:
                return None
            why = self._bridge.malformed(pk)
            if not why:
                return pk
            self._bridge.count_malformed(why)
            if deadline is not None and time.monotonic() >= deadline:
                return None


class CrazyflieBridge(object):
    def __init__(self):
        import cflib.crtp
        from cflib.crazyflie import Crazyflie
        from . import quiet_rospy_deprecations
        quiet_rospy_deprecations()  # cflib's __init__ turned DeprecationWarnings to 'always'
        self._cflib_crtp = cflib.crtp
        P = lambda n, d=None: rospy.get_param('~' + n, d)  # noqa: E731

        def N(name, default):
            """A numeric parameter, or a ValueError naming it."""
            v = P(name, default)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError('~%s = %r must be a finite number' % (name, v))
            return v
        self.uri = str(P('uri', 'radio://0/80/2M/E7E7E7E7E7'))
        if not (self.uri.startswith('radio://') or self.uri.startswith('udp://') or self.uri.startswith('usb://')):
            raise ValueError('~uri = %r: must start with radio://, udp:// or usb://' % self.uri)
        self.level = str(P('command_level', 'attitude'))
        if self.level not in ('attitude', 'motor'):
            raise ValueError('~command_level = %r: must be attitude or motor (bench only)' % self.level)
        self.rotor_count = int(N('rotor_count', 4))
        self.motor_map = [int(m) for m in P('motor_map', [0, 1, 2, 3])]
        if self.rotor_count != 4 or sorted(self.motor_map) != [0, 1, 2, 3]:
            raise ValueError('~motor_map = %r: must be a permutation of 0..3 (rotor i -> motor M(map[i]+1)), '
                             'rotor_count 4' % (self.motor_map,))
        self.curve = ThrustCurve(N('thrust_curve/omega_max', 2500.0), N('thrust_curve/model_factor', 1.0),
                                 N('thrust_curve/max_thrust', 0.575), '~thrust_curve')
        self.sp = SetpointParams(yaw_gain=N('attitude/yaw_gain', 2.0), max_tilt=N('attitude/max_tilt', 0.5),
                                 max_yaw_rate=N('attitude/max_yaw_rate', 3.0),
                                 max_body_rate=N('attitude/max_body_rate', 20.0), max_pwm=int(N('attitude/max_pwm', 60000)))
        self.limits = StateLimits(N('limits/max_position', 100.0), N('limits/max_velocity', 20.0),
                                  math.degrees(N('limits/max_body_rate', 35.0)), N('limits/max_acceleration', 160.0) / 9.81)
        for name, v, lo, hi in (('attitude/yaw_gain', self.sp.yaw_gain, 0.0, 100.0),
                                ('attitude/max_tilt', self.sp.max_tilt, 0.01, 1.2),
                                ('attitude/max_yaw_rate', self.sp.max_yaw_rate, 0.01, 20.0),
                                ('attitude/max_body_rate', self.sp.max_body_rate, 0.01, 100.0),
                                ('attitude/max_pwm', self.sp.max_pwm, 1000, 65535)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and lo <= v <= hi):
                raise ValueError('~%s = %r must be in [%g, %g]' % (name, v, lo, hi))
        for name in ('max_position', 'max_velocity', 'max_body_rate', 'max_acceleration'):
            if N('limits/' + name, 1.0) <= 0.0:
                raise ValueError('~limits/%s must be > 0' % name)
        self.period_ms = int(N('log/period_ms', 10))
        if self.period_ms < 10 or self.period_ms > 2540 or self.period_ms % 10:
            raise ValueError('~log/period_ms = %r: a multiple of 10 in [10, 2540] (the log protocol counts '
                             'periods in 10 ms)' % self.period_ms)
        self.pair_window_ms = int(N('log/pair_window_ms', 5))
        if not 0 <= self.pair_window_ms < self.period_ms:
            raise ValueError('~log/pair_window_ms = %r must be in [0, log/period_ms)' % self.pair_window_ms)
        self.link_timeout = float(N('link_timeout', 0.3))
        self.keepalive_period = float(N('keepalive_period', 0.1))
        self.command_timeout = float(N('command_timeout', 0.3))
        self.command_max_age = float(N('command_max_age', 0.1))
        self.reconnect_period = float(N('reconnect_period', 1.0))
        for name, v, lo, hi in (('link_timeout', self.link_timeout, 0.02, 10.0),
                                ('keepalive_period', self.keepalive_period, 0.01, 0.4),
                                ('command_timeout', self.command_timeout, 0.01, 0.45),
                                ('command_max_age', self.command_max_age, 0.001, 10.0),
                                ('reconnect_period', self.reconnect_period, 0.1, 60.0)):
            if not (math.isfinite(v) and lo <= v <= hi):
                raise ValueError('~%s = %r must be in [%g, %g] s' % (name, v, lo, hi))
        self.stamps = str(P('stamps', 'synced'))
        if self.stamps not in ('synced', 'board', 'arrival'):
            raise ValueError('~stamps = %r: synced | board | arrival' % self.stamps)
        self.clock = BoardClock(N('clock/resync_threshold', 0.1))
        self.unwrap = TimestampUnwrapper()
        self.auto_arm = bool(P('arm_on_connect', False))
        self.board_params = P('board_params', {}) or {}
        if not isinstance(self.board_params, dict) or not all(
                isinstance(k, str) and '.' in k and isinstance(v, (int, float)) and not isinstance(v, bool)
                and math.isfinite(v) for k, v in self.board_params.items()):
            raise ValueError('~board_params = %r: a map of Crazyflie parameter names (group.name) to finite '
                             'numbers' % (self.board_params,))
        self.command_source = str(P('command_source', ''))
        ns = rospy.get_namespace().strip('/')
        self.world_frame = str(P('world_frame', 'world'))
        self.body_frame = str(P('body_frame', (ns + '/base_link') if ns else 'base_link'))
        self.publish_tf = bool(P('publish_tf', False))

        self.lock = threading.RLock()
        self.counts = collections.OrderedDict((k, 0) for k in (
            'rx_states', 'rx_malformed', 'rx_rejected', 'tx_setpoints', 'tx_keepalive', 'tx_rejected', 'tx_stale',
            'tx_blocked', 'link_losses', 'connects'))
        self.malformed_kinds = collections.Counter()
        self.block_sizes = {}  # cflib log block id -> payload size (bytes incl. id and timestamp)
        self.samples = {}      # block name -> (board ms, values)
        self.published = collections.deque(maxlen=200)  # (stamp ns, wall time) of published states
        self.connected = False
        self.armed = False
        self.estop = False
        self.last_rx_wall = None
        self.link_healthy = False
        self.last_setpoint = None
        self.last_sent_wall = 0.0
        self.last_command_wall = 0.0
        self.yaw_now = 0.0
        self.next_connect = 0.0
        self.connecting = False

        self.odom_pub = rospy.Publisher('odometry', Odometry, queue_size=10, tcp_nodelay=True)
        self.imu_pub = rospy.Publisher('imu', Imu, queue_size=10, tcp_nodelay=True)
        self.measured_pub = rospy.Publisher('motor_speed/measured', RotorSpeeds, queue_size=10, tcp_nodelay=True)
        self.status_pub = rospy.Publisher('~status', String, queue_size=2, latch=True)
        if self.publish_tf:
            rospy.logwarn('crazyflie_bridge: ~publish_tf true, but tf is not published by this Python node (Debian '
                          '12 ships no Python tf2_msgs); run a tf relay from odometry if rviz needs world -> %s'
                          % self.body_frame)
        if self.level == 'attitude':
            rospy.Subscriber('command/attitude_thrust', AttitudeThrust, self.on_attitude, queue_size=10, tcp_nodelay=True)
        else:
            rospy.Subscriber('motor_speed/command', RotorSpeeds, self.on_motor, queue_size=10, tcp_nodelay=True)
        rospy.Service('~arm', SetBool, self.srv_arm)
        rospy.Service('~emergency_stop', Trigger, self.srv_estop)

        # Every link cflib opens goes through ValidatingLink.
        orig = cflib.crtp.get_link_driver
        cflib.crtp.get_link_driver = lambda *a, **k: self._wrap(orig(*a, **k))
        cflib.crtp.init_drivers()
        self.cf = Crazyflie(rw_cache=None)
        self.cf.fully_connected.add_callback(self.on_connected)
        self.cf.connection_failed.add_callback(lambda uri, msg: self.on_disconnected('connection failed: %s' % msg))
        self.cf.connection_lost.add_callback(lambda uri, msg: self.on_disconnected('connection lost: %s' % msg))
        self.cf.disconnected.add_callback(lambda uri: self.on_disconnected('disconnected'))
        self.connect()
        # Link monitor and keep-alive on the wall clock (a rospy.Timer would follow /clock).
        threading.Thread(target=self.tick_loop, daemon=True).start()
        threading.Thread(target=self.status_loop, daemon=True).start()

    # -- link
    def _wrap(self, link):
        return None if link is None else ValidatingLink(link, self)

    def connect(self):
        rospy.loginfo('crazyflie_bridge: connecting to %s', self.uri)
        with self.lock:
            self.connecting = True
            # A connection (TOC and parameter download) gets 5 s before the next attempt.
            self.next_connect = time.monotonic() + max(self.reconnect_period, 5.0)
        self.cf.open_link(self.uri)

    def on_disconnected(self, why):
        with self.lock:
            if self.connecting and not self.connected and why == 'disconnected':
                return  # cflib closes any previous link when it opens one
            was = self.connected
            self.connected = False
            self.connecting = False
            self.block_sizes = {}
            self.next_connect = time.monotonic() + self.reconnect_period
        if was:
            rospy.logerr('crazyflie_bridge: %s (%s): commands stopped', why, self.uri)
        else:
            rospy.logwarn_throttle(5.0, 'crazyflie_bridge: %s (%s), retrying every %.1f s' % (why, self.uri, self.reconnect_period))

    def on_connected(self, uri):
        from cflib.crazyflie.log import LogConfig
        toc = self.cf.log.toc
        configs = []
        for name, variables in BLOCKS:
            lc = LogConfig(name=name, period_in_ms=self.period_ms)
            for var, fetch in variables:
                if toc.get_element_by_complete_name(var) is None:
                    rospy.logerr('crazyflie_bridge: the Crazyflie has no log variable %s (firmware too old, or not '
                                 'a Crazyflie): no state', var)
                    return
                lc.add_variable(var, fetch)
            lc.data_received_cb.add_callback(self.on_log)
            lc.error_cb.add_callback(lambda conf, msg: rospy.logerr('crazyflie_bridge: log block %s: %s' % (conf.name, msg)))
            configs.append(lc)
        with self.lock:
            for lc in configs:
                self.cf.log.add_config(lc)
                self.block_sizes[lc.id] = 4 + sum(TYPE_SIZE[f] for _, f in dict(BLOCKS)[lc.name])
            self.connected = True
            self.connecting = False
            self.counts['connects'] += 1
            self.samples = {}
        ptoc = self.cf.param.toc
        for name in sorted(self.board_params):
            if ptoc.get_element_by_complete_name(name) is None:
                rospy.logerr('crazyflie_bridge: ~board_params: the Crazyflie has no parameter %s: not set' % name)
                continue
            self.cf.param.set_value(name, self.board_params[name])
            rospy.loginfo('crazyflie_bridge: set Crazyflie parameter %s = %s' % (name, self.board_params[name]))
        for lc in configs:
            lc.start()
        rospy.loginfo('crazyflie_bridge: connected to %s, %d log blocks at %d ms', uri, len(configs), self.period_ms)
        # crtp_commander_rpyt.c keeps thrust locked until a zero-thrust setpoint arrives.
        self.cf.commander.send_setpoint(0.0, 0.0, 0.0, 0)
        if self.auto_arm:
            self.arm(True)

    def malformed(self, pk):
        """'' if the packet may go to cflib, else the kind of malformation."""
        if len(pk.data) > crtp.MAX_DATA:
            return 'oversized'
        if pk.port not in crtp.PORTS_FROM_CRAZYFLIE:
            return 'client_port'
        if pk.port == crtp.PORT_LOGGING and pk.channel == crtp.LOG_DATA:
            with self.lock:
                size = self.block_sizes.get(pk.data[0]) if len(pk.data) else None
            if size is None:
                return 'unknown_block'
            if len(pk.data) != size:
                return 'truncated'
        return ''

    def count_malformed(self, why):
        with self.lock:
            self.counts['rx_malformed'] += 1
            self.malformed_kinds[why] += 1
        rospy.logwarn_throttle(1.0, 'crazyflie_bridge: dropped malformed CRTP packets (%s; %d so far)'
                               % (', '.join('%s %d' % kv for kv in sorted(self.malformed_kinds.items())),
                                  self.counts['rx_malformed']))

    # -- state in (cflib's incoming thread)
    def on_log(self, ts24, data, conf):
        wall = time.time()
        with self.lock:
            self.last_rx_wall = wall
            self.samples[conf.name] = (self.unwrap.unwrap(ts24), data)
            if len(self.samples) < len(BLOCKS):
                return
            times = [t for t, _ in self.samples.values()]
            if max(times) - min(times) > self.pair_window_ms:
                # Not one cycle yet (blocks of different cycles): keep only the newest samples.
                newest = max(times)
                self.samples = {k: s for k, s in self.samples.items() if newest - s[0] <= self.pair_window_ms}
                return
            samples, self.samples = self.samples, {}
        values = {}
        for _, d in samples.values():
            values.update(d)
        why = check_state(values, self.limits)
        if why:
            with self.lock:
                self.counts['rx_rejected'] += 1
            rospy.logwarn_throttle(1.0, 'crazyflie_bridge: state rejected: %s' % why)
            return
        p, q, v_b, w, a = state_from_log(values)
        stamps = {k: self.stamp(t, wall) for k, (t, _) in samples.items()}
        with self.lock:
            self.yaw_now = rpy_from_matrix(quat_to_matrix(*q))[2]
            self.counts['rx_states'] += 1
            self.published.append((stamps['pose'].to_nsec(), wall))
        self.publish_state(stamps, p, q, v_b, w, a, values)

    def stamp(self, board_ms, wall):
        if self.stamps == 'board':
            return rospy.Time(nsecs=int(board_ms) * 1000000)
        if self.stamps == 'arrival':
            return rospy.Time.now()
        now = rospy.Time.now().to_sec()
        return rospy.Time.from_sec(self.clock.to_host(int(board_ms) * 1000, now))

    def publish_state(self, stamps, p, q, v_b, w, a, values):
        o = Odometry()
        o.header.stamp = stamps['pose']
        o.header.frame_id = self.world_frame
        o.child_frame_id = self.body_frame
        o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z = p
        (o.pose.pose.orientation.x, o.pose.pose.orientation.y, o.pose.pose.orientation.z,
         o.pose.pose.orientation.w) = q
        o.twist.twist.linear.x, o.twist.twist.linear.y, o.twist.twist.linear.z = v_b
        o.twist.twist.angular.x, o.twist.twist.angular.y, o.twist.twist.angular.z = w
        i = Imu()
        i.header.stamp = stamps['imu']
        i.header.frame_id = self.body_frame
        i.orientation = o.pose.pose.orientation
        i.angular_velocity.x, i.angular_velocity.y, i.angular_velocity.z = w
        i.linear_acceleration.x, i.linear_acceleration.y, i.linear_acceleration.z = a
        r = RotorSpeeds()
        r.header.stamp = stamps['attitude']
        # The Crazyflie has no speed sensor: the commanded PWM through the curve (steady state).
        r.angular_velocities = [self.curve.omega_from_pwm(values['motor.m%d' % (self.motor_map[k] + 1)])
                                for k in range(self.rotor_count)]
        self.odom_pub.publish(o)
        self.imu_pub.publish(i)
        self.measured_pub.publish(r)

    # -- commands out
    def may_command(self):
        return self.connected and self.link_healthy and self.armed and not self.estop

    def answers_state(self, stamp, wall):
        ns = stamp.to_nsec()
        with self.lock:
            for s, w in reversed(self.published):
                if s == ns:
                    return wall - w <= self.command_max_age
        return False

    def source_ok(self, event):
        return not self.command_source or event.get('callerid', '') == self.command_source

    def on_attitude(self, m, *_):
        wall = time.time()
        if not self.source_ok(m._connection_header or {}):
            return
        if not self.answers_state(m.header.stamp, wall):
            with self.lock:
                self.counts['tx_stale'] += 1
            return
        q = (m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w)
        with self.lock:
            yaw_now = self.yaw_now
        r = setpoint_from_attitude(q, (m.body_rate.x, m.body_rate.y, m.body_rate.z),
                                   (m.thrust.x, m.thrust.y, m.thrust.z), yaw_now, self.curve, self.sp)
        if isinstance(r, str):
            with self.lock:
                self.counts['tx_rejected'] += 1
            rospy.logwarn_throttle(1.0, 'crazyflie_bridge: command/attitude_thrust rejected: %s' % r)
            return
        roll, pitch, yaw_rate, pwm, notes = r
        for n in notes:
            rospy.logwarn_throttle(1.0, 'crazyflie_bridge: command/attitude_thrust: %s' % n)
        self.send_setpoint((roll, pitch, yaw_rate, pwm), wall, keepalive=False)

    def on_motor(self, m, *_):
        wall = time.time()
        if not self.source_ok(m._connection_header or {}):
            return
        if not self.answers_state(m.header.stamp, wall):
            with self.lock:
                self.counts['tx_stale'] += 1
            return
        w = list(m.angular_velocities)
        if len(w) != self.rotor_count or not all(math.isfinite(x) and 0.0 <= x <= 1.1 * self.curve.omega_max for x in w):
            with self.lock:
                self.counts['tx_rejected'] += 1
            rospy.logwarn_throttle(1.0, 'crazyflie_bridge: motor_speed/command rejected: need %d finite speeds in '
                                   '[0, 1.1 thrust_curve/omega_max]' % self.rotor_count)
            return
        with self.lock:
            if not self.may_command():
                self.counts['tx_blocked'] += 1
                return
            self.last_command_wall = wall
            self.counts['tx_setpoints'] += 1
        for i, omega in enumerate(w):
            self.cf.param.set_value('motorPowerSet.m%d' % (self.motor_map[i] + 1), self.curve.pwm_from_omega(omega))

    def send_setpoint(self, sp, wall, keepalive):
        with self.lock:
            if not self.may_command():
                if not keepalive:
                    self.counts['tx_blocked'] += 1
                return
            if not keepalive:
                self.last_setpoint = sp
                self.last_command_wall = wall
            self.last_sent_wall = wall
            self.counts['tx_keepalive' if keepalive else 'tx_setpoints'] += 1
            self.cf.commander.send_setpoint(*sp)

    def tick_loop(self):
        while not rospy.is_shutdown():
            self.tick()
            time.sleep(0.01)

    def tick(self):
        """100 Hz on the wall clock: link monitor, keep-alive, reconnect."""
        now = time.time()
        with self.lock:
            healthy = self.connected and self.last_rx_wall is not None and now - self.last_rx_wall <= self.link_timeout
            if self.link_healthy and not healthy:
                self.counts['link_losses'] += 1
                rospy.logerr('crazyflie_bridge: link lost (no log data for %.2f s > link_timeout %.2f s): commands '
                             'stopped, no state published (the controller\'s stale-odometry failsafe engages; the '
                             'Crazyflie\'s commander watchdog levels it after 0.5 s and stops the motors after 2 s)'
                             % (now - (self.last_rx_wall or now), self.link_timeout))
            elif healthy and not self.link_healthy:
                rospy.loginfo('crazyflie_bridge: link healthy')
            self.link_healthy = healthy
            # Keep-alive: the firmware levels after 500 ms without a setpoint. Repeat the last
            # setpoint while the controller is alive (answered within command_timeout) but slower
            # than keepalive_period; a silent controller gets no keep-alive: the watchdog acts.
            if (self.level == 'attitude' and self.last_setpoint is not None and self.may_command()
                    and now - self.last_sent_wall >= self.keepalive_period
                    and now - self.last_command_wall <= self.command_timeout):
                self.send_setpoint(self.last_setpoint, now, keepalive=True)
            reconnect = not self.connected and time.monotonic() >= self.next_connect
            # A UDP link never reports a loss (and a restarted Crazyflie does not know our log
            # blocks): silent for reconnect_after -> open the link again.
            if (self.connected and self.last_rx_wall is not None
                    and now - self.last_rx_wall > max(2.0, 2.0 * self.link_timeout)):
                rospy.logerr('crazyflie_bridge: no log data for %.1f s: reconnecting' % (now - self.last_rx_wall))
                self.connected = False
                self.block_sizes = {}
                self.last_rx_wall = None
                reconnect = True
        if reconnect:
            try:
                self.cf.close_link()
            except Exception:  # noqa: BLE001 (cflib may raise anything on a dead link)
                pass
            self.connect()

    # -- arming, emergency stop
    def arm(self, on):
        with self.lock:
            if not self.connected:
                return False, 'not connected to %s' % self.uri
            self.armed = bool(on)
            if on:
                self.estop = False
        self.cf.supervisor.send_arming_request(bool(on))
        if on:
            self.cf.commander.send_setpoint(0.0, 0.0, 0.0, 0)  # unlock thrust
            if self.level == 'motor':
                for i in range(1, 5):
                    self.cf.param.set_value('motorPowerSet.m%d' % i, 0)
                self.cf.param.set_value('motorPowerSet.enable', 1)
        else:
            self.cf.commander.send_stop_setpoint()
            if self.level == 'motor':
                self.cf.param.set_value('motorPowerSet.enable', 0)
        rospy.loginfo('crazyflie_bridge: %s', 'armed' if on else 'disarmed')
        return True, 'armed' if on else 'disarmed'

    def srv_arm(self, req):
        ok, msg = self.arm(req.data)
        return SetBoolResponse(success=ok, message=msg)

    def srv_estop(self, _req):
        with self.lock:
            self.estop = True
            self.armed = False
            connected = self.connected
        rospy.logerr('crazyflie_bridge: EMERGENCY STOP requested: motors off, commands blocked until ~arm true')
        if connected:
            self.cf.commander.send_stop_setpoint()
            self.cf.supervisor.send_emergency_stop()
            if self.level == 'motor':
                self.cf.param.set_value('motorPowerSet.enable', 0)
        return TriggerResponse(success=connected, message='emergency stop sent' if connected else
                               'emergency stop latched, but not connected: nothing could be sent')

    # -- status
    def status_loop(self):
        while not rospy.is_shutdown():
            with self.lock:
                kv = [('link', 'healthy' if self.link_healthy else 'lost'), ('connected', int(self.connected)),
                      ('armed', int(self.armed)), ('estop', int(self.estop)), ('level', self.level)]
                kv += list(self.counts.items())
                kv += [('rx_malformed_' + k, v) for k, v in sorted(self.malformed_kinds.items())]
                kv.append(('clock_resyncs', self.clock.resyncs))
            self.status_pub.publish(String(data=' '.join('%s=%s' % x for x in kv)))
            time.sleep(0.2)

    def shutdown(self):
        with self.lock:
            connected = self.connected
        if connected:
            try:
                if self.level == 'motor':
                    self.cf.param.set_value('motorPowerSet.enable', 0)
                self.cf.commander.send_stop_setpoint()
            except Exception:  # noqa: BLE001
                pass
        self.cf.close_link()


def main():
    rospy.init_node('crazyflie_bridge')
    import logging
    logging.basicConfig(level=logging.WARNING)  # cflib's own warnings to stderr
    try:
        b = CrazyflieBridge()
    except ValueError as e:
        rospy.logfatal('crazyflie_bridge: %s', e)
        raise SystemExit(1)
    rospy.on_shutdown(b.shutdown)
    rospy.spin()


if __name__ == '__main__':
    main()
