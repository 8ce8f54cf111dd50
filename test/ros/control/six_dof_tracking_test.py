#!/usr/bin/python3
"""rostest of launch/six_dof_tracking.launch (Rajappa's thesis §5.7.2, tilted hexarotor, feedback
linearization, controller model 10 % light, default noise, lockstep). Issue requirement, over the
whole run from t = 10 s: position error < 2 cm RMS and < 5 cm max, attitude error < 0.03 rad RMS,
with the envelope stretches the trajectory node applied printed.

The trajectory node fits the timeline to 80 % of the rotor envelope at the reference attitude
(docs/timelines.md): the moves made while tilted (20 s, 30 s) ask for more lateral force than the
rotors have and must be stretched; the stretches are read from ~envelope/stretches. Errors compare
odometry at t_k with the reference stamped t_k. What is asserted is the figure measured with the
shipped law plus a stated margin (ASSERT), so a regression fails long before the requirement."""
import math
import os
import sys
import threading
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from flight_test import Recorder, dist, quat_angle, rms  # noqa: E402
from geometry_msgs.msg import PointStamped  # noqa: E402

PKG = "aerial_phri"


class PairRecorder(Recorder):
    """flight_test's Recorder, but it answers a state only once it holds both the odometry and the
    reference stamped t_k: the simulator then cannot run ahead of the reference subscription either
    (at full lockstep speed the trajectory's publisher queue would otherwise overflow towards
    this slower Python subscriber and drop references)."""

    def __init__(self, ns):
        self.lock = threading.Lock()
        self.acked = set()
        Recorder.__init__(self, ns)

    def ack_if_paired(self, stamp):
        with self.lock:
            k = stamp.to_nsec()
            if k in self.acked or k not in self.odom or k not in self.ref:
                return
            self.acked.add(k)
        ack = PointStamped()
        ack.header.stamp = stamp
        self.ack_pub.publish(ack)

    def on_odom(self, m):
        p, q, v = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist.linear
        if not all(math.isfinite(x) for x in (p.x, p.y, p.z)):
            return
        with self.lock:
            self.odom[m.header.stamp.to_nsec()] = (m.header.stamp.to_sec(), (p.x, p.y, p.z),
                                                   (q.x, q.y, q.z, q.w), (v.x, v.y, v.z))
        self.ack_if_paired(m.header.stamp)

    def on_ref(self, m):
        Recorder.on_ref(self, m)
        self.ack_if_paired(m.header.stamp)
REQUIREMENT = {"e_rms": 0.02, "e_max": 0.05, "a_rms": 0.03}  # m, m, rad (issue)
# Asserted: measured at this commit (lockstep, default noise, model 10 % light) plus a margin, so a
# regression fails long before the requirement. Measured 1.91 mm RMS, 5.80 mm max (at 37.5 s, the
# end of the stretched 30 s move), 0.0038 rad RMS. Without the stretch the same timeline flies
# 119 mm RMS, 518 mm max (closed-loop harness: the allocator clips the lateral force while tilted);
# the previous timeline (0.3 s attitude steps, no stretch) flew 158.7 mm RMS, 578.9 mm max here.
ASSERT = {"e_rms": 0.004, "e_max": 0.012, "a_rms": 0.008}


class SixDofTracking(unittest.TestCase):
    def test_six_dof_tracking(self):
        ns = "/" + rospy.get_param("~ns", "hex").strip("/")
        end_time = float(rospy.get_param("~end_time", 55.0))
        t_from = float(rospy.get_param("~score_from", 10.0))
        rec = PairRecorder(ns)
        # The node sets ~envelope/stretches at load, before it answers the first state.
        key = ns + "/trajectory/envelope/stretches"
        wall0 = time.time()
        while not rospy.has_param(key) and time.time() - wall0 < 60.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")) and not rospy.is_shutdown():
            time.sleep(0.05)
        stretches = rospy.get_param(key, None)
        self.assertIsNotNone(stretches, "%s not set: the trajectory node did not check the "
                             "envelope" % key)
        print("[six_dof_tracking] envelope stretches applied by the trajectory node:")
        for line in stretches:
            print("  " + line)
        # The two moves made while tilted exceed the envelope as written (issue; DESIGN: about
        # 0.2 m/s^2 left when decelerating at roll 0.2, the moves peak at 0.46-0.51 m/s^2).
        self.assertGreaterEqual(len([s for s in stretches if "duration" in s and "->" in s]), 2)

        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < end_time:
            time.sleep(0.01)
        time.sleep(0.5)
        wall = time.time() - wall0
        s = [x for x in rec.samples() if x[0] <= end_time]
        print("[six_dof_tracking] %.1f s of sim time in %.1f s wall, %d states (%d odometry, %d "
              "references), %d lockstep timeouts" % (end_time, wall, len(s), len(rec.odom),
                                                     len(rec.ref), rec.timeouts))
        self.assertGreater(len(s), 0.99 * end_time * 500, "states missing from the record")
        self.assertEqual(rec.timeouts, 0)
        w = [x for x in s if x[0] >= t_from]
        e = [dist(x[1], x[4]) for x in w]
        a = [quat_angle(x[2], x[5]) for x in w]
        worst = max(w, key=lambda x: dist(x[1], x[4]))
        e_rms, e_max, a_rms = rms(e), max(e), rms(a)
        print("  whole run from %.0f s: position error RMS %.2f mm (requirement < 20, asserted "
              "< %.0f), max %.2f mm at t = %.2f s (requirement < 50, asserted < %.0f); attitude "
              "error RMS %.4f rad (requirement < 0.03, asserted < %.3f), max %.4f rad" %
              (t_from, 1e3 * e_rms, 1e3 * ASSERT["e_rms"], 1e3 * e_max, worst[0],
               1e3 * ASSERT["e_max"], a_rms, ASSERT["a_rms"], max(a)))
        self.assertLess(e_rms, ASSERT["e_rms"])
        self.assertLess(e_max, ASSERT["e_max"])
        self.assertLess(a_rms, ASSERT["a_rms"])


if __name__ == "__main__":
    rospy.init_node("six_dof_tracking_test")
    rostest.rosrun(PKG, "six_dof_tracking", SixDofTracking, sys.argv)
