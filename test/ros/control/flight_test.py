#!/usr/bin/python3
"""rostest for issue 4's "What it must show": flies a scenario in lockstep against multirotor_sim
(docs/conventions.md default noise, one-period command delay, motor model, controller model lighter than
the simulated vehicle) and checks the physical numbers. ~scenario selects the checks:

  hover_and_reorient  position error < 1 cm RMS, < 2 cm max from t = 10 s; each angle reaches 90 %
                      of its change within 1.0 s (roll, pitch) / 1.2 s (yaw); attitude error
                      < 0.02 rad RMS during holds
  crazyflie           per unsmoothed step: overshoot < 15 % of the step, settled within 2 % of the
                      step in < 4 s; lands and disarms
  quad_roll_ignored   a quadrotor given a 0.2 rad roll reference keeps position (deviation < 5 cm
                      and < 1 cm above its hover before) and level attitude (< 0.03 rad), and warns
  nodelet_hover       launch/flight.launch (all nodelets in one manager): hover at (0, 0, 1) within
                      1 cm RMS, 2 cm max from 6 s, no lockstep timeout
  stale_odometry      odometry relayed to the controller stops at t_drop: failsafe within
                      0.1 s + 2 periods, level attitude (< 0.05 rad) and a gentle descent
                      (0.1-0.5 m/s down), touchdown and disarm
  nan_reference       NaN references injected for 1 s, then NaN odometry for 0.5 s, are rejected
                      with warnings naming the field; the vehicle stays within 2 cm

Errors compare odometry at t_k with the reference stamped t_k (the timeline's pose at t_k).
The 6-DoF scenario has its own script (six_dof_tracking_test.py). Every figure is printed next
to the issue's requirement above; what is asserted is the figure measured with the shipped laws plus a stated margin (ASSERT below, "measured" in each comment), so
that a regression fails long before the requirement is reached. Parameters: ~scenario, ~ns, ~end_time (s sim), plus per-scenario ones."""
import math
import re
import sys
import time
import unittest

# Asserted limits: measured (this commit, docs/conventions.md noise, lockstep) plus a margin; the issue's
# requirement is the looser figure in the docstring and is printed beside each number.
ASSERT = {
    "hover_and_reorient": {"e_rms": 0.004, "e_max": 0.015, "rise": 0.9, "rise_yaw": 1.1,
                           "hold_rms": 0.006},    # measured 2.05 mm, 9.6 mm, 0.75 s, 0.98 s, 0.0036
    "nodelet_hover": {"e_rms": 0.004, "e_max": 0.010, "a_rms": 0.006},  # 1.9 mm, 5.1 mm, 0.0035
    "crazyflie": {"overshoot": 0.08, "settle": 2.2},    # measured 5.1 %, 1.40 s
    "quad_roll_ignored": {"dev": 0.012, "tilt": 0.018},  # measured 4.4 mm, 0.011 rad
    "nan_reference": {"dev": 0.008},                    # measured 4.2 mm
    "stale_odometry": {"tilt": 0.02},                   # measured 0.0076 rad
}

import rospy
import rostest
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from std_msgs.msg import String, UInt64
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
from geometry_msgs.msg import Transform, Twist, PointStamped

PKG = "aerial_phri"


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def quat_angle(q1, q2):
    """Geodesic angle ||log(R1^T R2)||, rad, for unit quaternions (x, y, z, w)."""
    d = abs(sum(a * b for a, b in zip(q1, q2)))
    return 2.0 * math.acos(min(1.0, d))


def rpy(q):
    """Z-Y-X (roll, pitch, yaw) with our own atan2 code (docs/conventions.md), rad."""
    x, y, z, w = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


