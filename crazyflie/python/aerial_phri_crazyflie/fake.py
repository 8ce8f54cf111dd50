"""fake_crazyflie (test helper node): a Crazyflie 2.x as cflib sees it over UDP, with aerial_phri's
simulator behind it, as test/ros/bridge/board_emulator.cpp is for MAVLink.

  ~mode: sim       state from the simulator (~sim_ns/odometry, ~sim_ns/imu); the on-board
                   controller (onboard_pid.py, the firmware's controller_pid) turns the newest
                   setpoint into motor PWMs at every state, published as rotor speeds on
                   ~sim_ns/motor_speed/command stamped with the state (board time = sim time, so
                   it is the simulator's lockstep participant). Log blocks go out at the states
                   whose board time is a multiple of the block period; with ~lockstep the fake then
                   waits (at most ~lockstep_wait s wall) for the bridge's next setpoint before it
                   answers, so the command answering that state is the one applied to it.
  ~mode: scripted  log values from ~inject (std_msgs/String, JSON {"stateEstimate.x": 1.0, ...},
                   the Crazyflie's own units), sent on the wall clock at each block's period;
                   board time = wall ms since start + ~board_time_offset_ms (24-bit wrap tests).
Test hooks: ~mute (std_msgs/Bool: the downlink stops, setpoints still counted), ~fuzz
(std_msgs/UInt32: that many malformed datagrams, crtp_server.CrtpServer.junk), ~setpoints
(std_msgs/String JSON per received setpoint), ~status (std_msgs/String JSON, 5 Hz).
Commander watchdog as the firmware's commander.c: no setpoint for 500 ms (board time) -> level
(roll = pitch = yaw rate = 0), for 2000 ms -> motors off. Thrust locked until a zero-thrust
setpoint (crtp_commander_rpyt.c), motors only while armed (supervisor), emergency stop -> locked
(a real Crazyflie then needs a restart; the fake unlocks on the next arming request).
Bench mode: params motorPowerSet.enable = 1 and motorPowerSet.m1..m4 set the PWMs directly.
"""
import json
import math
import random
import threading
import time

import rospy
from std_msgs.msg import Bool, String, UInt32
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu

from aerial_phri.msg import RotorSpeeds
from . import crtp
from .crtp_server import CrtpServer
from .onboard_pid import OnboardController, DEFAULT_GAINS
from .thrust_curve import ThrustCurve

G = 9.81  # m/s^2 per g (the Crazyflie's acc.* unit)
MIN_THRUST, MAX_THRUST = 1000, 60000  # crtp_commander_rpyt.c
WDT_STABILIZE_MS, WDT_SHUTDOWN_MS = 500, 2000  # commander.c

LOG_SPEC = ([('stateEstimate.' + n, crtp.LOG_FLOAT, 0.0) for n in ('x', 'y', 'z', 'vx', 'vy', 'vz')] +
            [('stateEstimate.qx', crtp.LOG_FLOAT, 0.0), ('stateEstimate.qy', crtp.LOG_FLOAT, 0.0),
             ('stateEstimate.qz', crtp.LOG_FLOAT, 0.0), ('stateEstimate.qw', crtp.LOG_FLOAT, 1.0)] +
            [('gyro.' + n, crtp.LOG_FLOAT, 0.0) for n in 'xyz'] +
            [('acc.x', crtp.LOG_FLOAT, 0.0), ('acc.y', crtp.LOG_FLOAT, 0.0), ('acc.z', crtp.LOG_FLOAT, 1.0)] +
            [('motor.m%d' % i, 3, 0) for i in range(1, 5)] +          # uint32, as the firmware
            [('pm.vbat', crtp.LOG_FLOAT, 4.0)])
PARAM_SPEC = ([('motorPowerSet.enable', crtp.PARAM_UINT8, 0)] +
              [('motorPowerSet.m%d' % i, crtp.PARAM_UINT16, 0) for i in range(1, 5)] +
              [('flightmode.stabModeYaw', crtp.PARAM_UINT8, 0), ('commander.enHighLevel', crtp.PARAM_UINT8, 0),
               ('stabilizer.controller', crtp.PARAM_UINT8, 1)] +
              # The on-board PID gains under the firmware's names (attitude_pid_controller.c).
              [('%s.%s_%s' % (group, axis, g), crtp.PARAM_FLOAT, DEFAULT_GAINS[axis + suffix][i])
               for group, suffix in (('pid_attitude', ''), ('pid_rate', '_rate'))
               for axis in ('roll', 'pitch', 'yaw') for i, g in enumerate(('kp', 'ki', 'kd'))])


