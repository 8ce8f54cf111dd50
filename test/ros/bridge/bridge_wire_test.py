#!/usr/bin/env python3
"""mavlink_bridge against a fake flight board on loopback UDP (pymavlink, the same dialect XML).

Two bridges: /mot (motor level, 6 rotors, motor_map [2, 0, 1, 3, 5, 4]) and /att (attitude level).
  1. ODOMETRY (and ATTITUDE_QUATERNION + LOCAL_POSITION_NED on /att), HIGHRES_IMU and ESC_STATUS
     come out as odometry / imu / motor_speed/measured converted NED/FRD -> ENU/FLU on every axis
     (checked against where the body axes point, not against the bridge's formula).
  2. Commands published on the topics reach the board as SET_ACTUATOR_CONTROL_TARGET (through the
     motor map and the thrust curve) and SET_ATTITUDE_TARGET (q, rates, thrust_body in NED/FRD).
  3. A disarming heartbeat stops the command stream at once; re-arming resumes it.
  4. Board silence stops it after ~link_timeout (0.5 s); odometry stops; link recovers.
  5. Wrong system ids, out-of-range fields and thousands of random / corrupted / truncated frames
     are counted and dropped; the node keeps running and valid data still flows.
  8. A junk datagram (ending inside a frame) does not swallow the valid frame of the next one.
  9. SET_MESSAGE_INTERVAL: accepted by the /mot board, refused (COMMAND_ACK denied) by /att.
 10. Commands lost in a full subscriber queue (/q: queue 1) are counted (cmd_lost).
 Also: ODOMETRY with a MAV_FRAME_LOCAL_FRD (heading-aligned) velocity, and the attitude/position
 pair sent in reverse order (paired by board time).
Run by `mavlink_python` (the pinned pymavlink venv, which also sees Debian's rospy).
"""
import math
import os
import random
import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from aerial_phri.msg import AttitudeThrust, RotorSpeeds
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fake_board import FakeBoard  # noqa: E402
import aerial_phri_mavlink as mav  # noqa: E402

NAN = float('nan')
MOTOR_MAP = [2, 0, 1, 3, 5, 4]
OMEGA_MAX, K_MOT = 754.0, 0.5
K_ATT, MAX_THRUST = 0.3, 60.0
LINK_TIMEOUT = 0.5
TOL = 1e-5  # float32 on the wire


def ned_to_enu(v):
    return np.array([v[1], v[0], -v[2]])


