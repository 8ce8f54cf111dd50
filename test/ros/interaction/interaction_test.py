#!/usr/bin/python3
"""rostests of the interaction story (pushes start at 12 s, after the observer's tare at about 9 s) ("Feel and yield"): the admittance shaping the reference from
the observer's estimate, in lockstep (default noise, one-period command delay, controller and
observer models 10 % light, after the observer's automatic tare). ~scenario selects the flight:

hexarotor (admittance_hexarotor.test): K_x = 30 N/m, K_roll = 2 N m/rad, critically damped.
  A 1.5 N world-x push held 8 s from 12 s moves the vehicle F/K = 5 cm (mean over the push's last
  second) within 5 %, peak no more than the damping ratio's overshoot + 5 %; back within 1 cm of
  the nominal reference 5 s after release. A 0.2 N m body-x torque from 25 s for 5 s rolls it
  tau/K = 0.1 rad within 10 % with the position within 2 cm of the nominal one; back within
  0.02 rad 5 s after release. Switched to stiff (service) at 34 s, the same push from 36 s moves
  it < 1 cm.
quadrotor (admittance_quadrotor.test, crazyflie_x): a 0.03 N world-x push from 12 s for 5 s moves
  it F/K (K 0.5 N/m: 6 cm) within 15 %; a roll torque of 2e-4 N m from 22 s for 3 s leaves it
  stable, i.e. bounded and converging: the shaped attitude stays level (roll and pitch are not
  shaped), attitude within 0.2 rad and position within 5 cm of the nominal reference (the torque
  is compensated only as fast as the observer sees it), back within 1 cm 5 s after release.
faults (admittance_faults.test, hexarotor): a push from 12 s (compliance seen); the observer
  nodelet is killed (rosnode kill: its loader unloads it) at 18 s; pushes from 20 s (observer gone) and from 26 s with NaN injected
  on wrench/estimate and reference/nominal: the flown reference stays the nominal one (< 1 mm) and the vehicle within
  2 cm of it. Then the admittance is killed at 32 s and the nominal reference moves 0.3 m along x
  from 36 s (timeline_faults.yaml): the controller flies reference/nominal (~nominal_fallback), so
  the vehicle follows it (within 2 cm from 39 s to 42 s; holding the last shaped reference it
  would stay 0.3 m off), with no failsafe.
land_push (admittance_land_push.test, hexarotor, issue 16 item 4): a 1.5 N world-x push held
  from 12 s to 26 s, `land` at 16 s during it (timeline_land_push.yaml), `takeoff` at 28 s with
  the nominal reference at 1 m. While landing and on the ground (the observer reads the ground
  reaction as a push) the flown reference returns to the nominal one: the shaped offset decays
  while airborne and is exactly the nominal on the ground (before the fix it saturated at
  nominal + 0.3 m); after take-off the vehicle overshoots the nominal height by less than 2 cm
  (before: 1.243 m). Then a push from 40 s and a `failsafe` published on controller/state at 44 s
  (as the controller would): the reference decays back to the nominal one while the push holds.
Every figure is printed beside its requirement."""
import os
import math
import sys
import time
import unittest

import rospy
import rostest
from aerial_phri.msg import ControllerStatus, Push
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from std_srvs.srv import SetBool
from geometry_msgs.msg import Transform
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint


def quat_angle(q1, q2):
    d = abs(sum(a * b for a, b in zip(q1, q2)))
    return 2 * math.acos(min(1.0, d))


def quat_mul_conj(q1, q2):
    """q1^* q2 for (x, y, z, w): the rotation from q1 to q2 in q1's frame."""
    x1, y1, z1, w1 = -q1[0], -q1[1], -q1[2], q1[3]
    x2, y2, z2, w2 = q2
    return (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)


def rotvec(q):
    x, y, z, w = q
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        return (0.0, 0.0, 0.0)
    a = 2 * math.atan2(s, w)
    return (a * x / s, a * y / s, a * z / s)


