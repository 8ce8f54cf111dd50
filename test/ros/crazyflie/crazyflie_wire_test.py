#!/usr/bin/python3
"""crazyflie_bridge against the fake Crazyflie (crazyflie_wire.test). Expected values come from
this file's own math (rotation matrices built from Euler angles, the documented curve), not from the
bridge's code: the Crazyflie's right-handed z-up world and x-forward, y-left, z-up body map 1:1 to
`world` / `<ns>/base_link`; stateEstimate.v* is in the world frame (odometry twist is body);
gyro.* deg/s, acc.* g; motor PWM -> Omega = omega_max PWM / 65535 (model_factor 1: f = u^2,
Omega = omega_max sqrt(f))."""
import json
import math
import threading
import time
import unittest
import warnings

import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu
from std_msgs.msg import Bool, String, UInt32
from std_srvs.srv import SetBool, Trigger

from aerial_phri.msg import AttitudeThrust, RotorSpeeds

TOL = 2e-5          # float32 on the wire
LINK_TIMEOUT = 0.3  # config/crazyflie_bridge.yaml


def rot_zyx(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), written out (rows)."""
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    return ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))


def quat_from_euler(roll, pitch, yaw):
    """(x, y, z, w) of Rz Ry Rx by the half-angle product formula."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def parse_status(s):
    return dict(kv.split('=', 1) for kv in s.split())


