#!/usr/bin/python3
"""rostest of a shipped launch file (test/ros/launch/<file>.test includes launch/<file>.launch
itself, headless, in lockstep, with a short duration): each ~scenario checks that scenario's own
numbers from every state t_k (odometry at t_k joined with the reference stamped t_k): either it
answers each state as the launch's optional recorder participant (recorder:=true; the simulator
waits for it, so it loses nothing), or, where the launch's report records the run, it reads the
report's bag once the report is done (the launch's own product).

  interaction        interaction.launch realtime:=false: a person's 1.5 N world-x push (Push on
                     hex/push, as `rostopic pub` sends it) from 13 s for 4 s moves the hexarotor
                     F/K = 5 cm (K 30 N/m): mean displacement over the push's last 0.5 s (ratio to F/K: ASSERT)
  push_interaction   push_interaction.launch duration:=19: the script's 2 N shove at 15 s for 3 s:
                     F/K = 6.7 cm (ratio: ASSERT); the report wrote its figures (~output_dir)
  quad_vs_hex        quad_vs_hex.launch duration:=19: both vehicles in one world, side by side
                     (y = +0.6 / -0.6 m, within 1 cm) hovering 1.2 m apart; the hexarotor's 2 N shove
                     F/K = 6.7 cm, the quadrotor's 0.02 N shove F/K = 4 cm (ratios: ASSERT);
                     neither drops at the observer's tare (~7.6 s);
                     the report wrote both namespaces
  hover_and_reorient hover_and_reorient.launch duration:=23: hover error from 10 s to 20 s
                     < 1 cm RMS, < 2 cm max; the 0.2 rad roll step at 20 s reaches 90 % in < 1.0 s
  crazyflie          crazyflie.launch duration:=27: the unsmoothed 0.5 m step at 20 s in x and y:
                     overshoot < 15 % of the step, within 2 % of it in < 4 s
  sim                sim.launch z:=1 rotors:=hover (no controller): after 1 s of sim time the
                     vehicle has fallen less than 2 cm (free fall: 4.9 m); the rotors spin
                     (joint_states), tf world -> hex/base_link

Every figure is printed beside its requirement; ASSERT holds what is asserted: the figure measured
at this commit plus a stated margin, tighter than the requirement, so a regression fails first."""
import glob
import math
import os
import sys
import time
import unittest

import rospy
import rostest
import rosbag
from aerial_phri.msg import Push
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import MultiDOFJointTrajectory

# Asserted: measured (this commit, lockstep, default noise) plus a margin; requirement in the docstring.
ASSERT = {
    # displacement / (F/K) at the end of the push: measured ratio and the band asserted around it
    "interaction": {"ratio": (0.908, 0.04)},        # measured 45.4 mm of 50.0 mm (0.908), 4 s hold
    "push_interaction": {"ratio": (0.799, 0.04)},   # measured 53.3 mm of 66.7 mm (0.799), 3 s hold
    "quad_vs_hex": {"hex_ratio": (0.799, 0.04),     # the same as push_interaction: the same physics
                    "quad_ratio": (0.943, 0.06),    # measured 37.7 mm of 40.0 mm (0.943; 0.643 before the disturbance feedback shaping, docs/disturbance_feedback.md)
                    "side": 0.01,                   # measured < 1 mm from y = +-0.6 m, z = 1 m
                    "tare_dip": 0.015},             # measured 6.3 mm (183 mm when disturbance feedback read the tared estimate)
    "hover_and_reorient": {"e_rms": 0.003, "e_max": 0.008, "rise": 0.7},  # measured 1.8 mm, 4.3 mm, 0.514 s
    "crazyflie": {"overshoot": 0.06, "settle": 1.8},                      # measured 3.0 %, 1.27 s
    "sim": {"fall": 0.005},                                               # measured 0.0 mm
}
# What the displacement ratios are asked to be: the interaction rostests require F/K within 5 %
# (hexarotor, 8 s hold) and 15 % (quadrotor, 5 s hold). These scenarios hold each push 3-4 s, and
# the observer's estimate at its end is ~11 % low (1.78 N of a true 2.0 N, the 10 %-light model),
# so they reach less: asserted is the figure measured here, so that a regression shows.
REQUIREMENT = "F/K within 5 % (hexarotor) / 15 % (quadrotor) after an 8 s / 5 s hold (interaction rostests)"