def rpy_from_quat(x, y, z, w):
    """ZYX Euler (roll, pitch, yaw), rad, own atan2 code (docs/conventions.md)."""
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def rotate(q, v):
    """R(q) v for q = (x, y, z, w)."""
    x, y, z, w = q
    tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + y * tz - z * ty, v[1] + w * ty + z * tx - x * tz, v[2] + w * tz + x * ty - y * tx)


class FakeCrazyflie(object):
    def __init__(self):
        p = lambda n, d: rospy.get_param('~' + n, d)  # noqa: E731
        self.mode = p('mode', 'sim')
        if self.mode not in ('sim', 'scripted'):
            raise ValueError('~mode must be sim or scripted (got %r)' % self.mode)
        self.lockstep = bool(p('lockstep', True))
        self.lockstep_wait = float(p('lockstep_wait', 0.5))
        self.require_arming = bool(p('require_arming', True))
        self.board_offset_ms = int(p('board_time_offset_ms', 0))
        self.motor_map = [int(m) for m in p('motor_map', [0, 1, 2, 3])]  # rotor i -> motor M(map[i]+1)
        self.curve = ThrustCurve(float(p('thrust_curve/omega_max', 2500.0)),
                                 float(p('thrust_curve/model_factor', 1.0)), None, '~thrust_curve')
        gains = {k: tuple(float(x) for x in p('onboard/' + k, list(v))) for k, v in DEFAULT_GAINS.items()}
        # Motors M1..M4 of the Crazyflie 2.x: front right, back right, back left, front left, x layout;
        # M1, M3 counter-clockwise seen from above (urdf/crazyflie_x.urdf rotors 0..3).
        arm = 0.0325269119
        xy = p('onboard/motor_xy', [[arm, -arm], [-arm, -arm], [-arm, arm], [arm, arm]])
        spin = p('onboard/motor_spin', [1, -1, 1, -1])
        self.ctl = OnboardController([tuple(v) for v in xy], spin, gains)
        self.lock = threading.RLock()
        self.setpoint_event = threading.Condition(self.lock)
        self.setpoint_seq = 0
        self.setpoint = None          # (roll, pitch standard, yaw rate, thrust) as received
        self.setpoint_board_ms = None
        self.thrust_locked = True
        self.armed = not self.require_arming
        self.estop = False
        self.motor_set = {'enable': 0, 'm1': 0, 'm2': 0, 'm3': 0, 'm4': 0}
        self.pwm = [0, 0, 0, 0]
        self.board_ms = 0
        self.mute_wall = None
        self.last_setpoint_wall = None
        self.setpoints_after_mute = 0
        self.waits_timed_out = 0
        self.imu_by_stamp = {}
        self.last_state_ns, self.last_answer = None, None
        self.wait_for_client = bool(p('wait_for_client', True))
        self.wait_for_blocks = int(p('wait_for_blocks', 3))
        self.motors_injected = False
        self.server = CrtpServer((p('bind_address', '127.0.0.1'), int(p('port', 19850))), LOG_SPEC, PARAM_SPEC)
        for group, pids in (('pid_attitude', self.ctl.att), ('pid_rate', self.ctl.rate)):
            for axis, pid in zip(('roll', 'pitch', 'yaw'), pids):
                for g in ('kp', 'ki', 'kd'):
                    self.server.param_by_name['%s.%s_%s' % (group, axis, g)].value = getattr(pid, g)
        self.server.on_setpoint = self.on_setpoint
        self.server.on_param = self.on_param
        self.server.on_arm = self.on_arm
        self.server.on_estop = self.on_estop
        self.setpoint_pub = rospy.Publisher('~setpoints', String, queue_size=200)
        self.status_pub = rospy.Publisher('~status', String, queue_size=2, latch=True)
        rospy.Subscriber('~mute', Bool, self.on_mute, queue_size=2)
        rospy.Subscriber('~fuzz', UInt32, self.on_fuzz, queue_size=2)
        self.rng = random.Random(int(p('fuzz_seed', 7)))
        if self.mode == 'sim':
            ns = p('sim_ns', 'sim_quad')
            self.command_pub = rospy.Publisher(ns + '/motor_speed/command', RotorSpeeds, queue_size=10, tcp_nodelay=True)
            rospy.Subscriber(ns + '/imu', Imu, self.on_imu, queue_size=50, tcp_nodelay=True)
            rospy.Subscriber(ns + '/odometry', Odometry, self.on_odometry, queue_size=50, tcp_nodelay=True)
        else:
            rospy.Subscriber('~inject', String, self.on_inject, queue_size=10)
            self.t0 = time.monotonic()
            threading.Thread(target=self.scripted_loop, daemon=True).start()
        rospy.Timer(rospy.Duration(0.2), lambda e: self.publish_status())

    # -- CRTP callbacks (server thread)
    def on_setpoint(self, kind, values):
        with self.lock:
            now = time.time()
            self.last_setpoint_wall = now
            if self.mute_wall is not None:
                self.setpoints_after_mute += 1
            if kind == 'rpyt':
                roll, pitch_wire, yawrate, thrust = values
                if thrust == 0:
                    self.thrust_locked = False
                ok = all(math.isfinite(v) for v in (roll, pitch_wire, yawrate))
                t = 0 if (self.thrust_locked or thrust < MIN_THRUST or not ok) else min(thrust, MAX_THRUST)
                # The firmware reads the wire pitch in its legacy sign (nose up > 0); cflib's
                # send_setpoint negated the caller's pitch, so the standard pitch is -pitch_wire.
                self.setpoint = (roll, -pitch_wire, yawrate, t) if ok else None
            elif kind == 'stop':
                self.setpoint = None
            elif kind == 'notify_stop':
                pass  # priority lowered: the current setpoint ages into the watchdog
            self.setpoint_board_ms = self.board_ms if kind != 'notify_stop' else self.setpoint_board_ms
            self.setpoint_seq += 1
            self.setpoint_event.notify_all()
        msg = {'wall': now, 'kind': kind, 'values': list(values)}
        self.setpoint_pub.publish(String(data=json.dumps(msg)))

    def on_param(self, name, value):
        with self.lock:
            if name.startswith('motorPowerSet.'):
                self.motor_set[name.split('.')[1]] = int(value)
            elif name.startswith('pid_attitude.') or name.startswith('pid_rate.'):
                group, key = name.split('.')
                axis, gain = key.split('_')
                pid = (self.ctl.att if group == 'pid_attitude' else self.ctl.rate)[('roll', 'pitch', 'yaw').index(axis)]
                setattr(pid, gain, float(value))

    def on_arm(self, arm):
        with self.lock:
            if arm:
                self.estop = False
            self.armed = bool(arm)
            return True

    def on_estop(self):
        with self.lock:
            self.estop = True
            self.armed = False
            self.setpoint = None

    # -- test hooks
    def on_mute(self, m):
        with self.lock:
            self.server.muted = bool(m.data)
            self.mute_wall = time.time() if m.data else None
            self.setpoints_after_mute = 0

    def on_fuzz(self, m):
        kinds = ['truncated', 'unknown_block', 'oversized', 'client_port']
        for i in range(int(m.data)):
            self.server.send_raw(self.server.junk(self.rng, kinds[i % 4]))
            if i % 20 == 19:
                time.sleep(0.002)  # spread over the link like a noisy radio, not one burst
        self.publish_status()

    def on_inject(self, m):
        values = json.loads(m.data)
        self.motors_injected = self.motors_injected or any(k.startswith('motor.') for k in values)
        with self.server.lock:
            for name, v in values.items():
                self.server.log_by_name[name].value = v

    def publish_status(self):
        with self.lock:
            s = dict(self.server.counts)
            s.update(armed=self.armed, estop=self.estop, thrust_locked=self.thrust_locked,
                     mute_wall=self.mute_wall, last_setpoint_wall=self.last_setpoint_wall,
                     setpoints_after_mute=self.setpoints_after_mute, waits_timed_out=self.waits_timed_out,
                     motor_set=self.motor_set, pwm=self.pwm, board_ms=self.board_ms,
                     blocks=len(self.server.started_blocks()))
        self.status_pub.publish(String(data=json.dumps(s)))

    # -- the firmware's commander watchdog and the motors
    def effective_setpoint(self):
        if self.setpoint is None or self.setpoint_board_ms is None:
            return None
        age = self.board_ms - self.setpoint_board_ms
        if age > WDT_SHUTDOWN_MS:
            return None
        if age > WDT_STABILIZE_MS:
            return (0.0, 0.0, 0.0, self.setpoint[3])
        return self.setpoint

    def motors(self, rpy_deg, gyro_dps, dt):
        with self.lock:
            if not self.armed or self.estop:
                self.ctl.reset(rpy_deg)
                self.pwm = [0, 0, 0, 0]
            elif self.motor_set['enable']:
                self.pwm = [self.motor_set['m%d' % i] for i in range(1, 5)]
            else:
                self.pwm = self.ctl.update(self.effective_setpoint(), rpy_deg, gyro_dps, dt)
            if not self.motors_injected:
                for i, v in enumerate(self.pwm):
                    self.server.log_by_name['motor.m%d' % (i + 1)].value = v
            return list(self.pwm)

    # -- sim mode
    def on_imu(self, m):
        with self.lock:
            self.imu_by_stamp[m.header.stamp.to_nsec()] = m
            if len(self.imu_by_stamp) > 50:
                for k in sorted(self.imu_by_stamp)[:-20]:
                    del self.imu_by_stamp[k]

    def on_odometry(self, o):
        t_ns = o.header.stamp.to_nsec()
        if t_ns == self.last_state_ns and self.last_answer is not None:
            self.command_pub.publish(self.last_answer)  # the simulator republished t_k (a timeout)
            return
        # Hold the first state until a client runs its log blocks: the flight starts with the
        # bridge connected (the simulator waits, republishing t_0).
        while self.wait_for_client and len(self.server.started_blocks()) < self.wait_for_blocks \
                and not rospy.is_shutdown():
            time.sleep(0.01)
        deadline = time.time() + 0.2
        imu = None
        while imu is None and time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                imu = self.imu_by_stamp.pop(t_ns, None)
            if imu is None:
                time.sleep(0.0002)
        q = (o.pose.pose.orientation.x, o.pose.pose.orientation.y, o.pose.pose.orientation.z, o.pose.pose.orientation.w)
        v_b = (o.twist.twist.linear.x, o.twist.twist.linear.y, o.twist.twist.linear.z)
        w_b = (o.twist.twist.angular.x, o.twist.twist.angular.y, o.twist.twist.angular.z)
        v_w = rotate(q, v_b)
        gyro = tuple(math.degrees(w) for w in w_b)
        dt = 0.002 if self.board_ms == 0 else max(1e-4, (t_ns / 1e6 - self.board_ms) / 1e3)
        with self.lock:
            self.board_ms = t_ns // 1000000
            vals = self.server.log_by_name
            for k, v in zip(('x', 'y', 'z'), (o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z)):
                vals['stateEstimate.' + k].value = v
            for k, v in zip(('vx', 'vy', 'vz'), v_w):
                vals['stateEstimate.' + k].value = v
            for k, v in zip(('qx', 'qy', 'qz', 'qw'), q):
                vals['stateEstimate.' + k].value = v
            for k, v in zip('xyz', gyro):
                vals['gyro.' + k].value = v
            if imu is not None:
                a = imu.linear_acceleration
                for k, v in zip('xyz', (a.x, a.y, a.z)):
                    vals['acc.' + k].value = v / G
            due = [b for b in self.server.started_blocks() if b.period_ms > 0 and t_ns % (b.period_ms * 1000000) == 0]
            seq = self.setpoint_seq
            for b in due:
                self.server.send_log(b, self.board_ms)
            if due and self.lockstep and not self.server.muted:
                # The bridge answers these logs with one setpoint (the controller's answer).
                if not self.setpoint_event.wait_for(lambda: self.setpoint_seq != seq, self.lockstep_wait):
                    self.waits_timed_out += 1
        rpy = tuple(math.degrees(a) for a in rpy_from_quat(*q))
        pwm = self.motors(rpy, gyro, dt)
        out = RotorSpeeds()
        out.header.stamp = o.header.stamp
        out.angular_velocities = [self.curve.omega_from_pwm(pwm[self.motor_map[i]]) for i in range(4)]
        self.last_state_ns, self.last_answer = t_ns, out
        self.command_pub.publish(out)

    # -- scripted mode
    def scripted_loop(self):
        next_due = {}
        while not rospy.is_shutdown():
            now_ms = int((time.monotonic() - self.t0) * 1000.0) + self.board_offset_ms
            with self.lock:
                self.board_ms = now_ms
            vals = self.server.log_by_name
            rpy = tuple(math.degrees(a) for a in rpy_from_quat(*(vals['stateEstimate.q' + k].value for k in 'xyzw')))
            self.motors(rpy, tuple(vals['gyro.' + k].value for k in 'xyz'), 0.01)
            for b in self.server.started_blocks():
                if now_ms >= next_due.get(b.ident, 0):
                    with self.server.lock:
                        self.server.send_log(b, now_ms)
                    next_due[b.ident] = now_ms + b.period_ms
            time.sleep(0.002)


def main():
    rospy.init_node('fake_crazyflie')
    try:
        FakeCrazyflie()
    except ValueError as e:
        rospy.logfatal('fake_crazyflie: %s', e)
        raise SystemExit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
