#!/usr/bin/python3
"""Pushes on free-floating vehicles (gravity off, lockstep, noise off):
- 1 N for 0.5 s at the CoM gives 0.5/m m/s (within 1 %), only while the push acts;
- 2 N along body z at P = (0.3, 0, 0) for 0.1 s gives body rates I^-1 (P x F) 0.1 s (within 1 %);
- a Push sent exactly as a person would, with `rostopic pub -1`, moves the vehicle by F d / m;
- the hand coupling: a hand 0.1 m from the handle pulls with K 0.1 m, hand/wrench is the reaction
  (that vehicle also has a second participant, an "observer" answering on wrench/estimate).
wrench/true shows each push."""
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
import rospkg
from geometry_msgs.msg import PoseStamped, WrenchStamped

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_test_util import Participant, TimeoutCounter, urdf_mass_inertia  # noqa: E402
from aerial_phri.msg import Push  # noqa: E402  (after sim_test_util: message path)

URDF = os.path.join(rospkg.RosPack().get_path('aerial_phri'), 'urdf', 'hexarotor_tilted.urdf')


class PushTest(unittest.TestCase):
    def test_pushes(self):
        m, inertia = urdf_mass_inertia(URDF)
        timeouts = TimeoutCounter()
        pub_com = rospy.Publisher('/hex/push', Push, queue_size=5, latch=True)
        pub_off = rospy.Publisher('/hexoff/push', Push, queue_size=5, latch=True)
        state = {'sent': False, 'rostopic': None, 'arrived': None}

        def send_scripted(t, s):
            if t == 0.0 and not state['sent']:
                deadline = time.time() + 10.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
                while (pub_com.get_num_connections() == 0 or pub_off.get_num_connections() == 0) and time.time() < deadline:
                    time.sleep(0.01)
                a = Push()
                a.header.stamp = rospy.Time(0.1)
                a.header.frame_id = 'world'
                a.force.x = 1.0
                a.duration = 0.5
                pub_com.publish(a)
                b = Push()
                b.header.stamp = rospy.Time(0.1)
                b.header.frame_id = 'base_link'
                b.force.z = 2.0
                b.point.x = 0.3
                b.duration = 0.1
                pub_off.publish(b)
                state['sent'] = True
                time.sleep(0.3)  # both pushes are in the simulator before it may advance (answer below)
            return None

        def via_rostopic(t, s):
            if t >= 0.2 and state['rostopic'] is None:
                state['rostopic'] = subprocess.Popen(
                    ['rostopic', 'pub', '-1', '/hexpub/push', 'aerial_phri/Push',
                     '{header: {frame_id: world}, force: {x: 2.0, y: 0.0, z: 0.0}, duration: 0.5}'])
            if s.wrench is not None and abs(s.wrench[0]) > 1e-9 and state['arrived'] is None:
                state['arrived'] = t
            if state['arrived'] is None and t >= 0.2:
                time.sleep(0.004)  # slow the lockstep down until the person's push lands
            return None

        hand_pub = rospy.Publisher('/hexhand/hand/pose', PoseStamped, queue_size=10, tcp_nodelay=True)
        hand_wrench = {}
        rospy.Subscriber('/hexhand/hand/wrench', WrenchStamped,
                         lambda m: hand_wrench.setdefault(m.header.stamp.to_nsec(), (m.wrench.force.x, m.header.frame_id)))

        def hold_hand(t, s):
            h = PoseStamped()
            h.header.stamp = rospy.Time(t)
            h.header.frame_id = 'world'
            h.pose.position.x, h.pose.position.y, h.pose.position.z = 0.1, 3.0, 1.9  # handle at (0, 3, 1.9)
            h.pose.orientation.w = 1.0
            hand_pub.publish(h)
            return None

        p_hand = Participant('/hexhand', hold_hand, observer_topic='wrench/estimate')
        p_com = Participant('/hex', send_scripted)
        p_off = Participant('/hexoff')
        p_pub = Participant('/hexpub', via_rostopic)
        self.assertTrue(p_com.wait_until(1.0), 'sim did not reach 1 s')
        p_off.wait_until(1.0)

        dv = 0.5 / m
        v_end = p_com.at(0.8).v_B[0]
        print('[push at CoM] m %.3f kg: v_x %.6f m/s after 1 N x 0.5 s, expected %.6f (%.3f %%)' %
              (m, v_end, dv, 100 * (v_end - dv) / dv))
        self.assertAlmostEqual(p_com.at(0.1).v_B[0], 0.0, delta=1e-9)  # not before its stamp
        self.assertAlmostEqual(v_end, dv, delta=0.01 * dv)
        self.assertAlmostEqual(p_com.at(0.6).v_B[0], v_end, delta=1e-9)  # nothing after it ends
        self.assertAlmostEqual(p_com.at(0.3).wrench[0], 1.0, delta=1e-6)  # wrench/true shows it
        self.assertAlmostEqual(p_com.at(0.7).wrench[0], 0.0, delta=1e-12)

        # P x F = (0.3, 0, 0) x (0, 0, 2) = (0, -0.6, 0) N m for 0.1 s
        w_expected = -0.6 * 0.1 / inertia[1]
        w = p_off.at(0.3).w_B
        print('[push off CoM] body rate (%.5f, %.5f, %.5f) rad/s, expected (0, %.5f, 0)' % (w[0], w[1], w[2], w_expected))
        self.assertAlmostEqual(w[1], w_expected, delta=0.01 * abs(w_expected))
        self.assertAlmostEqual(w[0], 0.0, delta=1e-6)
        self.assertAlmostEqual(w[2], 0.0, delta=1e-6)
        self.assertAlmostEqual(p_off.at(0.15).wrench[4], -0.6, delta=1e-6)

        # rostopic pub: the push acts from its arrival for 0.5 s sim time.
        deadline = time.time() + 60.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while state['arrived'] is None and time.time() < deadline:
            time.sleep(0.05)
        self.assertIsNotNone(state['arrived'], 'the rostopic pub push never arrived')
        t0 = state['arrived']
        self.assertTrue(p_pub.wait_until(t0 + 0.7))
        v_pub = p_pub.at(t0 + 0.7).v_B[0]
        print('[rostopic pub push] arrived at t = %.3f s; v_x %.6f m/s, expected %.6f' % (t0, v_pub, 1.0 / m))
        self.assertAlmostEqual(v_pub, 1.0 / m, delta=0.01 / m)
        self.assertGreater(p_pub.at(t0 + 0.7).p[0] - p_pub.at(t0).p[0], 0.05 / m)  # it moved
        state['rostopic'].wait()

        # Hand coupling, K = 300 N/m, hand 0.1 m from the handle along x, damping 0.
        self.assertTrue(p_hand.wait_until(0.5))
        first = min(hand_wrench) if hand_wrench else None
        self.assertIsNotNone(first, 'no hand/wrench published')
        f_hand, frame = hand_wrench[first]
        s_hand = [s for s in p_hand.samples if s.t == first][0]
        print('[hand] first engaged at t = %.3f s: force on hand %.4f N (%s), wrench/true on body %.4f N, expected -/+ 30 N'
              % (first * 1e-9, f_hand, frame, s_hand.wrench[0]))
        self.assertAlmostEqual(f_hand, -30.0, delta=0.01)
        self.assertAlmostEqual(s_hand.wrench[0], 30.0, delta=0.01)
        self.assertEqual(frame, 'world')
        self.assertGreater(p_hand.at(0.5).p[0], 0.0)  # pulled towards the hand
        self.assertEqual(timeouts.value, 0)


if __name__ == '__main__':
    rospy.init_node('sim_push_test')
    rostest.rosrun('aerial_phri', 'sim_push', PushTest)