class Wire(unittest.TestCase):
    def setUp(self):
        rospy.init_node('crazyflie_wire_test')
        self.lock = threading.Lock()
        self.odom, self.imu, self.measured = [], [], []
        self.status, self.fake, self.fake_motor = {}, {}, {}
        self.setpoints = []
        rospy.Subscriber('/cf/odometry', Odometry, lambda m: self._add(self.odom, m), queue_size=1000)
        rospy.Subscriber('/cf/imu', Imu, lambda m: self._add(self.imu, m), queue_size=1000)
        rospy.Subscriber('/cf/motor_speed/measured', RotorSpeeds, lambda m: self._add(self.measured, m), queue_size=1000)
        rospy.Subscriber('/cf/crazyflie_bridge/status', String, lambda m: self.status.update(parse_status(m.data)))
        rospy.Subscriber('/cf_motor/crazyflie_bridge/status', String, lambda m: setattr(self, 'motor_status', parse_status(m.data)))
        rospy.Subscriber('/fake_crazyflie/status', String, lambda m: setattr(self, 'fake', json.loads(m.data)))
        rospy.Subscriber('/fake_motor/status', String, lambda m: setattr(self, 'fake_motor', json.loads(m.data)))
        rospy.Subscriber('/fake_crazyflie/setpoints', String, lambda m: self._add(self.setpoints, json.loads(m.data)),
                         queue_size=1000)
        self.inject = rospy.Publisher('/fake_crazyflie/inject', String, queue_size=10, latch=True)
        self.mute = rospy.Publisher('/fake_crazyflie/mute', Bool, queue_size=2, latch=True)
        self.fuzz = rospy.Publisher('/fake_crazyflie/fuzz', UInt32, queue_size=2)
        self.cmd = rospy.Publisher('/cf/command/attitude_thrust', AttitudeThrust, queue_size=10)
        self.motor_cmd = rospy.Publisher('/cf_motor/motor_speed/command', RotorSpeeds, queue_size=10)
        self.motor_status = {}

    def _add(self, lst, m):
        with self.lock:
            lst.append(m)

    def wait(self, what, cond, timeout=15.0):
        t0 = time.time()
        while not cond():
            self.assertLess(time.time() - t0, timeout, 'timed out waiting for ' + what)
            time.sleep(0.02)

    def command(self, stamp, roll=0.1, pitch=-0.15, yaw=0.75, rate_z=0.2, thrust=0.3):
        m = AttitudeThrust()
        m.header.stamp = stamp
        (m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w) = quat_from_euler(roll, pitch, yaw)
        m.body_rate.z = rate_z
        m.thrust.z = thrust
        self.cmd.publish(m)

    def test_wire(self):
        self.wait('bridge link healthy and armed', lambda: self.status.get('link') == 'healthy' and self.status.get('armed') == '1')
        self.wait('fake armed', lambda: self.fake.get('armed') is True)
        self.assertFalse(self.fake['thrust_locked'], 'the bridge unlocks thrust with a zero setpoint')

        # --- 1. state conversion, every axis
        roll, pitch, yaw = 0.4, -0.3, 0.7
        q = quat_from_euler(roll, pitch, yaw)
        p, v_w, gyro, acc, pwm = (1.2, -0.7, 0.9), (0.3, -0.2, 0.1), (10.0, -20.0, 30.0), (0.1, -0.2, 0.95), (10000, 20000, 30000, 40000)
        values = {'stateEstimate.x': p[0], 'stateEstimate.y': p[1], 'stateEstimate.z': p[2],
                  'stateEstimate.vx': v_w[0], 'stateEstimate.vy': v_w[1], 'stateEstimate.vz': v_w[2],
                  'stateEstimate.qx': q[0], 'stateEstimate.qy': q[1], 'stateEstimate.qz': q[2], 'stateEstimate.qw': q[3],
                  'gyro.x': gyro[0], 'gyro.y': gyro[1], 'gyro.z': gyro[2], 'acc.x': acc[0], 'acc.y': acc[1], 'acc.z': acc[2]}
        values.update({'motor.m%d' % (i + 1): pwm[i] for i in range(4)})
        self.inject.publish(String(data=json.dumps(values)))
        self.wait('the injected state', lambda: self.odom and abs(self.odom[-1].pose.pose.position.x - p[0]) < 1e-4
                  and self.measured and abs(self.measured[-1].angular_velocities[3] - 2500 * 40000 / 65535.) < 0.1)
        time.sleep(0.1)
        with self.lock:
            o, i, r = self.odom[-1], self.imu[-1], self.measured[-1]
        R = rot_zyx(roll, pitch, yaw)
        got_q = (o.pose.pose.orientation.x, o.pose.pose.orientation.y, o.pose.pose.orientation.z, o.pose.pose.orientation.w)
        s = 1.0 if sum(a * b for a, b in zip(got_q, q)) >= 0 else -1.0
        for k in range(4):
            self.assertAlmostEqual(s * got_q[k], q[k], delta=TOL, msg='quaternion[%d]' % k)
        # Where the body axes point: nose (x) = first column of R, e.g. up by -pitch.
        nose = (R[0][0], R[1][0], R[2][0])
        self.assertAlmostEqual(nose[2], math.sin(0.3), delta=TOL)  # pitch -0.3 = nose up
        self.assertAlmostEqual(math.atan2(nose[1], nose[0]), yaw, delta=TOL)
        for k, name in enumerate('xyz'):
            self.assertAlmostEqual(getattr(o.pose.pose.position, name), p[k], delta=TOL, msg='position.' + name)
            v_b = sum(R[j][k] * v_w[j] for j in range(3))  # R^T v_W
            self.assertAlmostEqual(getattr(o.twist.twist.linear, name), v_b, delta=TOL, msg='twist.linear.' + name)
            self.assertAlmostEqual(getattr(o.twist.twist.angular, name), math.radians(gyro[k]), delta=TOL, msg='angular.' + name)
            self.assertAlmostEqual(getattr(i.angular_velocity, name), math.radians(gyro[k]), delta=TOL)
            self.assertAlmostEqual(getattr(i.linear_acceleration, name), 9.81 * acc[k], delta=1e-4, msg='acc.' + name)
        self.assertEqual(o.header.frame_id, 'world')
        self.assertEqual(o.child_frame_id, 'cf/base_link')
        for k in range(4):
            self.assertAlmostEqual(r.angular_velocities[k], 2500.0 * pwm[k] / 65535.0, delta=1e-6, msg='rotor %d' % k)
        print('state conversion: position, velocity (world -> body), quaternion (roll 0.4, pitch -0.3, yaw 0.7), '
              'rates, acceleration, 4 rotor speeds: all within %.0e' % TOL)

        # --- 2. the setpoint on the wire (cflib send_setpoint: pitch negated on the wire)
        n0 = len(self.setpoints)
        self.command(o.header.stamp)
        self.wait('a setpoint at the fake', lambda: any(sp['kind'] == 'rpyt' and sp['values'][3] > 0 for sp in self.setpoints[n0:]))
        sp = [sp for sp in self.setpoints[n0:] if sp['kind'] == 'rpyt' and sp['values'][3] > 0][0]['values']
        ff = (0.2 * math.cos(0.1)) / math.cos(-0.15)           # yaw rate from body rate z
        want = (math.degrees(0.1), -math.degrees(-0.15), math.degrees(ff + 2.0 * 0.05),
                int(round(65535 * math.sqrt(0.3 / 0.575))))
        print('setpoint on the wire: %s, expected %s' % (sp, want))
        for k in range(3):
            self.assertAlmostEqual(sp[k], want[k], delta=1e-3, msg='setpoint[%d]' % k)
        self.assertEqual(sp[3], want[3])
        # A command that answers no published state is dropped (tx_stale).
        stale0 = int(self.status['tx_stale'])
        self.command(rospy.Time(12345, 0))
        self.wait('tx_stale', lambda: int(self.status['tx_stale']) > stale0, 3.0)
        # A non-finite command is rejected with a count.
        rej0 = int(self.status['tx_rejected'])
        self.command(o.header.stamp, thrust=float('nan'))
        self.wait('tx_rejected', lambda: int(self.status['tx_rejected']) > rej0, 3.0)

        # --- 3. the 24-bit log timestamp wrapped (board time started 4 s before it): no resync
        self.wait('the wrap', lambda: self.fake.get('board_ms', 0) > (1 << 24) + 300, 10.0)
        with self.lock:
            stamps = [m.header.stamp.to_sec() for m in self.odom]
        steps = [b - a for a, b in zip(stamps, stamps[1:])]
        print('odometry stamps across the wrap: %d states, steps %.4f .. %.4f s, clock_resyncs %s'
              % (len(stamps), min(steps), max(steps), self.status['clock_resyncs']))
        self.assertGreater(min(steps), 0.0)
        self.assertLess(max(steps), 0.1)
        self.assertEqual(self.status['clock_resyncs'], '0')

        # --- 4. 3000 malformed CRTP packets: survived, counted, dropped before cflib
        states0, mal0 = int(self.status['rx_states']), int(self.status['rx_malformed'])
        self.fuzz.publish(UInt32(data=3000))
        self.wait('3000 counted', lambda: int(self.status['rx_malformed']) - mal0 >= 3000, 20.0)
        time.sleep(0.5)
        print('fuzz: fake sent %d junk datagrams; bridge: %s; states %d -> %s'
              % (self.fake['tx_junk'], ' '.join('%s=%s' % kv for kv in sorted(self.status.items()) if 'malformed' in kv[0]),
                 states0, self.status['rx_states']))
        self.assertEqual(int(self.status['rx_malformed']) - mal0, 3000)
        self.assertEqual(self.status['link'], 'healthy')
        self.assertEqual(self.status['rx_rejected'], '0')
        self.assertGreater(int(self.status['rx_states']), states0 + 20)

        # --- 5. link loss: the test keeps commanding at 100 Hz; the downlink is cut
        stop = threading.Event()

        def commander():
            while not stop.is_set():
                with self.lock:
                    st = self.odom[-1].header.stamp
                self.command(st)
                time.sleep(0.01)
        th = threading.Thread(target=commander, daemon=True)
        th.start()
        time.sleep(0.3)
        self.mute.publish(Bool(data=True))
        self.wait('fake muted', lambda: self.fake.get('mute_wall') is not None, 3.0)
        n_odom = len(self.odom)
        time.sleep(0.8)
        f = dict(self.fake)
        gap = f['last_setpoint_wall'] - f['mute_wall']
        print('link loss: last setpoint %.3f s after the downlink stopped (%d setpoints after it); link_timeout %.2f s; '
              'bridge link=%s link_losses=%s' % (gap, f['setpoints_after_mute'], LINK_TIMEOUT, self.status['link'],
                                                self.status['link_losses']))
        self.assertLess(gap, LINK_TIMEOUT + 0.06)
        self.assertGreater(gap, LINK_TIMEOUT - 0.05)  # it did command until the timeout
        self.assertEqual(self.status['link'], 'lost')
        self.assertEqual(self.status['link_losses'], '1')
        self.assertLessEqual(len(self.odom) - n_odom, 1, 'no state published while the link is lost')
        self.mute.publish(Bool(data=False))
        self.wait('link back', lambda: self.status.get('link') == 'healthy', 5.0)
        n0 = len(self.setpoints)
        self.wait('commands again', lambda: len(self.setpoints) > n0 + 5, 3.0)

        # --- 6. emergency stop, then arming again
        rospy.wait_for_service('/cf/crazyflie_bridge/emergency_stop', 5.0)
        self.assertTrue(rospy.ServiceProxy('/cf/crazyflie_bridge/emergency_stop', Trigger)().success)
        self.wait('fake stopped', lambda: self.fake.get('estop') is True and self.fake['pwm'] == [0, 0, 0, 0], 3.0)
        time.sleep(0.3)
        n0 = len(self.setpoints)
        time.sleep(0.5)
        after = [sp for sp in self.setpoints[n0:] if sp['kind'] == 'rpyt']
        print('emergency stop: fake estop=%s pwm=%s, %d RPYT setpoints in 0.5 s after it, bridge tx_blocked=%s'
              % (self.fake['estop'], self.fake['pwm'], len(after), self.status['tx_blocked']))
        self.assertEqual(len(after), 0)
        self.assertTrue(rospy.ServiceProxy('/cf/crazyflie_bridge/arm', SetBool)(True).success)
        self.wait('re-armed', lambda: self.fake.get('armed') is True and self.fake.get('estop') is False, 3.0)
        time.sleep(0.3)

        # --- 7. the controller falls silent: keep-alives for command_timeout (0.3 s) only, then the
        # Crazyflie's commander watchdog stops the motors 2 s after the last setpoint.
        keep0 = int(self.status['tx_keepalive'])
        stop.set()
        th.join()
        t_stop = time.time()
        time.sleep(1.0)
        f = dict(self.fake)
        n_keep = int(self.status['tx_keepalive']) - keep0
        print('controller silent: %d keep-alive(s), last setpoint %.3f s after the last command (command_timeout '
              '0.3 s); fake pwm 1 s later %s' % (n_keep, f['last_setpoint_wall'] - t_stop, f['pwm']))
        self.assertGreaterEqual(n_keep, 1)
        self.assertLessEqual(n_keep, 3)
        self.assertLess(f['last_setpoint_wall'] - t_stop, 0.3 + 0.05)
        self.assertNotEqual(f['pwm'], [0, 0, 0, 0])  # 0.5-2 s: levelled, still flying
        self.wait('the watchdog stops the motors', lambda: self.fake['pwm'] == [0, 0, 0, 0], 3.0)
        print('commander watchdog: motors off %.2f s after the last setpoint (firmware: 2 s)'
              % (time.time() - f['last_setpoint_wall']))
        self.assertGreater(time.time() - f['last_setpoint_wall'], 1.9)

        # --- 8. bench motor level: motorPowerSet.* through the curve
        self.wait('motor bridge healthy', lambda: self.motor_status.get('link') == 'healthy' and self.motor_status.get('armed') == '1')
        self.wait('motor override enabled', lambda: self.fake_motor.get('motor_set', {}).get('enable') == 1, 5.0)
        omega = [1000.0, 1500.0, 2000.0, 2400.0]
        m = RotorSpeeds()
        m.angular_velocities = omega
        want = [int(round(65535 * w / 2500.0)) for w in omega]  # model_factor 1: PWM linear in speed
        t0 = time.time()
        while time.time() - t0 < 5.0 and [self.fake_motor['motor_set']['m%d' % k] for k in range(1, 5)] != want:
            m.header.stamp = rospy.Time.now()  # the bridge's stamps are synced to this clock ...
            rospy.sleep(0.05)
            with self.lock:
                pass
            # ... but a command must answer a published state: take the motor bridge's newest one.
            st = rospy.wait_for_message('/cf_motor/odometry', Odometry, 1.0).header.stamp
            m.header.stamp = st
            self.motor_cmd.publish(m)
        got = [self.fake_motor['motor_set']['m%d' % k] for k in range(1, 5)]
        print('motor level: speeds %s -> motorPowerSet %s (expected %s), pwm %s' % (omega, got, want, self.fake_motor['pwm']))
        self.assertEqual(got, want)
        self.assertTrue(rospy.ServiceProxy('/cf_motor/crazyflie_bridge/emergency_stop', Trigger)().success)
        self.wait('override off', lambda: self.fake_motor['motor_set']['enable'] == 0, 3.0)


if __name__ == '__main__':
    # Debian's rospy calls the deprecated Condition.notifyAll() on every /clock tick.
    warnings.filterwarnings('ignore', category=DeprecationWarning)
    rostest.rosrun('aerial_phri', 'crazyflie_wire', Wire)
