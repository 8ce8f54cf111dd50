#!/usr/bin/python3
"""rostest of the controller's haptic mode under bad haptic/wrench_desired (haptic_faults.test):
the hand holds the hexarotor's handle (it moves it 12.5 cm in +x from 6 to 8 s and holds); this
test publishes haptic/wrench_desired (world) for each state: from 6 s a valid 1 N along -x
(rendered: the hand feels it within 10 % over [9.5, 10] s), then NaN (10-11 s), |F| = 1e6 N
(11-12 s), a foreign frame (12-13 s) and nothing (13-14 s, stale). Requirement (issue: bad input renders zero with
a named warning, never moves the vehicle wildly): in each bad phase (scored over its last 0.5 s)
the hand feels < 0.2 N (zero rendered; the grip's own spring-damper transient decays), the vehicle
stays within 5 cm of its hold point (where the hand held it over [9.5, 10] s). No lockstep timeout."""
import os
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt64

NS = "/hex"
PHASES = [("valid", 6.0, 10.0, (-1.0, 0.0, 0.0), "world"), ("nan", 10.0, 11.0, (float("nan"), 0.0, 0.0), "world"),
          ("absurd", 11.0, 12.0, (-1e6, 0.0, 0.0), "world"), ("foreign frame", 12.0, 13.0, (-1.0, 0.0, 0.0), "camera"),
          ("silent", 13.0, 14.0, None, None)]
END = 14.0


class Faults(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.odom, self.hand = {}, {}
        self.timeouts = 0
        opts = dict(queue_size=100000, buff_size=2 ** 24, tcp_nodelay=True)
        self.pub = rospy.Publisher(NS + "/haptic/wrench_desired", WrenchStamped, queue_size=100, tcp_nodelay=True)
        self.ack = rospy.Publisher(NS + "/recorder/ack", PointStamped, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber(NS + "/hand/wrench", WrenchStamped, self.on_hand, **opts)
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, self.on_timeouts, queue_size=10)
        rospy.Subscriber(NS + "/odometry", Odometry, self.on_odom, **opts)

    def on_timeouts(self, m):
        self.timeouts = m.data

    def on_hand(self, m):
        f = m.wrench.force
        with self.lock:
            self.hand[m.header.stamp.to_nsec()] = (f.x, f.y, f.z)

    def on_odom(self, m):
        t = m.header.stamp.to_sec()
        p = m.pose.pose.position
        with self.lock:
            self.odom[m.header.stamp.to_nsec()] = (p.x, p.y, p.z)
        for name, t0, t1, force, frame in PHASES:
            if t0 <= t < t1 and force is not None:
                w = WrenchStamped()
                w.header.stamp = m.header.stamp
                w.header.frame_id = frame
                w.wrench.force.x, w.wrench.force.y, w.wrench.force.z = force
                try:
                    self.pub.publish(w)
                except rospy.ROSException:
                    pass
        a = PointStamped()
        a.header.stamp = m.header.stamp
        try:
            self.ack.publish(a)
        except rospy.ROSException:
            pass


def norm(v):
    return math.sqrt(sum(a * a for a in v))


class HapticFaultsTest(unittest.TestCase):
    def test_faults(self):
        rec = Faults()
        deadline = time.time() + 200.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while not rospy.is_shutdown() and time.time() < deadline:
            with rec.lock:
                if rec.odom and max(rec.odom) * 1e-9 >= END:
                    break
            time.sleep(0.05)
        with rec.lock:
            odom, hand = dict(rec.odom), dict(rec.hand)
        timeouts = rec.timeouts
        self.assertGreaterEqual(max(odom) * 1e-9, END)
        hold = [odom[k] for k in odom if 9.5 <= k * 1e-9 <= 10.0]
        p_hold = [sum(p[i] for p in hold) / len(hold) for i in range(3)]
        print("\n=== haptic faults: hold point [%.4f %.4f %.4f] m ===" % tuple(p_hold))
        for name, t0, t1, force, frame in PHASES:
            ks = [k for k in hand if t1 - 0.5 <= k * 1e-9 <= t1]
            f = [sum(hand[k][i] for k in ks) / len(ks) for i in range(3)]
            dev = max(norm([a - b for a, b in zip(odom[k], p_hold)]) for k in odom if t0 <= k * 1e-9 <= t1)
            if name == "valid":
                print("  %s: hand feels [%+.4f %+.4f %+.4f] N over [%.1f, %.1f] s (requirement: -1 N in x within "
                      "10 %%)" % tuple([name] + f + [t1 - 0.5, t1]))
                self.assertLessEqual(norm([f[0] + 1.0, f[1], f[2]]), 0.1)
            else:
                print("  %s: hand feels |F| = %.4f N over [%.1f, %.1f] s (requirement < 0.2 N: zero rendered); max "
                      "deviation from the hold point %.4f m (requirement < 0.05 m)" % (name, norm(f), t1 - 0.5, t1, dev))
                self.assertLess(norm(f), 0.2, name)
                self.assertLess(dev, 0.05, name)
        print("lockstep timeouts: %d (requirement 0)" % timeouts)
        self.assertEqual(timeouts, 0)


if __name__ == "__main__":
    rospy.init_node("haptic_faults_test")
    rostest.rosrun("aerial_phri", "haptic_faults_test", HapticFaultsTest)
