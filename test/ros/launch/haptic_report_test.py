#!/usr/bin/python3
"""launch/haptic.launch itself with its report (haptic_report.test: hexarotor, 200 N/m wall,
scripted hand, lockstep, default noise, 17 s): the report's haptic figures are checked against
hand/wrench and haptic/wrench_desired recomputed here, independently, from the report's own bag
with rosbag's reader (not the report's parser).

Requirements (issue "the researcher's bench": "its report prints per rendered component the felt
(hand/wrench) vs desired wrench, steady-state error, and stability; it records a bag and writes
plots like the other scenarios"; docs/haptics.md's 10 % budget, per component): over the hold
window [11, 12] s (the last second before the hand lets go at 12 s):
  - the report's felt and desired means equal the ones recomputed here (to 1e-9 N, N m);
  - every component within its budget: a force component within 10 % of |F_desired|, a couple
    component within 10 % of max(|M_desired|, |P| |F_desired|), P the handle point;
  - the report says stable (no growing ripple, tilt < 0.3 rad, at rest after the release);
  - the bag, the CSV and the plots (tracking, rotors, wrench and the haptic figure) exist.

~hand: interactive (haptic_interactive.test: hand:=interactive, paced lockstep at real-time factor
1, report:=true duration:=16): this test is the person: from 6.5 s of sim time it publishes
hand/pose at 50 Hz of wall time, stamp zero (as `rostopic pub -r 50` does), taking the handle where
it is and moving it smoothly over 2 s to (0.125, 0, 0.9) m, 2.5 cm behind the wall; the hold window
is the run's last second [15, 16] s; the same checks
(the interactive hand holds within the same 10 % per-component budget), no release."""
import json
import math
import os
import threading
import time
import unittest

import rosbag
import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry

NAMES = ("f_x", "f_y", "f_z", "m_x", "m_y", "m_z")
HANDLE = (0.0, 0.0, -0.10)
# ~hand: hold window (s), and the felt f_x asserted beside the requirement: measured, within 2 %
# (scripted: docs/haptics.md's -3.172 N felt vs -3.120 N desired in the haptic rostest over the
# same window).
CASES = {"scripted": dict(hold=(11.0, 12.0), fx_felt=-3.172),
         "interactive": dict(hold=(15.0, 16.0), fx_felt=None)}
HAND_AT = (0.125, 0.0, 0.9)  # m, world: 2.5 cm behind the wall plane x = 0.10 m
HAND_FROM = 6.5  # s sim
HAND_MOVE = 2.0  # s sim (paced: about as much wall time)


class Person(object):
    """A person's hand, as a tool publishing hand/pose at 50 Hz of wall time with stamp zero (applied
    on arrival: no lockstep participant): at HAND_FROM s of sim time it takes the handle where it
    is (p + R P from the odometry) and moves it smoothly (cosine) to HAND_AT over HAND_MOVE s, then
    holds it there. (A jump straight to HAND_AT, 12.5 cm in one message, is read by the controller
    as the hand letting go: docs/haptics.md.)"""

    def __init__(self):
        self.t, self.handle, self.grab = 0.0, None, None
        self.pub = rospy.Publisher("/hex/hand/pose", PoseStamped, queue_size=10)
        rospy.Subscriber("/hex/odometry", Odometry, self.on_odom, queue_size=1)
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def on_odom(self, m):
        p, q = m.pose.pose.position, m.pose.pose.orientation
        x, y, z, w = q.x, q.y, q.z, q.w
        # R P for P = (0, 0, pz): the third column of R times pz
        pz = HANDLE[2]
        r = (2 * (x * z + w * y) * pz, 2 * (y * z - w * x) * pz, (1 - 2 * (x * x + y * y)) * pz)
        self.handle = (p.x + r[0], p.y + r[1], p.z + r[2])
        self.t = m.header.stamp.to_sec()

    def loop(self):
        m = PoseStamped()
        m.header.frame_id = "world"
        m.pose.orientation.w = 1.0
        while not rospy.is_shutdown():
            if self.t >= HAND_FROM and self.handle is not None:
                if self.grab is None:
                    self.grab = self.handle
                s = min(1.0, (self.t - HAND_FROM) / HAND_MOVE)
                s = 0.5 - 0.5 * math.cos(math.pi * s)
                m.pose.position.x, m.pose.position.y, m.pose.position.z = [
                    a + s * (b - a) for a, b in zip(self.grab, HAND_AT)]
                try:
                    self.pub.publish(m)
                except rospy.ROSException:
                    return
            time.sleep(0.02)


def norm(v):
    return math.sqrt(sum(a * a for a in v))