def rot(q):  # (w, x, y, z) -> rotation matrix
    w, x, y, z = np.array(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def random_quaternion(rng):
    q = np.array([rng.gauss(0, 1) for _ in range(4)])
    return list(q / np.linalg.norm(q))


def curve_u(f, k):  # PX4 thrust model inverse, f = (1 - k) u + k u^2
    return (-(1 - k) + math.sqrt((1 - k) ** 2 + 4 * k * f)) / (2 * k)


def status_dict(text):
    return dict(kv.split('=', 1) for kv in text.split())


def odometry_msg(board, usec, p, q, v, w, frame=1, child=12):
    return board.tx.odometry_encode(usec, frame, child, p[0], p[1], p[2], q, v[0], v[1], v[2],
                                    w[0], w[1], w[2], [NAN] + [0.0] * 20, [NAN] + [0.0] * 20)


class Recorder(object):
    def __init__(self, ns):
        self.lock = threading.Lock()
        self.odom, self.imu, self.measured, self.status = [], [], [], None
        rospy.Subscriber(ns + '/odometry', Odometry, self._cb, callback_args=self.odom, queue_size=1000)
        rospy.Subscriber(ns + '/imu', Imu, self._cb, callback_args=self.imu, queue_size=1000)
        rospy.Subscriber(ns + '/motor_speed/measured', RotorSpeeds, self._cb, callback_args=self.measured,
                         queue_size=1000)
        rospy.Subscriber(ns + '/mavlink_bridge/status', String, self._status, queue_size=10)

    def _cb(self, msg, store):
        with self.lock:
            store.append((time.monotonic(), msg))

    def _status(self, msg):
        with self.lock:
            self.status = (time.monotonic(), status_dict(msg.data))

    def fresh_status(self, timeout=3.0):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            with self.lock:
                if self.status and self.status[0] > t0:
                    return self.status[1]
            time.sleep(0.02)
        raise AssertionError('no mavlink_bridge/status within %.1f s' % timeout)

    def last(self, store):
        with self.lock:
            return store[-1] if store else None


def bridge_executable():
    # roslaunch's lookup (catkin workspaces, then the package): rosrun skips anything below
    # <package>/build/, which is where a colcon build's devel space lives.
    import roslib.packages
    return roslib.packages.find_node('aerial_phri', 'mavlink_bridge')[0]


def wait_for(pred, timeout, what):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        r = pred()
        if r:
            return r
        time.sleep(0.01)
    raise AssertionError('timed out waiting for ' + what)


class BridgeWireTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('bridge_wire_test')
        cls.mot = FakeBoard(24580, 24540, command_ack=mav.MAV_RESULT_ACCEPTED)
        cls.att = FakeBoard(24581, 24541, command_ack=mav.MAV_RESULT_DENIED)
        cls.q = FakeBoard(24692, 24652)
        cls.rec_mot, cls.rec_att, cls.rec_q = Recorder('/mot'), Recorder('/att'), Recorder('/q')
        cls.cmd_pub = rospy.Publisher('/mot/motor_speed/command', RotorSpeeds, queue_size=100)
        cls.att_pub = rospy.Publisher('/att/command/attitude_thrust', AttitudeThrust, queue_size=100)
        cls.rng = random.Random(3)
        # Controller stand-in: answers every /mot odometry with fixed rotor speeds and its stamp.
        cls.omega = [100.0, 200.0, 300.0, 400.0, 500.0, 754.0]
        cls.answering = True
        rospy.Subscriber('/mot/odometry', Odometry, cls._answer, queue_size=100)
        wait_for(lambda: cls.rec_mot.status and cls.rec_att.status and cls.rec_q.status, 20.0, 'the bridges')

    @classmethod
    def tearDownClass(cls):
        cls.mot.close()
        cls.att.close()
        cls.q.close()

    @classmethod
    def _answer(cls, odom):
        if not cls.answering:
            return
        cmd = RotorSpeeds()
        cmd.header.stamp = odom.header.stamp
        cmd.angular_velocities = cls.omega
        cls.cmd_pub.publish(cmd)

    def check_state(self, odom, p_ned, q_ned_frd, v_body_frd=None, v_world_ned=None, w_frd=None):
        p = odom.pose.pose.position
        np.testing.assert_allclose([p.x, p.y, p.z], ned_to_enu(p_ned), atol=TOL)
        o = odom.pose.pose.orientation
        R_ENU_FLU, R_NED_FRD = rot([o.w, o.x, o.y, o.z]), rot(q_ned_frd)
        # Forward, left, up of the body in the world: the same physical directions.
        np.testing.assert_allclose(R_ENU_FLU[:, 0], ned_to_enu(R_NED_FRD[:, 0]), atol=TOL)
        np.testing.assert_allclose(R_ENU_FLU[:, 1], ned_to_enu(-R_NED_FRD[:, 1]), atol=TOL)
        np.testing.assert_allclose(R_ENU_FLU[:, 2], ned_to_enu(-R_NED_FRD[:, 2]), atol=TOL)
        v, w = odom.twist.twist.linear, odom.twist.twist.angular
        if v_body_frd is not None:
            np.testing.assert_allclose([v.x, v.y, v.z], [v_body_frd[0], -v_body_frd[1], -v_body_frd[2]], atol=TOL)
        if v_world_ned is not None:  # the body velocity, seen in the world, is the board's velocity
            np.testing.assert_allclose(R_ENU_FLU.dot([v.x, v.y, v.z]), ned_to_enu(v_world_ned), atol=1e-4)
        np.testing.assert_allclose([w.x, w.y, w.z], [w_frd[0], -w_frd[1], -w_frd[2]], atol=TOL)

    # ------------------------------------------------------------------------------------------
    def test_1_state_every_axis(self):
        rng = self.rng
        self.answering = False
        for k in range(20):
            p = [rng.uniform(-5, 5) for _ in range(3)]
            q = random_quaternion(rng)
            v = [rng.uniform(-2, 2) for _ in range(3)]
            w = [rng.uniform(-1, 1) for _ in range(3)]
            n0 = len(self.rec_mot.odom)
            self.mot.send(odometry_msg(self.mot, 1000 + k, p, q, v, w))
            wait_for(lambda: len(self.rec_mot.odom) > n0, 2.0, 'odometry')
            odom = self.rec_mot.last(self.rec_mot.odom)[1]
            self.assertEqual(odom.header.frame_id, 'world')
            self.assertEqual(odom.child_frame_id, 'mot/base_link')
            self.check_state(odom, p, q, v_body_frd=v, w_frd=w)
            # A world-frame (LOCAL_NED) velocity is rotated into the body.
            n0 = len(self.rec_mot.odom)
            self.mot.send(odometry_msg(self.mot, 2000 + k, p, q, v, w, child=1))
            wait_for(lambda: len(self.rec_mot.odom) > n0, 2.0, 'odometry')
            self.check_state(self.rec_mot.last(self.rec_mot.odom)[1], p, q, v_world_ned=v, w_frd=w)
        # IMU: specific force and rates FRD -> FLU, orientation of the last state.
        n0 = len(self.rec_mot.imu)
        self.mot.send(self.mot.tx.highres_imu_encode(5, 0.5, -0.25, -9.81, 0.1, -0.2, 0.3, 0, 0, 0, 0, 0, 0, 20, 0))
        wait_for(lambda: len(self.rec_mot.imu) > n0, 2.0, 'imu')
        imu = self.rec_mot.last(self.rec_mot.imu)[1]
        a, g = imu.linear_acceleration, imu.angular_velocity
        np.testing.assert_allclose([a.x, a.y, a.z], [0.5, 0.25, 9.81], atol=TOL)
        np.testing.assert_allclose([g.x, g.y, g.z], [0.1, 0.2, -0.3], atol=TOL)
        o = imu.orientation
        R = rot([o.w, o.x, o.y, o.z])
        np.testing.assert_allclose(R[:, 0], ned_to_enu(rot(q)[:, 0]), atol=TOL)
        # ESC_STATUS: rpm by board output -> rad/s by rotor index; published once all are known.
        rpm = [1000, -2000, 3000, 4000, 5000, 6000]  # board outputs 0..5 (negative: reverse)
        n0 = len(self.rec_mot.measured)
        self.mot.send(self.mot.tx.esc_status_encode(0, 7, rpm[0:4], [0] * 4, [0] * 4))
        time.sleep(0.1)
        self.assertEqual(len(self.rec_mot.measured), n0, 'published before rotors 4, 5 were known')
        self.mot.send(self.mot.tx.esc_status_encode(4, 8, rpm[4:6] + [0, 0], [0] * 4, [0] * 4))
        wait_for(lambda: len(self.rec_mot.measured) > n0, 2.0, 'motor_speed/measured')
        measured = self.rec_mot.last(self.rec_mot.measured)[1].angular_velocities
        expected = [abs(rpm[MOTOR_MAP[i]]) * 2 * math.pi / 60 for i in range(6)]
        np.testing.assert_allclose(measured, expected, rtol=1e-9)
        # MAV_FRAME_LOCAL_FRD velocity (child_frame_id 20: forward/right/down, heading-aligned): the
        # world velocity is the heading frame's velocity turned by the board yaw (0.9 rad here).
        yaw = 0.9
        q_yaw = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]  # NED: yaw about down
        n0 = len(self.rec_mot.odom)
        self.mot.send(odometry_msg(self.mot, 3000, [1, 2, -3], q_yaw, [1.0, 0.5, -0.2], [0, 0, 0], child=20))
        wait_for(lambda: len(self.rec_mot.odom) > n0, 2.0, 'odometry')
        v_world_ned = [math.cos(yaw) * 1.0 - math.sin(yaw) * 0.5, math.sin(yaw) * 1.0 + math.cos(yaw) * 0.5, -0.2]
        self.check_state(self.rec_mot.last(self.rec_mot.odom)[1], [1, 2, -3], q_yaw, v_world_ned=v_world_ned,
                         w_frd=[0, 0, 0])
        # /att: no ODOMETRY, the ATTITUDE_QUATERNION + LOCAL_POSITION_NED pair instead.
        q = random_quaternion(rng)
        n0 = len(self.rec_att.odom)
        self.att.send(self.att.tx.local_position_ned_encode(10, 1.0, -2.0, -3.0, 0.3, -0.4, 0.5))
        self.att.send(self.att.tx.attitude_quaternion_encode(10, q[0], q[1], q[2], q[3], 0.1, 0.2, 0.3, [0] * 4))
        wait_for(lambda: len(self.rec_att.odom) > n0, 2.0, '/att odometry')
        self.check_state(self.rec_att.last(self.rec_att.odom)[1], [1, -2, -3], q,
                         v_world_ned=[0.3, -0.4, 0.5], w_frd=[0.1, 0.2, 0.3])
        # The other order (attitude first, as the held-out board sent them): paired by board time,
        # so the state has this cycle's position, not the one of board time 10.
        n0 = len(self.rec_att.odom)
        self.att.send(self.att.tx.attitude_quaternion_encode(20, q[0], q[1], q[2], q[3], 0.1, 0.2, 0.3, [0] * 4))
        time.sleep(0.1)
        self.assertEqual(len(self.rec_att.odom), n0, 'the attitude was paired with the old position')
        self.att.send(self.att.tx.local_position_ned_encode(20, 4.0, 5.0, -6.0, -0.3, 0.4, 0.1))
        wait_for(lambda: len(self.rec_att.odom) > n0, 2.0, '/att odometry (reversed order)')
        self.check_state(self.rec_att.last(self.rec_att.odom)[1], [4, 5, -6], q,
                         v_world_ned=[-0.3, 0.4, 0.1], w_frd=[0.1, 0.2, 0.3])
        print('state: 41 ODOMETRY (one LOCAL_FRD, yaw 0.9) + 2 pairs (both orders) + IMU + ESC_STATUS '
              'converted on every axis within %g' % TOL)

    # ------------------------------------------------------------------------------------------
    def level_state(self, usec):
        return odometry_msg(self.mot, usec, [0, 0, -1], [1, 0, 0, 0], [0, 0, 0], [0, 0, 0])

    def test_2_commands(self):
        # Motor level: stream states, the stand-in controller answers each.
        self.answering = True
        self.mot.odometry = self.level_state
        t0 = time.monotonic()
        wait_for(lambda: len(self.mot.messages('SET_ACTUATOR_CONTROL_TARGET', t0)) >= 20, 5.0, 'motor commands')
        cmds = self.mot.messages('SET_ACTUATOR_CONTROL_TARGET', t0)
        sent_usec = set(u for u, _ in self.mot.sent_odometry)
        for _, c in cmds:
            self.assertEqual(c.target_system, 1)
            self.assertEqual(c.target_component, 1)
            self.assertIn(c.time_usec, sent_usec, 'the command echoes the board time of its state')
            for i, om in enumerate(self.omega):
                u = curve_u((om / OMEGA_MAX) ** 2, K_MOT)
                self.assertAlmostEqual(c.controls[MOTOR_MAP[i]], u, places=6)
            self.assertEqual(list(c.controls[6:]), [0.0, 0.0])
        print('motor level: %d SET_ACTUATOR_CONTROL_TARGET, controls = thrust curve(omega) through motor_map'
              % len(cmds))
        # Attitude level: answer an /att state with an AttitudeThrust.
        q_enu = random_quaternion(self.rng)
        rate, force = [0.2, -0.3, 0.4], [3.0, -6.0, 30.0]
        t1 = time.monotonic()
        n0 = len(self.rec_att.odom)
        self.att.send(self.att.tx.attitude_quaternion_encode(21, 1, 0, 0, 0, 0, 0, 0, [0] * 4))
        self.att.send(self.att.tx.local_position_ned_encode(21, 0, 0, -1, 0, 0, 0))
        self.att.send(self.att.tx.local_position_ned_encode(22, 0, 0, -1, 0, 0, 0))
        self.att.send(self.att.tx.attitude_quaternion_encode(22, 1, 0, 0, 0, 0, 0, 0, [0] * 4))
        wait_for(lambda: len(self.rec_att.odom) > n0 + 1, 2.0, '/att odometry')
        stamp = self.rec_att.last(self.rec_att.odom)[1].header.stamp
        cmd = AttitudeThrust()
        cmd.header.stamp = stamp
        cmd.header.frame_id = 'att/base_link'
        cmd.orientation.w, cmd.orientation.x, cmd.orientation.y, cmd.orientation.z = q_enu
        cmd.body_rate.x, cmd.body_rate.y, cmd.body_rate.z = rate
        cmd.thrust.x, cmd.thrust.y, cmd.thrust.z = force
        self.att_pub.publish(cmd)
        got = wait_for(lambda: self.att.messages('SET_ATTITUDE_TARGET', t1), 2.0, 'SET_ATTITUDE_TARGET')
        t = got[-1][1]
        self.assertEqual(t.type_mask, 32)  # ATTITUDE_TARGET_TYPEMASK_THRUST_BODY_SET
        self.assertEqual(t.time_boot_ms, 22)  # the board time of the answered state
        R_ENU_FLU, R_NED_FRD = rot(q_enu), rot(t.q)
        np.testing.assert_allclose(ned_to_enu(R_NED_FRD[:, 0]), R_ENU_FLU[:, 0], atol=TOL)
        np.testing.assert_allclose(ned_to_enu(-R_NED_FRD[:, 1]), R_ENU_FLU[:, 1], atol=TOL)
        np.testing.assert_allclose(ned_to_enu(-R_NED_FRD[:, 2]), R_ENU_FLU[:, 2], atol=TOL)
        np.testing.assert_allclose([t.body_roll_rate, t.body_pitch_rate, t.body_yaw_rate], [0.2, 0.3, -0.4], atol=TOL)
        u = [math.copysign(curve_u(abs(f) / MAX_THRUST, K_ATT), f) for f in (force[0], -force[1], -force[2])]
        np.testing.assert_allclose(t.thrust_body, u, atol=TOL)
        self.assertAlmostEqual(t.thrust, curve_u(30.0 / MAX_THRUST, K_ATT), places=5)
        # A command answering no published state (stale or invented stamp) is dropped.
        before = self.rec_att.fresh_status()
        cmd.header.stamp = rospy.Time(stamp.to_sec() - 5.0)
        t2 = time.monotonic()
        self.att_pub.publish(cmd)
        time.sleep(0.3)
        self.assertEqual(self.att.messages('SET_ATTITUDE_TARGET', t2), [])
        self.assertEqual(int(self.rec_att.fresh_status()['tx_stale']), int(before['tx_stale']) + 1)
        print('attitude level: q, rates, thrust_body in NED/FRD through the curve; stale stamp dropped')

    # ------------------------------------------------------------------------------------------
    def test_3_disarm_stops_commands(self):
        self.answering = True
        self.mot.odometry = self.level_state
        wait_for(lambda: self.mot.messages('SET_ACTUATOR_CONTROL_TARGET', time.monotonic() - 0.1), 3.0, 'commands')
        self.mot.armed = False
        t_disarm = time.monotonic()
        self.mot.send(self.mot.heartbeat())
        time.sleep(1.0)
        late = self.mot.messages('SET_ACTUATOR_CONTROL_TARGET', t_disarm)
        last = late[-1][0] - t_disarm if late else 0.0
        print('disarm: last command %.1f ms after the disarming heartbeat was sent '
              '(requirement: stop within the configured time, link_timeout %.1f s); %d after it'
              % (1e3 * last, LINK_TIMEOUT, len(late)))
        self.assertLess(last, 0.2)  # measured ~0 ms; margin for a loaded machine's scheduling
        self.assertGreater(len(self.rec_mot.odom), 0)
        st = self.rec_mot.fresh_status()
        self.assertEqual(st['armed'], '0')
        self.assertEqual(st['link'], 'healthy')
        self.mot.armed = True
        self.mot.send(self.mot.heartbeat())
        t_arm = time.monotonic()
        wait_for(lambda: self.mot.messages('SET_ACTUATOR_CONTROL_TARGET', t_arm), 2.0, 'commands after re-arming')

    # ------------------------------------------------------------------------------------------
    def test_4_link_loss_stops_commands(self):
        self.answering = False
        self.mot.odometry = self.level_state
        wait_for(lambda: self.rec_mot.odom, 2.0, 'odometry')
        # A publisher that keeps answering the newest state, even when none arrives any more
        # (the /mot bridge runs with command_max_age 2 s so that only the link check can stop it).
        stop = threading.Event()

        def keep_publishing():
            while not stop.is_set():
                last = self.rec_mot.last(self.rec_mot.odom)
                cmd = RotorSpeeds()
                cmd.header.stamp = last[1].header.stamp
                cmd.angular_velocities = self.omega
                self.cmd_pub.publish(cmd)
                time.sleep(0.005)
        th = threading.Thread(target=keep_publishing)
        th.start()
        try:
            time.sleep(0.3)
            self.mot.odometry = None
            self.mot.heartbeats = False
            time.sleep(0.05)
            t_silent = self.mot.last_sent
            time.sleep(LINK_TIMEOUT + 0.7)
            cmds = self.mot.messages('SET_ACTUATOR_CONTROL_TARGET', t_silent)
            last = cmds[-1][0] - t_silent if cmds else 0.0
            # Once the link is declared lost, nothing more comes out (arrival times: the ROS hop
            # to this recorder may lag on a loaded machine, so count from the loss, not from the
            # board's last message).
            odom_after = [t for t, _ in self.rec_mot.odom if t > t_silent + LINK_TIMEOUT + 0.05]
            st = self.rec_mot.fresh_status()
        finally:
            stop.set()
            th.join()
        print('link loss: last command %.1f ms after the board fell silent (requirement: stop after '
              'link_timeout %.0f ms); %d commands in between; odometry after: %d; status link=%s'
              % (1e3 * last, 1e3 * LINK_TIMEOUT, len(cmds), len(odom_after), st['link']))
        self.assertGreater(last, LINK_TIMEOUT - 0.05)  # it was the link timeout, not something else
        self.assertLess(last, LINK_TIMEOUT + 0.15)  # detection polls every 5 ms; margin for load
        self.assertEqual(odom_after, [])
        self.assertEqual(st['link'], 'lost')
        # The board comes back: healthy again.
        self.mot.heartbeats = True
        self.mot.odometry = self.level_state
        wait_for(lambda: self.rec_mot.fresh_status()['link'] == 'healthy', 3.0, 'link healthy again')

    # ------------------------------------------------------------------------------------------
    def test_5_bad_frames(self):
        self.answering = False
        self.mot.odometry = self.level_state  # the link stays healthy throughout
        time.sleep(0.2)
        s0 = self.rec_mot.fresh_status()
        # Wrong system and component ids: counted, dropped.
        for i in range(300):
            self.mot.send(odometry_msg(self.mot, 1, [9, 9, 9], [1, 0, 0, 0], [0] * 3, [0] * 3), sysid=42)
            self.mot.send(self.mot.heartbeat(), compid=154)  # e.g. a gimbal: not the autopilot
            if i % 20 == 0:
                time.sleep(0.002)  # a burst, but not beyond the socket buffer: every one is parsed
        # Out-of-range fields: NaN, huge, non-unit quaternion, unsupported frame, absurd rpm.
        bad = [
            lambda: odometry_msg(self.mot, 1, [NAN, 0, 0], [1, 0, 0, 0], [0] * 3, [0] * 3),
            lambda: odometry_msg(self.mot, 1, [0, 0, 0], [1, 0, 0, 0], [1e9, 0, 0], [0] * 3),
            lambda: odometry_msg(self.mot, 1, [0, 0, 0], [0.2, 0, 0, 0], [0] * 3, [0] * 3),
            lambda: odometry_msg(self.mot, 1, [0, 0, 0], [1, 0, 0, 0], [0] * 3, [0] * 3, frame=8),
            lambda: odometry_msg(self.mot, 1, [0, 0, 0], [1, 0, 0, 0], [0] * 3, [float('inf'), 0, 0]),
            lambda: self.mot.tx.highres_imu_encode(1, 0, NAN, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0),
            lambda: self.mot.tx.esc_status_encode(0, 1, [0, 2000000000, 0, 0], [0] * 4, [0] * 4),
            # board time 2^63 us: stamps were up to 1.4 ms ahead of the host clock; now refused
            lambda: odometry_msg(self.mot, 1 << 63, [0, 0, 0], [1, 0, 0, 0], [0] * 3, [0] * 3),
        ]
        for i in range(400):
            self.mot.send(bad[i % len(bad)]())
            if i % 20 == 0:
                time.sleep(0.002)
        time.sleep(0.3)
        s1 = self.rec_mot.fresh_status()
        wrong = int(s1['rx_wrong_source']) - int(s0['rx_wrong_source'])
        rejected = int(s1['rx_rejected']) - int(s0['rx_rejected'])
        print('wrong ids: %d of 600 counted; out of range: %d of 400 counted' % (wrong, rejected))
        self.assertEqual(wrong, 600)
        self.assertEqual(rejected, 400)
        # Garbage: random bytes, valid frames with flipped bytes, truncated frames, unknown ids.
        rng = random.Random(11)
        good = odometry_msg(self.mot, 1, [1, 2, 3], [1, 0, 0, 0], [0] * 3, [0] * 3).pack(self.mot.tx)
        n_random = n_corrupt = n_trunc = 0
        garbage = []  # made up front: generating it must not starve the board's streaming thread
        for i in range(4000):
            kind = i % 4
            if kind == 0:
                data = bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 300)))
                n_random += 1
            elif kind == 1:
                data = bytearray(good)
                j = rng.randrange(1, len(data))
                data[j] ^= 1 << rng.randrange(8)
                data = bytes(data)
                n_corrupt += 1
            elif kind == 2:
                data = good[:rng.randint(1, len(good) - 1)]
                n_trunc += 1
            else:  # a MAVLink 2 header with a random length / id and random payload
                n = rng.randint(0, 255)
                data = bytes([0xFD, n, 0, 0, rng.randrange(256), 1, 1]) + bytes(
                    rng.getrandbits(8) for _ in range(3 + n + 2))
            garbage.append(data)
        for i, data in enumerate(garbage):
            self.mot.send_raw(data)
            if i % 100 == 0:
                time.sleep(0.005)  # do not overrun the socket buffer: every frame must be parsed
        time.sleep(0.5)
        # The link may have dropped if the loaded machine starved the board's stream for > 0.5 s;
        # it must be healthy again once valid messages flow.
        wait_for(lambda: self.rec_mot.fresh_status()['link'] == 'healthy', 5.0, 'link healthy after the garbage')
        s2 = self.rec_mot.fresh_status()
        bad_crc = int(s2['rx_bad_crc']) - int(s1['rx_bad_crc'])
        parse_errors = int(s2['rx_parse_errors']) - int(s1['rx_parse_errors'])
        print('garbage: %d random, %d corrupted, %d truncated, 1000 random-header datagrams -> '
              'bad CRC %d, parse errors %d; link=%s, link losses during it %d' % (
                  n_random, n_corrupt, n_trunc, bad_crc, parse_errors, s2['link'],
                  int(s2['losses']) - int(s1['losses'])))
        # Each corrupted frame fails the CRC (a flipped length may swallow the next datagram).
        self.assertGreater(bad_crc, 0.5 * n_corrupt)
        self.assertEqual(s2['link'], 'healthy')
        # Nothing absurd was ever published, and valid states still come through.
        with self.rec_mot.lock:
            for _, o in self.rec_mot.odom:
                p = o.pose.pose.position
                for x in (p.x, p.y, p.z, o.twist.twist.linear.x, o.twist.twist.angular.x):
                    self.assertTrue(math.isfinite(x) and abs(x) < 1e4)
                self.assertNotAlmostEqual(p.x, 9.0)  # the wrong-system state
        n0 = len(self.rec_mot.odom)
        wait_for(lambda: len(self.rec_mot.odom) > n0 + 20, 2.0, 'valid odometry after the garbage')

    # ------------------------------------------------------------------------------------------
    def test_6_bad_parameters_stop_the_node_naming_them(self):
        import subprocess
        cases = [
            (['_rotor_count:=9'], 'rotor_count must be in [1, 8]'),
            (['_rotor_count:=4', '_thrust_curve/omega_max:=0'], 'thrust_curve/omega_max must be in'),
            (['_rotor_count:=4', '_thrust_curve/omega_max:=700', '_udp/bind_address:=localhost'],
             'udp/bind_address = \'localhost\' is not an IPv4 address'),
            (['_rotor_count:=4', '_thrust_curve/omega_max:=700', '_transport:=serial',
              '_serial/device:=/dev/no_such_board'], 'serial/device = \'/dev/no_such_board\' is not a character device'),
            (['_rotor_count:=4', '_thrust_curve/omega_max:=700'], 'motor_map[2] = 1 is used twice'),
            (['_rotor_count:=4', '_thrust_curve/omega_max:=700', '_command_level:=attitude'],
             'thrust_curve/max_thrust must be in'),
        ]
        for i, (args, expected) in enumerate(cases):
            name = 'bad_bridge_%d' % i  # private parameters stay on the server: one name per case
            if 'motor_map' in expected:  # a list cannot be given as _name:=value
                rospy.set_param('/%s/motor_map' % name, [0, 1, 1, 2])
            r = subprocess.run([bridge_executable(), '__name:=' + name,
                                '_udp/bind_port:=24599'] + args, capture_output=True, text=True, timeout=20)
            expected = '/%s/%s' % (name, expected)  # the full parameter name
            self.assertEqual(r.returncode, 1, args)
            self.assertIn(expected, r.stderr, args)
        print('bad parameters: %d cases refused at start-up naming the parameter' % len(cases))

    # ------------------------------------------------------------------------------------------
    def test_7_one_stamp_per_board_sample(self):
        # ~stamps synced: ODOMETRY and HIGHRES_IMU of one board cycle carry one stamp (as the
        # simulator's state does), whatever their arrival, and no stamp is ahead of the clock.
        self.answering = False
        self.mot.odometry = self.level_state
        time.sleep(0.3)  # the board clock has seen this time base
        self.mot.odometry = None
        time.sleep(0.05)
        for k in range(10):
            u = self.mot.usec()
            n_odom, n_imu = len(self.rec_mot.odom), len(self.rec_mot.imu)
            self.mot.send(self.mot.tx.highres_imu_encode(u, 0, 0, -9.81, 0, 0, 0, 0, 0, 0, 0, 0, 0, 20, 0))
            time.sleep(0.003)  # a later arrival of the same sample's other message
            self.mot.send(odometry_msg(self.mot, u, [0, 0, -1], [1, 0, 0, 0], [0] * 3, [0] * 3))
            wait_for(lambda: len(self.rec_mot.odom) > n_odom and len(self.rec_mot.imu) > n_imu, 2.0, 'both')
            t_odom, odom = self.rec_mot.last(self.rec_mot.odom)
            imu = self.rec_mot.last(self.rec_mot.imu)[1]
            self.assertEqual(odom.header.stamp, imu.header.stamp)
            self.assertLessEqual(odom.header.stamp.to_sec(), rospy.Time.now().to_sec())
            time.sleep(0.01)
        self.assertEqual(self.rec_mot.fresh_status()['link'], 'healthy')
        print('stamps: 10 board samples, ODOMETRY and HIGHRES_IMU 3 ms apart -> one stamp each, none ahead of the clock')


    # ------------------------------------------------------------------------------------------
    def test_8_junk_datagram_does_not_swallow_the_next(self):
        # A UDP datagram is a unit: junk ending inside a frame (here a MAVLink 2 start byte and a
        # length of 200) must not make the parser eat the next datagram's valid frame as payload.
        self.answering = False
        self.mot.odometry = None
        time.sleep(0.1)
        s0 = self.rec_mot.fresh_status()
        got = 0
        for k in range(50):
            n0 = len(self.rec_mot.odom)
            self.mot.send_raw(bytes([0x55, 0xAA, 0xFD, 200, 0, 0]))
            self.mot.send(odometry_msg(self.mot, 4000 + k, [0.5, 0, -1], [1, 0, 0, 0], [0] * 3, [0] * 3))
            try:
                wait_for(lambda: len(self.rec_mot.odom) > n0, 1.0, 'odometry after junk')
                got += 1
            except AssertionError:
                pass
        s1 = self.rec_mot.fresh_status()
        truncated = int(s1['rx_truncated']) - int(s0['rx_truncated'])
        print('junk datagram then a valid one, 50 times: %d valid states published (requirement: all), '
              'rx_truncated %d' % (got, truncated))
        self.assertEqual(got, 50)
        self.assertEqual(truncated, 50)

    # ------------------------------------------------------------------------------------------
    def test_9_stream_requests(self):
        # Default ~streams/rates: ODOMETRY 250, HIGHRES_IMU 250, ESC_STATUS 50 Hz, one request at a time.
        # (Asked again after each link loss: test_4 made one on /mot, so counts are per round.)
        wait_for(lambda: int(self.rec_mot.fresh_status()['streams_accepted']) >= 3, 10.0, '/mot streams accepted')
        wait_for(lambda: int(self.rec_att.fresh_status()['streams_refused']) >= 3, 10.0, '/att streams refused')
        reqs = [m for _, m in self.mot.messages('COMMAND_LONG')]
        self.assertEqual(len(reqs), int(self.rec_mot.fresh_status()['streams_accepted']))  # one each
        got = sorted(set((int(m.param1), round(m.param2)) for m in reqs))
        self.assertEqual(got, [(105, 4000), (291, 20000), (331, 4000)])
        for m in reqs:
            self.assertEqual(m.command, mav.MAV_CMD_SET_MESSAGE_INTERVAL)
            self.assertEqual((m.target_system, m.target_component), (1, 1))
        self.assertEqual(len(self.att.messages('COMMAND_LONG')), int(self.rec_att.fresh_status()['streams_refused']))
        self.assertEqual(int(self.rec_att.fresh_status()['streams_accepted']), 0)
        print('streams: /mot 3 SET_MESSAGE_INTERVAL accepted (ids 105, 291, 331 at 4000/20000/4000 us); '
              '/att 3 refused (MAV_RESULT_DENIED), not retried')

    # ------------------------------------------------------------------------------------------
    def test_10_lost_commands_are_counted(self):
        # /q subscribes with a queue of 1: a burst of commands overflows it; every one lost is
        # counted (header.seq gaps) and none silently: received + lost = published.
        self.q.odometry = self.level_state_q
        wait_for(lambda: self.rec_q.odom, 3.0, '/q odometry')
        pub = rospy.Publisher('/q/motor_speed/command', RotorSpeeds, queue_size=10000)
        wait_for(lambda: pub.get_num_connections() > 0, 5.0, '/q subscriber')
        stamp = self.rec_q.last(self.rec_q.odom)[1].header.stamp
        cmd = RotorSpeeds()
        cmd.header.stamp = stamp
        cmd.angular_velocities = self.omega
        pub.publish(cmd)  # the first: the bridge learns this publisher's sequence
        wait_for(lambda: int(self.rec_q.fresh_status()['cmd_received']) >= 1, 5.0, 'the first command')
        s0 = self.rec_q.fresh_status()
        n = 3000
        for _ in range(n):
            pub.publish(cmd)

        def counted():
            s1 = self.rec_q.fresh_status()
            r, l = int(s1['cmd_received']) - int(s0['cmd_received']), int(s1['cmd_lost']) - int(s0['cmd_lost'])
            return (r, l) if r + l >= n else None
        received, lost = wait_for(counted, 20.0, 'every command received or counted lost')
        print('burst of %d commands into a queue of 1: received %d, counted lost %d (requirement: none '
              'lost silently, received + lost = %d)' % (n, received, lost, n))
        self.assertEqual(received + lost, n)
        self.q.odometry = None
        pub.unregister()

    def level_state_q(self, usec):
        return odometry_msg(self.q, usec, [0, 0, -1], [1, 0, 0, 0], [0, 0, 0], [0, 0, 0])


if __name__ == '__main__':
    rostest.rosrun('aerial_phri', 'bridge_wire', BridgeWireTest)