def quat_rpy(q):
    x, y, z, w = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


class Vehicle(object):
    """Odometry and reference/nominal of one namespace, by stamp (ns)."""

    def __init__(self, ns, ack=True, bag=None):
        self.ns = ns
        self.odom, self.ref = {}, {}
        if bag:  # the report's bag: every state of the run
            for topic, m, _ in rosbag.Bag(bag).read_messages(topics=[ns + "/odometry", ns + "/reference/nominal"]):
                (self.on_odom if topic.endswith("odometry") else self.on_ref)(m)
            return
        # The optional lockstep participant `recorder` (flight.launch recorder:=true): one answer per state.
        self.ack = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100, tcp_nodelay=True) if ack else None
        rospy.Subscriber(ns + "/odometry", Odometry, self.on_odom, queue_size=None, buff_size=2 ** 24,
                         tcp_nodelay=True)
        rospy.Subscriber(ns + "/reference/nominal", MultiDOFJointTrajectory, self.on_ref, queue_size=None,
                         buff_size=2 ** 24, tcp_nodelay=True)

    def on_odom(self, m):
        p, q = m.pose.pose.position, m.pose.pose.orientation
        self.odom[m.header.stamp.to_nsec()] = ((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        if getattr(self, "ack", None):
            a = PointStamped()
            a.header.stamp = m.header.stamp
            self.ack.publish(a)

    def on_ref(self, m):
        if m.points and m.points[0].transforms:
            tf = m.points[0].transforms[0]
            self.ref[m.header.stamp.to_nsec()] = ((tf.translation.x, tf.translation.y, tf.translation.z),
                                                  (tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w))

    def joined(self, t0, t1):
        """[(t, p, q, p_ref, q_ref)] for t0 <= t <= t1 where both arrived."""
        out = []
        for k in sorted(self.odom):
            t = k * 1e-9
            if t0 <= t <= t1 and k in self.ref:
                out.append((t, self.odom[k][0], self.odom[k][1], self.ref[k][0], self.ref[k][1]))
        return out


def wait_sim(t_end, wall_limit=400.0):
    start = time.time()
    while not rospy.is_shutdown() and rospy.Time.now().to_sec() < t_end:
        if time.time() - start > wall_limit:
            return False
        rospy.rostime.wallsleep(0.05)
    rospy.rostime.wallsleep(0.3)
    return True


class LaunchScenario(unittest.TestCase):
    def enough(self, rows, t0, t1, rate=500.0):
        expected = (t1 - t0) * rate
        print("  states received in [%.1f, %.1f] s: %d of %d" % (t0, t1, len(rows), int(expected)))
        self.assertGreater(len(rows), 0.5 * expected, "too few states received to score")

    def displacement(self, veh, t_end, force, stiffness):
        """Mean x displacement from the nominal reference over [t_end - 0.5, t_end] vs F/K."""
        rows = veh.joined(t_end - 0.5, t_end)
        self.enough(rows, t_end - 0.5, t_end)
        d = sum(r[1][0] - r[3][0] for r in rows) / len(rows)
        fk = force / stiffness
        ratio = d / fk
        print("  %s: displacement %.1f mm vs F/K %.1f mm (F %.3g N, K %.3g N/m): ratio %.3f" %
              (veh.ns, 1000 * d, 1000 * fk, force, stiffness, ratio))
        return ratio

    def assert_ratio(self, ratio, band, what):
        want, tol = band
        print("  %s: ratio %.3f, asserted %.3f +- %.2f; requirement: %s" % (what, ratio, want, tol, REQUIREMENT))
        self.assertLess(abs(ratio - want), tol, "%s: displacement / (F/K) %.3f, want %.3f +- %.2f" %
                        (what, ratio, want, tol))

    def report_bag(self, ns, title):
        """Waits for the report's summary (written after its bag is closed) and returns the bag."""
        out_dir = rospy.get_param("~output_dir")
        stem = os.path.join(out_dir, "%s_%s" % (ns.strip("/"), title))
        deadline = time.time() + 400 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while time.time() < deadline and not os.path.exists(stem + "_report.json"):
            time.sleep(0.5)
        self.assertTrue(os.path.exists(stem + "_report.json"), "the report wrote no %s_report.json" % stem)
        return stem + ".bag"

    def report_files(self, names):
        out_dir = rospy.get_param("~output_dir")
        deadline = time.time() + 120 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        missing = names
        while time.time() < deadline:
            missing = [n for n in names if not glob.glob(os.path.join(out_dir, n))]
            if not missing:
                break
            time.sleep(0.5)
        print("  report files in %s: %s" % (out_dir, sorted(os.listdir(out_dir)) if os.path.isdir(out_dir) else "none"))
        self.assertEqual(missing, [], "the report did not write %s" % missing)

    def test_scenario(self):
        scenario = rospy.get_param("~scenario")
        a = ASSERT[scenario]
        print("\n=== %s (launch/%s.launch) ===" % (scenario, scenario))
        if scenario == "interaction":
            hex_ = Vehicle("/hex")
            pub = rospy.Publisher("/hex/push", Push, queue_size=1, latch=True)
            m = Push()
            m.header.stamp = rospy.Time.from_sec(13.0)
            m.header.frame_id = "world"
            m.force.x = 1.5
            m.duration = 4.0
            pub.publish(m)
            self.assertTrue(wait_sim(17.2), "sim time did not reach 17.2 s")
            self.assert_ratio(self.displacement(hex_, 17.0, 1.5, 30.0), a["ratio"], "hexarotor")
        elif scenario == "push_interaction":
            hex_ = Vehicle("/hex", bag=self.report_bag("/hex", "push_interaction_compliant"))
            self.assert_ratio(self.displacement(hex_, 18.0, 2.0, 30.0), a["ratio"], "hexarotor")
            self.report_files(["hex_push_interaction_compliant*"])
        elif scenario == "quad_vs_hex":
            hex_ = Vehicle("/hex", bag=self.report_bag("/hex", "quad_vs_hex"))
            quad = Vehicle("/quad", bag=self.report_bag("/quad", "quad_vs_hex"))
            rows_h, rows_q = hex_.joined(10.0, 14.5), quad.joined(10.0, 14.5)
            self.enough(rows_h, 10.0, 14.5)
            self.enough(rows_q, 10.0, 14.5)
            yh = sum(r[1][1] for r in rows_h) / len(rows_h)
            yq = sum(r[1][1] for r in rows_q) / len(rows_q)
            zh = sum(r[1][2] for r in rows_h) / len(rows_h)
            print("  side by side before the pushes: hex y %.3f m, quad y %.3f m (want +0.6 / -0.6); hex z %.3f m" %
                  (yh, yq, zh))
            self.assertLess(abs(yh - 0.6), a["side"])
            self.assertLess(abs(yq + 0.6), a["side"])
            self.assertLess(abs(zh - 1.0), a["side"])
            # The observer's automatic tare (t ~ 7.6 s) moves the 10 %-light model's error into its bias;
            # disturbance feedback reads the untared estimate, so the quadrotor does not drop there.
            for name, v in (("hexarotor", hex_), ("quadrotor", quad)):
                before, after = v.joined(6.0, 7.5), v.joined(7.5, 14.5)
                self.enough(before, 6.0, 7.5)
                z0 = sum(r[1][2] for r in before) / len(before)
                dip = z0 - min(r[1][2] for r in after)
                print("  %s: largest drop below its hover height from the tare to the pushes %.1f mm (asserted < %.0f mm; "
                      "the quadrotor dropped 183 mm when disturbance feedback read the tared estimate)"
                      % (name, 1000 * dip, 1000 * a["tare_dip"]))
                self.assertLess(dip, a["tare_dip"], name + " drops at the observer's tare")
            self.assert_ratio(self.displacement(hex_, 18.0, 2.0, 30.0), a["hex_ratio"], "hexarotor")
            self.assert_ratio(self.displacement(quad, 18.0, 0.02, 0.5), a["quad_ratio"], "quadrotor")
            self.report_files(["hex_quad_vs_hex*", "quad_quad_vs_hex*"])
        elif scenario == "hover_and_reorient":
            hex_ = Vehicle("/hex")
            self.assertTrue(wait_sim(22.2), "sim time did not reach 22.2 s")
            rows = hex_.joined(10.0, 20.0)
            self.enough(rows, 10.0, 20.0)
            e = [math.dist(r[1], r[3]) for r in rows]
            rms = math.sqrt(sum(x * x for x in e) / len(e))
            print("  hover 10-20 s: position error RMS %.1f mm (requirement < 10, asserted < %.0f), max %.1f mm "
                  "(requirement < 20, asserted < %.0f)" % (1000 * rms, 1000 * a["e_rms"], 1000 * max(e),
                                                          1000 * a["e_max"]))
            self.assertLess(rms, a["e_rms"])
            self.assertLess(max(e), a["e_max"])
            step = hex_.joined(20.0, 22.0)
            self.enough(step, 20.0, 22.0)
            reached = [r[0] for r in step if quat_rpy(r[2])[0] >= 0.9 * 0.2]
            rise = reached[0] - 20.0 if reached else float("inf")
            print("  roll step 0.2 rad at 20 s: 90 %% after %.3f s (requirement < 1.0 s, asserted < %.1f s)" %
                  (rise, a["rise"]))
            self.assertLess(rise, a["rise"])
        elif scenario == "crazyflie":
            quad = Vehicle("/quad")
            self.assertTrue(wait_sim(26.2), "sim time did not reach 26.2 s")
            rows = quad.joined(20.0, 26.0)
            self.enough(rows, 20.0, 26.0)
            worst_over, worst_settle = 0.0, 0.0
            for axis in (0, 1):
                dev = [(r[0], r[1][axis]) for r in rows]
                over = max(0.0, (max(v for _, v in dev) - 0.5) / 0.5)
                late = [t for t, v in dev if abs(v - 0.5) > 0.02 * 0.5]
                settle = (late[-1] - 20.0) if late else 0.0
                print("  step 0.5 m in %s at 20 s: overshoot %.1f %% (requirement < 15 %%, asserted < %.0f %%), "
                      "within 2 %% after %.2f s (requirement < 4 s, asserted < %.1f s)" %
                      ("xy"[axis], 100 * over, 100 * a["overshoot"], settle, a["settle"]))
                worst_over, worst_settle = max(worst_over, over), max(worst_settle, settle)
            self.assertLess(worst_over, a["overshoot"])
            self.assertLess(worst_settle, a["settle"])
        elif scenario == "sim":
            joints = []
            rospy.Subscriber("/hex/joint_states", JointState, lambda m: joints.append(m), queue_size=10)
            hex_ = Vehicle("/hex", ack=False)  # real time: the simulator awaits nobody
            start = time.time()
            while not hex_.odom and time.time() - start < 60 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
                rospy.rostime.wallsleep(0.05)
            self.assertTrue(hex_.odom, "no odometry")
            t_first = min(hex_.odom) * 1e-9
            self.assertTrue(wait_sim(t_first + 1.1, wall_limit=120), "sim time did not advance 1 s")
            ks = sorted(k for k in hex_.odom if k * 1e-9 <= t_first + 1.0)
            z0, z1 = hex_.odom[ks[0]][0][2], hex_.odom[ks[-1]][0][2]
            fall = z0 - z1
            print("  hover rotor speeds, no controller, from z = 1 m: z %.3f m at %.2f s, %.3f m at %.2f s: fell %.1f mm "
                  "in 1 s (free fall 4.9 m; asserted < %.0f mm)" % (z0, ks[0] * 1e-9, z1, ks[-1] * 1e-9, 1000 * fall,
                                                                 1000 * a["fall"]))
            self.assertLess(abs(1.0 - z0), a["fall"], "it had already fallen when the test connected")
            self.assertLess(abs(fall), a["fall"])
            self.assertGreater(z1, 0.5)
            self.assertTrue(joints, "no joint_states")
            speeds = [abs(v) for v in joints[-1].velocity]
            print("  rotors: %d joints, |speed| %.0f..%.0f rad/s" % (len(speeds), min(speeds), max(speeds)))
            self.assertEqual(len(speeds), 6)
            self.assertGreater(min(speeds), 100.0)
        else:
            self.fail("unknown ~scenario %s" % scenario)


if __name__ == "__main__":
    rospy.init_node("launch_scenario_test")
    rostest.rosrun("aerial_phri", "launch_scenario_" + rospy.get_param("~scenario", "unknown"), LaunchScenario,
                   sys.argv)