class HapticReportTest(unittest.TestCase):
    def test_report(self):
        hand_mode = rospy.get_param("~hand", "scripted")
        HOLD, FX_FELT = CASES[hand_mode]["hold"], CASES[hand_mode]["fx_felt"]
        if hand_mode == "interactive":
            Person()
        out_dir = rospy.get_param("~output_dir")
        stem = os.path.join(out_dir, "hex_haptic_wall_feedback_linearization")
        deadline = time.time() + 400 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while time.time() < deadline and not os.path.exists(stem + "_report.json"):
            time.sleep(0.5)
        self.assertTrue(os.path.exists(stem + "_report.json"), "the report wrote no %s_report.json" % stem)
        time.sleep(1.0)  # the file is written in one go; give its close a moment
        report = json.load(open(stem + "_report.json"))
        h = report.get("haptic")
        self.assertIsNotNone(h, "the report has no haptic section")
        self.assertNotIn("error", h, h.get("error"))
        print("\n=== haptic report (launch/haptic.launch, hexarotor, wall, hand %s) ===" % hand_mode)
        print("  report window %s s, frame %s, %d states" % (h["window_s"], h["frame"], h["states"]))
        self.assertEqual(h["frame"], "world")
        self.assertAlmostEqual(h["window_s"][0], HOLD[0], places=9)
        self.assertAlmostEqual(h["window_s"][1], HOLD[1], places=9)

        # --- recomputed here from the bag, with rosbag's own reader ---------------------------
        hand, desired, odom = {}, {}, set()
        with rosbag.Bag(report["bag"]) as bag:
            for topic, m, _ in bag.read_messages(topics=["/hex/hand/wrench", "/hex/haptic/wrench_desired",
                                                        "/hex/odometry"]):
                k = m.header.stamp.to_nsec()
                if topic == "/hex/odometry":
                    odom.add(k)
                    continue
                self.assertEqual(m.header.frame_id, "world", "%s in frame %s" % (topic, m.header.frame_id))
                f, t = m.wrench.force, m.wrench.torque
                (hand if topic == "/hex/hand/wrench" else desired)[k] = (f.x, f.y, f.z, t.x, t.y, t.z)
        keys = [k for k in sorted(desired) if k in hand and k in odom and HOLD[0] <= k * 1e-9 <= HOLD[1]]
        print("  bag: %d hand/wrench, %d haptic/wrench_desired; %d stamps with both in [%.0f, %.0f] s" %
              (len(hand), len(desired), len(keys), HOLD[0], HOLD[1]))
        self.assertGreater(len(keys), 400, "too few stamps with both wrenches in the hold window")
        self.assertEqual(len(keys), h["states"])
        felt = [sum(hand[k][i] for k in keys) / len(keys) for i in range(6)]
        want = [sum(desired[k][i] for k in keys) / len(keys) for i in range(6)]
        F_d, M_d = norm(want[:3]), norm(want[3:])
        budget_f, budget_m = 0.10 * F_d, 0.10 * max(M_d, norm(HANDLE) * F_d)
        print("  requirement: every component within 10 %% of the desired force/couple: +-%.4f N (|F_d| %.4f N), "
              "+-%.5f N m" % (budget_f, F_d, budget_m))
        for i, n in enumerate(NAMES):
            c = h["components"][n]
            err = felt[i] - want[i]
            budget = budget_f if i < 3 else budget_m
            print("  %s: recomputed felt %+.5f desired %+.5f error %+.5f (%.0f %% of the budget); report felt %+.5f "
                  "desired %+.5f error %+.5f, %s" % (n, felt[i], want[i], err, 100 * abs(err) / budget, c["felt"],
                                                      c["desired"], c["error"], "within" if c["within"] else "OUTSIDE"))
            self.assertTrue(c["rendered"], "%s: the hexarotor renders all six" % n)
            self.assertAlmostEqual(c["felt"], felt[i], delta=1e-9)
            self.assertAlmostEqual(c["desired"], want[i], delta=1e-9)
            self.assertAlmostEqual(c["budget"], budget, delta=1e-9)
            self.assertLessEqual(abs(err), budget, "%s: error %.4f beyond its 10 %% budget %.4f" % (n, err, budget))
            self.assertTrue(c["within"])
        if FX_FELT is not None:
            print("  f_x felt %.4f N, asserted %.3f N +- 2 %% (measured in the haptic rostest)" % (felt[0], FX_FELT))
            self.assertLess(abs(felt[0] - FX_FELT), 0.02 * abs(FX_FELT))
        s = h["stability"]
        print("  stability: %s" % s)
        self.assertTrue(s["stable"])
        self.assertLess(s["max_tilt_rendering_rad"], 0.3)
        if hand_mode == "scripted":
            self.assertTrue(s["at_rest"])

        # --- the products: bag, CSV, plots ----------------------------------------------------
        files = [report["bag"], report["csv"]] + report["figures"]
        print("  files: %s" % files)
        self.assertIn(stem + "_haptic.png", report["figures"])
        for suffix in (".png", "_rotors.png", "_wrench.png"):
            self.assertIn(stem + suffix, report["figures"])
        for f in files:
            self.assertTrue(os.path.exists(f), "%s missing" % f)


if __name__ == "__main__":
    rospy.init_node("haptic_report_test")
    rostest.rosrun("aerial_phri", "haptic_report_test", HapticReportTest)