class Recorder(object):
    def __init__(self, ns, relay_until=None):
        self.ns = ns
        self.odom = {}   # stamp_ns -> (t, p, q, v_body)
        self.ref = {}    # stamp_ns -> (p, q)
        self.status = []  # (wall, clock, data)
        self.logs = []
        self.timeouts = 0
        self.relay_until = relay_until
        self.relay_pub = None
        if relay_until is not None:
            self.relay_pub = rospy.Publisher(ns + "/odometry_relay", Odometry, queue_size=100,
                                             tcp_nodelay=True)
        # The recorder is an optional lockstep participant (flight_common.launch, flight.launch
        # recorder:=true): it answers each state on recorder/ack once it has stored it, so the
        # simulator cannot outrun it and no state is lost, whatever the machine load.
        self.ack_pub = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100,
                                       tcp_nodelay=True)
        rospy.Subscriber(ns + "/odometry", Odometry, self.on_odom, queue_size=100000,
                         buff_size=2 ** 24, tcp_nodelay=True)
        rospy.Subscriber(ns + "/reference/nominal", MultiDOFJointTrajectory, self.on_ref,
                         queue_size=100000, buff_size=2 ** 24)
        rospy.Subscriber(ns + "/controller/status", String, self.on_status, queue_size=100)
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=1000)
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, self.on_timeouts, queue_size=10)

    def on_odom(self, m):
        t = m.header.stamp.to_sec()
        if self.relay_pub is not None and t < self.relay_until:
            self.relay_pub.publish(m)
        p = m.pose.pose.position
        q = m.pose.pose.orientation
        v = m.twist.twist.linear
        if not all(math.isfinite(x) for x in (p.x, p.y, p.z)):
            return  # a test's own NaN injection, not a state of the simulator
        self.odom[m.header.stamp.to_nsec()] = (t, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w),
                                               (v.x, v.y, v.z))
        ack = PointStamped()
        ack.header.stamp = m.header.stamp
        self.ack_pub.publish(ack)

    def on_ref(self, m):
        if not m.points or not m.points[0].transforms:
            return
        tf = m.points[0].transforms[0]
        self.ref[m.header.stamp.to_nsec()] = (
            (tf.translation.x, tf.translation.y, tf.translation.z),
            (tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w))

    def on_status(self, m):
        self.status.append((time.time(), rospy.Time.now().to_sec(), m.data))

    def on_log(self, m):
        self.logs.append((m.level, m.name, m.msg))

    def on_timeouts(self, m):
        self.timeouts = m.data

    def samples(self):
        """Sorted (t, p, q, v_body, p_ref, q_ref) where both odometry and reference exist."""
        out = []
        for k in sorted(self.odom):
            if k in self.ref:
                t, p, q, v = self.odom[k]
                out.append((t, p, q, v, self.ref[k][0], self.ref[k][1]))
        return out


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")