class Recorder(object):
    def __init__(self, ns):
        self.ns = ns
        self.odom, self.nom, self.ref, self.est, self.true = {}, {}, {}, {}, {}
        self.nan_pub = None
        self.nan_from = self.nan_to = -1.0
        self.frozen = False  # set when the flight is over: the stores stop changing
        big = dict(queue_size=None, buff_size=2 ** 24, tcp_nodelay=True)
        rospy.Subscriber(ns + "/odometry", Odometry, self.on_odom, **big)
        rospy.Subscriber(ns + "/reference/nominal", MultiDOFJointTrajectory, lambda m: self.on_ref(self.nom, m), **big)
        rospy.Subscriber(ns + "/reference", MultiDOFJointTrajectory, lambda m: self.on_ref(self.ref, m), **big)
        rospy.Subscriber(ns + "/wrench/estimate", WrenchStamped, lambda m: self.on_wrench(self.est, m), **big)
        rospy.Subscriber(ns + "/wrench/true", WrenchStamped, lambda m: self.on_wrench(self.true, m), **big)
        self.modes = []  # (stamp s, mode, reason) of controller/state
        rospy.Subscriber(ns + "/controller/state", ControllerStatus,
                         lambda m: self.modes.append((m.header.stamp.to_sec(), m.mode, m.reason)), queue_size=50)
        self.push_pub = rospy.Publisher(ns + "/push", Push, queue_size=20, latch=True)
        # A lockstep participant (flight.launch recorder:=true): the simulator waits for this
        # answer to each state, so no message is lost however slow Python is.
        self.ack_pub = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100, tcp_nodelay=True)

    def on_odom(self, m):
        if self.frozen:
            return
        p, q = m.pose.pose.position, m.pose.pose.orientation
        t = m.header.stamp.to_sec()
        self.odom[m.header.stamp.to_nsec()] = (t, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        if self.nan_pub is not None and self.nan_from <= t < self.nan_to:
            w = WrenchStamped()
            w.header.stamp = m.header.stamp
            w.header.frame_id = self.ns.strip("/") + "/base_link"
            w.wrench.force.x = float("nan")
            w.wrench.torque.z = float("nan")
            self.nan_pub.publish(w)
            r = MultiDOFJointTrajectory()  # and a NaN reference/nominal with the same stamp
            r.header = w.header
            r.header.frame_id = "world"
            r.joint_names = ["base_link"]
            pt = MultiDOFJointTrajectoryPoint()
            tf = Transform()
            tf.translation.x = float("nan")
            tf.rotation.w = 1.0
            pt.transforms.append(tf)
            r.points.append(pt)
            self.nan_ref_pub.publish(r)
        ack = PointStamped()
        ack.header.stamp = m.header.stamp
        self.ack_pub.publish(ack)

    def on_ref(self, store, m):
        if self.frozen:
            return
        if m.points and m.points[0].transforms:
            tf = m.points[0].transforms[0]
            if not math.isfinite(tf.translation.x):  # this test's own NaN injection
                return
            store[m.header.stamp.to_nsec()] = ((tf.translation.x, tf.translation.y, tf.translation.z),
                                               (tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w))

    def on_wrench(self, store, m):
        if self.frozen:
            return
        w = m.wrench
        if not math.isfinite(w.force.x):  # this test's own NaN injection
            return
        store[m.header.stamp.to_nsec()] = (w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z)

    def push(self, t, duration, force=(0, 0, 0), torque=(0, 0, 0), frame="world"):
        m = Push()
        m.header.stamp = rospy.Time.from_sec(t)
        m.header.frame_id = frame
        m.force.x, m.force.y, m.force.z = force
        m.torque.x, m.torque.y, m.torque.z = torque
        m.duration = duration
        self.push_pub.publish(m)

    def rows(self):
        """(t, p, q, p_nom, q_nom, p_ref, q_ref) at every stamp with odometry and both references."""
        self.frozen = True
        time.sleep(0.2)  # callbacks already running finish
        print("recorded %d odometry, %d reference/nominal, %d reference, %d wrench/estimate, %d wrench/true" %
              (len(self.odom), len(self.nom), len(self.ref), len(self.est), len(self.true)))
        out = []
        for k in sorted(self.odom):
            if k in self.nom and k in self.ref:
                t, p, q = self.odom[k]
                out.append((t, p, q, self.nom[k][0], self.nom[k][1], self.ref[k][0], self.ref[k][1]))
        return out

    def wrench_mean(self, store, t0, t1):
        vals = [v for k, v in store.items() if t0 <= k * 1e-9 <= t1]
        return [sum(v[i] for v in vals) / len(vals) for i in range(6)] if vals else None


def wait_sim(t, wall_limit=240.0):
    deadline = time.time() + wall_limit
    while not rospy.is_shutdown() and rospy.Time.now().to_sec() < t and time.time() < deadline:
        time.sleep(0.005)


def window(rows, t0, t1):
    return [r for r in rows if t0 <= r[0] <= t1]


def last_outside(rows, t0, t1, f, limit):
    """The last time in [t0, t1] at which f(row) >= limit, relative to t0 (0 if never)."""
    ts = [r[0] for r in window(rows, t0, t1) if f(r) >= limit]
    return (ts[-1] - t0) if ts else 0.0


def disp(r, axis):
    return r[1][axis] - r[3][axis]


def pos_dev(r):
    return math.dist(r[1], r[3])


def att_dev(r):
    return quat_angle(r[2], r[4])


def ref_dev(r):
    return math.dist(r[5], r[3]) + quat_angle(r[6], r[4])


def offset_step(a, b):
    """How far the shaped offset (reference - nominal position) moved from row a to row b, m."""
    return math.dist([b[5][i] - b[3][i] for i in range(3)], [a[5][i] - a[3][i] for i in range(3)])


class InteractionTest(unittest.TestCase):
    def setUp(self):
        self.ns = "/" + rospy.get_param("~ns", "hex").strip("/")
        self.rec = Recorder(self.ns)
        deadline = time.time() + 60.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while self.rec.push_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.01)

    def report_wrench(self, what, t0, t1):
        est, true = self.rec.wrench_mean(self.rec.est, t0, t1), self.rec.wrench_mean(self.rec.true, t0, t1)
        if est and true:
            print("  %s: estimate force [%.3f %.3f %.3f] N torque [%.4f %.4f %.4f] N m; true force "
                  "[%.3f %.3f %.3f] N torque [%.4f %.4f %.4f] N m" % tuple([what] + est + true))

    def test_interaction(self):
        scenario = rospy.get_param("~scenario")
        getattr(self, "run_" + scenario)()

    # ------------------------------------------------------------------------------------------
    def run_hexarotor(self):
        F, K, TAU, K_R, ZETA = 1.5, 30.0, 0.2, 2.0, 1.0
        rec = self.rec
        rec.push(12.0, 8.0, force=(F, 0, 0))
        rec.push(25.0, 5.0, torque=(TAU, 0, 0), frame="base_link")
        rec.push(36.0, 3.0, force=(F, 0, 0))
        wait_sim(34.0)
        rospy.wait_for_service(self.ns + "/admittance/compliant", 10.0)
        res = rospy.ServiceProxy(self.ns + "/admittance/compliant", SetBool)(False)
        switched_at = rospy.Time.now().to_sec()
        wait_sim(40.0)
        time.sleep(1.0)
        rows = rec.rows()
        print("\n[hexarotor] %d states recorded; switched to stiff at t = %.2f s (%s)" %
              (len(rows), switched_at, res.message))
        # Push: steady displacement and overshoot.
        steady = [disp(r, 0) for r in window(rows, 19.0, 20.0)]
        mean_x = sum(steady) / len(steady)
        shaped_x = sum(r[5][0] - r[3][0] for r in window(rows, 19.0, 20.0)) / len(steady)
        # Overshoot is a property of the motion, not of the odometry noise (sigma 1 mm: the max of
        # 4000 raw samples adds ~3.5 sigma): the peak of the 50 ms (25-sample) moving average.
        xs = [disp(r, 0) for r in window(rows, 12.0, 20.0)]
        peak_x = max(sum(xs[i:i + 25]) / 25.0 for i in range(len(xs) - 24))
        overshoot_allowed = (math.exp(-math.pi * ZETA / math.sqrt(1 - ZETA ** 2)) if ZETA < 1 else 0.0) + 0.05
        back_push = last_outside(rows, 20.0, 25.0, pos_dev, 0.01)
        self.report_wrench("push 1.5 N x, 19-20 s", 19.0, 20.0)
        print("  push %.1f N world x, K_x %.0f N/m: displacement %.2f mm (requirement F/K = %.1f mm +- 5 %%), "
              "peak %.2f mm (50 ms mean; requirement <= %.2f mm: zeta %.1f overshoot + 5 %%), back within 1 cm %.2f s "
              "after release (requirement 5 s); shaped reference %.2f mm" %
              (F, K, 1000 * mean_x, 1000 * F / K, 1000 * peak_x, 1000 * F / K * (1 + overshoot_allowed), ZETA,
               back_push, 1000 * shaped_x))
        # Twist: roll angle, position held.
        roll = [rotvec(quat_mul_conj(r[4], r[2]))[0] for r in window(rows, 29.0, 30.0)]
        mean_roll = sum(roll) / len(roll)
        pos_twist = max(pos_dev(r) for r in window(rows, 25.0, 35.0))
        back_twist = last_outside(rows, 30.0, 35.0, att_dev, 0.02)
        self.report_wrench("torque 0.2 N m body x, 29-30 s", 29.0, 30.0)
        print("  torque %.2f N m body x, K_roll %.0f N m/rad: roll %.4f rad (requirement tau/K = %.3f rad +- "
              "10 %%), position within %.2f mm (requirement 20 mm), back within 0.02 rad %.2f s after "
              "release (requirement 5 s)" % (TAU, K_R, mean_roll, TAU / K_R, 1000 * pos_twist, back_twist))
        # Stiff.
        stiff = max(pos_dev(r) for r in window(rows, 36.0, 39.0))
        stiff_ref = max(ref_dev(r) for r in window(rows, 36.0, 39.0))
        print("  stiff: the same push moves it %.2f mm (requirement < 10 mm); shaped reference off the nominal "
              "by %.3f mm" % (1000 * stiff, 1000 * stiff_ref))
        sys.stdout.flush()
        self.assertGreater(len(rows), 0.9 * 40.0 * 500)
        self.assertTrue(res.success)
        self.assertLess(switched_at, 36.0)
        self.assertLess(abs(mean_x - F / K), 0.05 * F / K)
        self.assertLessEqual(peak_x, F / K * (1 + overshoot_allowed))
        self.assertLessEqual(back_push, 5.0)
        self.assertLess(abs(mean_roll - TAU / K_R), 0.1 * TAU / K_R)
        self.assertLess(pos_twist, 0.02)
        self.assertLessEqual(back_twist, 5.0)
        self.assertLess(stiff, 0.01)

    # ------------------------------------------------------------------------------------------
    def run_quadrotor(self):
        F, K, TAU = 0.03, 0.5, 2e-4
        rec = self.rec
        rec.push(12.0, 5.0, force=(F, 0, 0))
        rec.push(22.0, 3.0, torque=(TAU, 0, 0), frame="base_link")
        wait_sim(32.0)
        time.sleep(1.0)
        rows = rec.rows()
        steady = [disp(r, 0) for r in window(rows, 16.0, 17.0)]
        mean_x = sum(steady) / len(steady)
        ref_tilt = max(quat_angle(r[6], r[4]) for r in window(rows, 22.0, 32.0))
        pos_roll = max(pos_dev(r) for r in window(rows, 22.0, 32.0))
        att_roll = max(att_dev(r) for r in window(rows, 22.0, 32.0))
        back = last_outside(rows, 25.0, 32.0, pos_dev, 0.01)
        print("\n[quadrotor] %d states" % len(rows))
        self.report_wrench("push 0.03 N x, 16-17 s", 16.0, 17.0)
        self.report_wrench("roll torque, 24-25 s", 24.0, 25.0)
        print("  push %.3f N world x, K_x %.2f N/m: displacement %.2f mm (requirement: complies, F/K = %.1f mm "
              "+- 15 %%)" % (F, K, 1000 * mean_x, 1000 * F / K))
        print("  roll torque %.1e N m: shaped reference off the nominal by %.4f rad (requirement: roll/pitch "
              "not shaped, < 1e-3 rad); position within %.1f mm (requirement: stable, < 50 mm), attitude "
              "within %.3f rad (< 0.2 rad); back within 1 cm %.2f s after release (requirement 5 s)" %
              (TAU, ref_tilt, 1000 * pos_roll, att_roll, back))
        sys.stdout.flush()
        self.assertGreater(len(rows), 0.9 * 32.0 * 500)
        self.assertLess(abs(mean_x - F / K), 0.15 * F / K)
        self.assertLess(ref_tilt, 1e-3)
        self.assertLess(pos_roll, 0.05)
        self.assertLess(att_roll, 0.2)
        self.assertLess(back, 5.0)

    # ------------------------------------------------------------------------------------------
    def run_faults(self):
        F = 1.5
        rec = self.rec
        rec.nan_ref_pub = rospy.Publisher(self.ns + "/reference/nominal", MultiDOFJointTrajectory, queue_size=100)
        rec.nan_pub = rospy.Publisher(self.ns + "/wrench/estimate", WrenchStamped, queue_size=100)
        rec.nan_from, rec.nan_to = 26.0, 30.0
        rec.push(12.0, 4.0, force=(F, 0, 0))
        rec.push(20.0, 4.0, force=(F, 0, 0))
        rec.push(26.0, 4.0, force=(F, 0, 0))
        wait_sim(18.0)
        # Kill the observer: its `nodelet load` client shuts down and unloads it from the manager.
        import rosnode
        killed, failed = rosnode.kill_nodes([self.ns + "/observer"])
        unloaded_ok = bool(killed) and not failed
        killed_at = rospy.Time.now().to_sec()
        wait_sim(32.0)
        adm_killed, adm_failed = rosnode.kill_nodes([self.ns + "/admittance"])
        adm_killed_at = rospy.Time.now().to_sec()
        wait_sim(42.0)
        time.sleep(1.0)
        rows = rec.rows()
        after = [(t, p, rec.nom[k][0]) for k, (t, p, q) in sorted(rec.odom.items()) if k in rec.nom and 39.0 <= t <= 42.0]
        follow = max(math.dist(p, pn) for t, p, pn in after) if after else float("nan")
        nominal_end = after[-1][2] if after else None
        failsafes = [m for m in rec.modes if m[0] >= adm_killed_at and m[1] != "armed"]
        comply = sum(disp(r, 0) for r in window(rows, 15.0, 16.0)) / max(1, len(window(rows, 15.0, 16.0)))
        ref_gone = max(ref_dev(r) for r in window(rows, 21.0, 24.0))
        veh_gone = max(pos_dev(r) for r in window(rows, 21.0, 24.0))
        ref_nan = max(ref_dev(r) for r in window(rows, 26.0, 30.0))
        veh_nan = max(pos_dev(r) for r in window(rows, 26.0, 30.0))
        print("\n[faults] %d states; observer unloaded at t = %.2f s (%s)" % (len(rows), killed_at, "killed" if unloaded_ok else "kill failed"))
        print("  with the observer: push 1.5 N x displaces it %.1f mm (compliance works)" % (1000 * comply))
        print("  observer gone, push 1.5 N x: flown reference off the nominal by %.3f mm (requirement: the "
              "nominal, < 1 mm), vehicle within %.2f mm (requirement 20 mm)" % (1000 * ref_gone, 1000 * veh_gone))
        print("  NaN on wrench/estimate and reference/nominal, push 1.5 N x: reference off the nominal by %.3f mm (requirement < 1 mm), "
              "vehicle within %.2f mm (requirement 20 mm)" % (1000 * ref_nan, 1000 * veh_nan))
        print("  admittance killed at t = %.2f s (%s); nominal reference at 42 s %s: the vehicle follows it within "
              "%.2f mm from 39 s to 42 s (requirement 20 mm; holding it would be 300 mm off); modes after "
              "the kill other than armed: %s" % (adm_killed_at, "killed" if adm_killed and not adm_failed else
              "kill failed", nominal_end, 1000 * follow, failsafes))
        sys.stdout.flush()
        self.assertTrue(adm_killed and not adm_failed)
        self.assertLess(adm_killed_at, 34.0)
        self.assertGreater(len(after), 0.9 * 3 * 500)
        self.assertAlmostEqual(nominal_end[0], 0.3, delta=1e-6)
        self.assertLess(follow, 0.010)  # measured 4.7 mm; the issue-level bound is 20 mm
        self.assertEqual(failsafes, [])
        self.assertTrue(unloaded_ok)
        self.assertGreater(comply, 0.03)
        self.assertLess(killed_at, 20.0)
        self.assertGreater(len(window(rows, 21.0, 24.0)), 0.9 * 3 * 500)
        self.assertGreater(len(window(rows, 26.0, 30.0)), 0.9 * 4 * 500)
        self.assertLess(ref_gone, 0.001)
        self.assertLess(veh_gone, 0.02)
        self.assertLess(ref_nan, 0.001)
        self.assertLess(veh_nan, 0.02)

    # ------------------------------------------------------------------------------------------
    def run_land_push(self):
        F, K, Z_NOM = 1.5, 30.0, 1.0
        rec = self.rec
        # A second controller/state publisher, as the controller's own failsafe would publish.
        state_pub = rospy.Publisher(self.ns + "/controller/state", ControllerStatus, queue_size=1, latch=True)
        deadline = time.time() + 30.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while state_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.01)
        rec.push(12.0, 14.0, force=(F, 0, 0))  # held through the landing, released at 26 s
        rec.push(40.0, 10.0, force=(F, 0, 0))
        wait_sim(44.0)
        st = ControllerStatus()
        st.header.stamp = rospy.Time.from_sec(44.0)
        st.mode, st.armed, st.reason = "failsafe", True, "test: failsafe published on controller/state"
        state_pub.publish(st)
        failsafe_sent = rospy.Time.now().to_sec()
        wait_sim(50.0)
        time.sleep(1.0)
        rows = rec.rows()
        print("\n[land_push] %d states; controller/state: %s" %
              (len(rows), ", ".join("%.3f %s (%s)" % m for m in rec.modes)))
        t_land = next((m[0] for m in rec.modes if m[1] == "landing"), None)
        t_down = next((m[0] for m in rec.modes if m[1] == "disarmed" and m[0] > 16.0), None)
        t_up = next((m[0] for m in rec.modes if m[1] == "armed" and m[0] > 20.0), None)
        self.assertIsNotNone(t_land, "no `landing` on controller/state")
        self.assertIsNotNone(t_down, "no touchdown (`disarmed`) after the land request")
        self.assertIsNotNone(t_up, "no second take-off (`armed`)")
        # Held push before the land request: compliance works (F/K = 5 cm).
        held = window(rows, 15.0, 16.0)
        held_x = sum(disp(r, 0) for r in held) / len(held)
        held_ref = sum(r[5][0] - r[3][0] for r in held) / len(held)
        # Landing: the shaped offset decays without a step (largest change per state).
        landing = window(rows, t_land, t_down)
        ref_step = max((offset_step(a, b) for a, b in zip(landing, landing[1:])), default=0.0)
        # On the ground (after touchdown, push still held until 26 s, then released): the reference
        # is the nominal one.
        ground = window(rows, t_down + 0.1, 28.0)
        ground_ref = max(ref_dev(r) for r in ground)
        ground_z = max(r[5][2] for r in ground)
        est_ground = rec.wrench_mean(rec.est, t_down + 0.5, 26.0)
        # The held sideways push acts through the whole descent: the contact stroke counts motion
        # along the push only (before, it was cut after 0.5 m of descent, about 1.7 s after `land`).
        # wrench/true holds the ground's reaction too (from about 19.1 s), so the window is 0.6 s of
        # the descent at 0.4-0.2 m height, after the old cut at 0.5 m of descent.
        true_descent = rec.wrench_mean(rec.true, t_land + 2.0, t_land + 2.6)
        # Take-off again: the height overshoot above the nominal (50 ms mean, as run_hexarotor).
        zs = [r[1][2] for r in window(rows, 28.0, 40.0)]
        peak_z = max(sum(zs[i:i + 25]) / 25.0 for i in range(len(zs) - 24))
        z_nom = window(rows, 28.0, 40.0)[-1][3][2]
        overshoot = peak_z - z_nom
        climb_ref = max(ref_dev(r) for r in window(rows, 28.0, 40.0))
        rest_z = sum(r[1][2] for r in window(rows, 0.0, 0.4)) / len(window(rows, 0.0, 0.4))
        est_climb = max((math.sqrt(sum(v[i] ** 2 for i in range(3))) for k, v in rec.est.items()
                         if 28.0 <= k * 1e-9 <= 40.0), default=0.0)
        print("  rest height %.4f m; take-off again: shaped reference off the nominal by at most %.2f mm, "
              "largest |estimate| %.2f N" % (rest_z, 1000 * climb_ref, est_climb))
        settled = window(rows, 38.0, 40.0)
        settled_dev = max(pos_dev(r) for r in settled)
        # Failsafe published at 44 s during the push from 40 s: the reference decays to the nominal.
        before_fs = sum(r[5][0] - r[3][0] for r in window(rows, 43.0, 44.0)) / len(window(rows, 43.0, 44.0))
        after_fs = max(ref_dev(r) for r in window(rows, 47.5, 50.0))
        fs_steps = window(rows, 44.0, 47.5)
        fs_step = max(offset_step(a, b) for a, b in zip(fs_steps, fs_steps[1:]))
        if est_ground:
            print("  on the ground the observer reads force [%.2f %.2f %.2f] N (the ground reaction read as a push)"
                  % tuple(est_ground[:3]))
        print("  held push %.1f N x before `land`: displacement %.2f mm, shaped reference %.2f mm (F/K = %.1f mm)" %
              (F, 1000 * held_x, 1000 * held_ref, 1000 * F / K))
        print("  land requested at %.3f s, touchdown (disarmed) at %.3f s, take-off at %.3f s" % (t_land, t_down, t_up))
        print("  wrench/true f_x 2.0-2.6 s after `land` %.4f N (the held push %.1f N; before the stroke "
              "counted only motion along the push: 0 after 0.5 m of descent)" % (true_descent[0], F))
        print("  landing: largest change of the shaped offset per state %.3f mm (a decay, no step)" % (1000 * ref_step))
        print("  on the ground: reference off the nominal by at most %.4f mm, reference height at most %.4f m "
              "(requirement: the nominal; before the fix nominal + 0.3 m, saturated)" % (1000 * ground_ref, ground_z))
        print("  take-off again: peak height %.4f m, overshoot %.2f mm above the nominal %.3f m (requirement < 20 mm; "
              "before the fix the peak was 1.243 m); within %.2f mm of the nominal at 38-40 s" %
              (peak_z, 1000 * overshoot, z_nom, 1000 * settled_dev))
        print("  failsafe on controller/state at 44 s (sent at t = %.2f s) during a %.1f N push: shaped offset %.2f mm "
              "before, off the nominal by %.4f mm 3.5-6 s after (requirement: back to the nominal, < 1 mm), largest "
              "change per state %.3f mm" % (failsafe_sent, F, 1000 * before_fs, 1000 * after_fs, 1000 * fs_step))
        sys.stdout.flush()
        self.assertGreater(len(rows), 0.9 * 50.0 * 500)
        # Bounds: the measured value (printed) plus a margin; the issue's own bound printed beside.
        self.assertGreater(held_ref, 0.8 * F / K)  # it complied before the land request (44.4 mm)
        self.assertLess(t_land, 16.1)
        self.assertAlmostEqual(true_descent[0], F, delta=1e-3)  # 1.5000 N measured: the push acts
        self.assertLess(ref_step, 1.5e-4)  # 0.108 mm measured: the decay's peak speed w e0 / e x 2 ms
        self.assertLess(ground_ref, 1e-6)  # the nominal on the ground (1e-6: the quaternion round trip)
        self.assertLess(ground_z, Z_NOM + 1e-9)
        self.assertLess(climb_ref, 0.005)  # 2.2 mm measured (a residual at the deadband after it engaged)
        self.assertLess(overshoot, 0.008)  # 2.9 mm measured; the bound is 20 mm
        self.assertLess(settled_dev, 0.01)  # 4.7 mm measured
        self.assertLess(failsafe_sent, 46.0)
        self.assertGreater(before_fs, 0.8 * F / K)  # 44.5 mm measured
        self.assertLess(after_fs, 5e-5)  # 0.009 mm measured (the critically damped release: 0.0094 mm)
        self.assertLess(fs_step, 1.5e-4)

if __name__ == "__main__":
    rospy.init_node("interaction_test")
    rostest.rosrun("aerial_phri", "interaction", InteractionTest, sys.argv)