class FlightTest(unittest.TestCase):
    def setUp(self):
        self.ns = "/" + rospy.get_param("~ns", "hex").strip("/")
        self.end_time = float(rospy.get_param("~end_time", 30.0))
        self.scenario = rospy.get_param("~scenario")
        relay = rospy.get_param("~relay_odometry_until", None)
        self.rec = Recorder(self.ns, float(relay) if relay is not None else None)

    def fly(self, during=None):
        """Waits (sim time) for end_time; during(t) is called every ~5 ms of wall time."""
        wall0 = time.time()
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < self.end_time:
            if during:
                during(rospy.Time.now().to_sec())
            time.sleep(0.005)
        time.sleep(0.5)  # let the last messages arrive
        wall = time.time() - wall0
        # The simulator runs on while the test ends: score [0, end_time] only.
        s = [x for x in self.rec.samples() if x[0] <= self.end_time]
        print("[%s] %.1f s of sim time in %.1f s wall (%.1fx real time), %d states, "
              "%d lockstep timeouts" % (self.scenario, self.end_time, wall, self.end_time / wall,
                                        len(s), self.rec.timeouts))
        # The recorder answers every state (lockstep participant): all of them are recorded.
        frac = float(rospy.get_param("~min_record_fraction", 0.99))
        self.assertGreater(len(s), frac * self.end_time * 500, "states missing from the record")
        return s

    def position_metrics(self, s, t_from):
        e = [dist(x[1], x[4]) for x in s if x[0] >= t_from]
        a = [quat_angle(x[2], x[5]) for x in s if x[0] >= t_from]
        return rms(e), max(e), rms(a), max(a)

    def angle_rise(self, s, t_cmd, axis, start, goal, within):
        """Time after t_cmd at which the Euler angle axis first covers 90 % of start -> goal."""
        change = goal - start
        for x in s:
            if x[0] < t_cmd:
                continue
            if x[0] > t_cmd + 5.0:
                break
            if (rpy(x[2])[axis] - start) / change >= 0.9:
                return x[0] - t_cmd
        return float("inf")

    # -----------------------------------------------------------------------------------------
    def test_scenario(self):
        getattr(self, "check_" + self.scenario)()

    def check_hover_and_reorient(self):
        s = self.fly()
        self.assertEqual(self.rec.timeouts, 0)
        e_rms, e_max, a_rms, a_max = self.position_metrics(s, 10.0)
        print("  position error from 10 s: RMS %.2f mm, max %.2f mm" % (1e3 * e_rms, 1e3 * e_max))
        # Steps: (t, axis, start, goal) per issue 4's timeline.
        steps = []
        for base in (0.0, 30.0):
            steps += [(20 + base, 0, 0.0, 0.2), (25 + base, 1, 0.0, -0.2), (30 + base, 2, 0.0, -0.52),
                      (40 + base, 0, 0.2, 0.0), (40 + base, 1, -0.2, 0.0), (40 + base, 2, -0.52, 0.0)]
        names = ("roll", "pitch", "yaw")
        worst = {}
        for t_cmd, axis, a0, a1 in steps:
            rise = self.angle_rise(s, t_cmd, axis, a0, a1, None)
            limit = 1.2 if axis == 2 else 1.0
            asserted = ASSERT["hover_and_reorient"]["rise_yaw" if axis == 2 else "rise"]
            print("  %s %.2f -> %.2f at %.0f s: 90 %% after %.3f s (requirement %.1f s, asserted "
                  "%.1f s)" % (names[axis], a0, a1, t_cmd, rise, limit, asserted))
            worst[(t_cmd, axis)] = (rise, asserted)
        # Holds: from 1.5 s after each command to the next command, from t = 10 s.
        cmds = sorted(set([10.0] + [st[0] for st in steps] + [80.0]))
        hold = []
        for t0, t1 in zip(cmds[:-1], cmds[1:]):
            hold += [quat_angle(x[2], x[5]) for x in s if t0 + 1.5 <= x[0] < t1]
        print("  attitude error during holds: RMS %.4f rad, max %.4f rad (requirement RMS < 0.02 "
              "rad); position requirement RMS < 10 mm, max < 20 mm" % (rms(hold), max(hold)))
        lim = ASSERT["hover_and_reorient"]
        self.assertLess(e_rms, lim["e_rms"])
        self.assertLess(e_max, lim["e_max"])
        for (t_cmd, axis), (rise, limit) in sorted(worst.items()):
            self.assertLess(rise, limit, "%s step at %.0f s" % (names[axis], t_cmd))
        self.assertLess(rms(hold), lim["hold_rms"])

    def check_nodelet_hover(self):
        # The shipped launch/flight.launch: simulator, controller and trajectory as nodelets in one
        # manager (intra-process); the first 20 s of hover and reorient.
        s = self.fly()
        self.assertEqual(self.rec.timeouts, 0)
        e_rms, e_max, a_rms, a_max = self.position_metrics(s, 6.0)
        worst = max((x for x in s if x[0] >= 6.0), key=lambda x: quat_angle(x[2], x[5]))
        print("  nodelets: position error from 6 s RMS %.2f mm, max %.2f mm (requirement 10 / 20 "
              "mm); attitude error RMS %.4f rad (requirement 0.02), max %.4f rad at %.3f s (rpy %s, "
              "reference %s)" %
              (1e3 * e_rms, 1e3 * e_max, a_rms, a_max, worst[0],
               ["%.4f" % a for a in rpy(worst[2])], ["%.4f" % a for a in rpy(worst[5])]))
        lim = ASSERT["nodelet_hover"]
        self.assertLess(e_rms, lim["e_rms"])
        self.assertLess(e_max, lim["e_max"])
        self.assertLess(a_rms, lim["a_rms"])

    def check_crazyflie(self):
        s = self.fly()
        self.assertEqual(self.rec.timeouts, 0)
        for t_step, goal, start in ((20.0, (0.5, 0.5), (0.0, 0.0)), (35.0, (0.0, 0.0), (0.5, 0.5))):
            window = [x for x in s if t_step <= x[0] < t_step + 15.0]
            for axis, name in ((0, "x"), (1, "y")):
                step = goal[axis] - start[axis]
                prog = [((x[1][axis] - start[axis]) / step, x[0]) for x in window]
                overshoot = max(0.0, max(p for p, _ in prog) - 1.0)
                out = [t for p, t in prog if abs(p - 1.0) > 0.02]
                settle = (out[-1] - t_step) if out else 0.0
                print("  step %s %.2f -> %.2f m at %.0f s: overshoot %.1f %% of the step "
                      "(requirement < 15 %%), settled within 2 %% after %.2f s (requirement < 4 s)"
                      % (name, start[axis], goal[axis], t_step, 100 * overshoot, settle))
                self.assertLess(overshoot, ASSERT["crazyflie"]["overshoot"])
                self.assertLess(settle, ASSERT["crazyflie"]["settle"])
        z_end = s[-1][1][2]
        print("  after land: z = %.3f m, status %s" %
              (z_end, self.rec.status[-1][2] if self.rec.status else "?"))
        self.assertLess(z_end, 0.05)
        self.assertEqual(self.rec.status[-1][2], "disarmed")

    def check_quad_roll_ignored(self):
        s = self.fly()
        t_roll = float(rospy.get_param("~roll_from", 10.0))
        t_back = float(rospy.get_param("~roll_until", 15.0))
        w = [x for x in s if t_roll <= x[0] <= t_back + 3.0]
        dev = max(dist(x[1], (0.0, 0.0, 1.0)) for x in w)
        # Baseline: the same hover before the roll reference (gains and noise, not the roll).
        base = max(dist(x[1], (0.0, 0.0, 1.0)) for x in s if t_roll - 4.0 <= x[0] < t_roll)
        tilt = max(max(abs(rpy(x[2])[0]), abs(rpy(x[2])[1])) for x in w)
        ref_roll = max(abs(rpy(x[5])[0]) for x in w)
        warned = [m for (_, _, m) in self.rec.logs if "roll/pitch of the reference" in m]
        print("  reference roll up to %.3f rad: position deviation from (0, 0, 1) max %.2f mm "
              "(%.2f mm in the 4 s before), tilt max %.4f rad, %d warning(s)" %
              (ref_roll, 1e3 * dev, 1e3 * base, tilt, len(warned)))
        self.assertGreater(ref_roll, 0.19)
        # Requirement: adds < 1 cm to the hover before, < 5 cm in all, tilt < 0.03 rad.
        self.assertLess(dev, base + 0.01)  # the roll reference adds < 1 cm
        self.assertLess(dev, ASSERT["quad_roll_ignored"]["dev"])
        self.assertLess(tilt, ASSERT["quad_roll_ignored"]["tilt"])
        self.assertGreater(len(warned), 0)

    def check_stale_odometry(self):
        s = self.fly()
        t_drop = self.rec.relay_until
        fs = [m for (_, _, m) in self.rec.logs if "odometry stale for" in m]
        self.assertTrue(fs, "no failsafe message")
        stale = float(re.search(r"odometry stale for ([0-9.]+) s", fs[0]).group(1))
        after = [x for x in s if x[0] >= t_drop]
        tilt = max(max(abs(rpy(x[2])[0]), abs(rpy(x[2])[1])) for x in after)
        # Vertical speed in world from the body twist (level attitude: ~ v_z body).
        desc = [x for x in after if t_drop + 1.5 <= x[0] <= t_drop + 2.5]
        vz = sum(x[3][2] for x in desc) / len(desc)
        z_end = s[-1][1][2]
        statuses = [d for (_, _, d) in self.rec.status]
        print("  odometry stopped at %.2f s: failsafe after %.3f s of stale odometry, tilt max "
              "%.4f rad, descent %.3f m/s at +2 s, z at the end %.3f m, status %s, "
              "%d lockstep timeouts" % (t_drop, stale, tilt, vz, z_end, statuses,
                                        self.rec.timeouts))
        # The failsafe timing (0.1 s + 2 periods; measured 0.102 s) and the descent band
        # (0.1-0.5 m/s; measured 0.29) are the failsafe's specification, asserted as such.
        self.assertLess(stale, 0.1 + 2 * 0.002 + 1e-6)
        self.assertLess(tilt, ASSERT["stale_odometry"]["tilt"])  # requirement 0.05 rad
        self.assertGreater(-vz, 0.1)
        self.assertLess(-vz, 0.5)
        self.assertIn("failsafe", statuses)
        self.assertEqual(statuses[-1], "disarmed")
        self.assertLess(z_end, 0.1)

    def check_nan_reference(self):
        t0 = float(rospy.get_param("~nan_from", 10.0))
        t1 = float(rospy.get_param("~nan_until", 11.0))
        t2, t3 = t1 + 1.0, t1 + 1.5  # NaN odometry injected too (as a broken estimator would)
        pub = rospy.Publisher(self.ns + "/reference/nominal", MultiDOFJointTrajectory, queue_size=10)
        odom_pub = rospy.Publisher(self.ns + "/odometry", Odometry, queue_size=10)
        sent = [0, 0]

        def inject(t):
            if t2 <= t < t3:
                o = Odometry()
                o.header.stamp = rospy.Time.now()
                o.header.frame_id = "world"
                o.pose.pose.position.z = float("nan")
                o.pose.pose.orientation.w = 1.0
                odom_pub.publish(o)
                sent[1] += 1
            if t0 <= t < t1:
                m = MultiDOFJointTrajectory()
                m.header.stamp = rospy.Time.now()
                m.header.frame_id = "world"
                p = MultiDOFJointTrajectoryPoint()
                tf = Transform()
                tf.translation.x = float("nan")
                tf.translation.z = 1.0
                tf.rotation.w = 1.0
                p.transforms.append(tf)
                p.velocities.append(Twist())
                p.accelerations.append(Twist())
                m.points.append(p)
                pub.publish(m)
                sent[0] += 1

        s = self.fly(inject)
        w = [x for x in s if t0 - 1.0 <= x[0] <= t3 + 2.0 and all(map(math.isfinite, x[1]))]
        dev = max(dist(x[1], (0.0, 0.0, 1.0)) for x in w)
        warned = [m for (_, _, m) in self.rec.logs
                  if "reference rejected" in m and "translation.x is not finite" in m]
        warned_odom = [m for (_, _, m) in self.rec.logs
                       if "odometry.pose.pose.position.z is not finite" in m]
        print("  %d NaN references sent in [%.1f, %.1f) s and %d NaN odometry messages in "
              "[%.1f, %.1f) s: position deviation max %.2f mm, %d + %d warning(s) naming the "
              "field, e.g. %r, %r" % (sent[0], t0, t1, sent[1], t2, t3, 1e3 * dev, len(warned),
                                      len(warned_odom), warned[0] if warned else "",
                                      warned_odom[0] if warned_odom else ""))
        self.assertGreater(sent[0], 0)
        self.assertGreater(sent[1], 0)
        self.assertLess(dev, ASSERT["nan_reference"]["dev"])  # requirement 2 cm
        self.assertGreater(len(warned), 0)
        self.assertGreater(len(warned_odom), 0)


if __name__ == "__main__":
    rospy.init_node("flight_test")
    rostest.rosrun(PKG, "flight_test_" + rospy.get_param("~scenario", "x"), FlightTest, sys.argv)
