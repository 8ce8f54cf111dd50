#!/usr/bin/python3
"""rostest for the controller side of the hardening issue (items 2, 3, 4, 9): the tilted hexarotor
hovers at 1 m (hardening_common.launch) and the test breaks one thing. ~scenario selects it:

  reference_killed  real time: the trajectory (reference source) is killed at ~t_kill; the
                    controller warns "reference stale" within 0.5 s of the last reference and
                    holds it (vehicle within 5 cm, level); the respawned source is flown again
  blind             real time: odometry and imu both stop at ~t_drop (topic_tools relays that the
                    test kills); the blind failsafe starts within ~imu_timeout + one watchdog
                    period; no wild motion (open loop: no climb, tilt < 0.2 rad until the
                    first ground contact, no flip at touchdown, drift < 1.5 m, descent slower
                    than 1.3 m/s); motors off, on the ground
  time_jump         lockstep: the simulator is killed at ~t_kill and respawned, so sim time jumps
                    back about 5 s; the controller and the trajectory reset and the vehicle hovers
                    within 5 cm of (0, 0, 1) again
  far_reference     lockstep: references 1 km away are injected for 1 s: rejected with a warning
                    naming the workspace; the vehicle holds within 5 cm. Also checks
                    command/attitude_thrust (one per state, thrust ~ weight, attitude flown)
  bad_state         lockstep, two runs of the same world (simulator, controller and trajectory
                    respawned): in the second, odometry stamped ~lead ahead of the clock (one with
                    NaN position, one a valid copy) is published by the test node; the odometry
                    streams of both runs are bit-identical
  estimate          lockstep, ~disturbance_feedback on: the test answers every state t_k with a
                    zero wrench/estimate stamped t_k (an optional observer participant; one NaN
                    among them), then stops at ~t_stop (a killed observer): the NaN is rejected
                    with a warning naming the field; the controller waits for the silent
                    observer only until the simulator's first republish, then flies on with a
                    zero estimate (named warnings) while the simulator drops the observer after
                    its ~max_missed_answers (3) timeouts; within 2 cm of the hover
  nodelet_source    launch/flight.launch (all nodelets in one manager) with ~state_source =
                    /flight_manager: the vehicle takes off and hovers (with a wrong name it
                    would ignore every state and the lockstep would never leave t = 0)
Every figure is printed beside its requirement. Parameters: ~scenario, ~ns, ~end_time (s sim)."""
import math
import os
import re
import sys
import time
import unittest

import rosnode
import rospy
import rostest
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import Imu
from std_msgs.msg import String, UInt64
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
from geometry_msgs.msg import PointStamped, Transform, Twist, WrenchStamped
from aerial_phri.msg import AttitudeThrust

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from flight_test import dist, quat_angle, rpy  # noqa: E402  (shared helpers; flight_test.py is not edited)

PKG = "aerial_phri"
PERIOD = 0.002  # s, the simulator's control period (500 Hz)


class Runs(object):
    """Odometry per run of the simulator (a new run starts when the stamps jump back), the logs,
    the controller's status and the reference stamps."""

    def __init__(self, ns):
        self.ns = ns
        self.runs = [[]]  # per run: (t, p, q, raw tuple for bit comparison)
        self.last_t = None
        self.logs = []  # (stamp s, node, level, text)
        self.status = []  # (clock s, data)
        self.ref_stamps = []
        self.relayed = {"odometry_relay": 0.0, "imu_relay": 0.0}  # newest relayed stamp, s
        self.timeouts = 0
        # A lockstep participant (hardening_common.launch / flight.launch recorder:=true): the
        # simulator waits for this answer to each state, so no state is lost.
        self.ack_pub = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100,
                                       tcp_nodelay=True)
        rospy.Subscriber(ns + "/odometry", Odometry, self.on_odom, queue_size=None,
                         buff_size=2 ** 24, tcp_nodelay=True)
        for topic, kind in (("odometry_relay", Odometry), ("imu_relay", Imu)):
            rospy.Subscriber(ns + "/" + topic, kind, self.on_relayed, callback_args=topic,
                             queue_size=1000)
        rospy.Subscriber(ns + "/reference/nominal", MultiDOFJointTrajectory, self.on_ref,
                         queue_size=100000, buff_size=2 ** 24)
        rospy.Subscriber(ns + "/controller/status", String, self.on_status, queue_size=100)
        self.attitude = {}  # stamp ns -> (q, thrust, frame_id)
        rospy.Subscriber(ns + "/command/attitude_thrust", AttitudeThrust, self.on_attitude,
                         queue_size=100000, buff_size=2 ** 24)
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=10000)
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, self.on_timeouts, queue_size=10)
        self.last_odom = None

    def on_relayed(self, m, topic):
        self.relayed[topic] = max(self.relayed[topic], m.header.stamp.to_sec())

    def on_odom(self, m):
        t = m.header.stamp.to_sec()
        if m._connection_header.get("callerid") not in ("/sim", "/flight_manager"):
            return  # only the simulator's states (the test's own injections are not physics)
        ack = PointStamped()
        ack.header.stamp = m.header.stamp
        self.ack_pub.publish(ack)
        if self.last_t is not None and t < self.last_t - 1.0:
            self.runs.append([])
        self.last_t = t
        p = m.pose.pose.position
        q = m.pose.pose.orientation
        v = m.twist.twist
        raw = (m.header.stamp.to_nsec(), p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.linear.x,
               v.linear.y, v.linear.z, v.angular.x, v.angular.y, v.angular.z)
        self.runs[-1].append((t, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w), raw))
        self.last_odom = m

    def on_attitude(self, m):
        q, f = m.orientation, m.thrust
        self.attitude[m.header.stamp.to_nsec()] = ((q.x, q.y, q.z, q.w), (f.x, f.y, f.z),
                                                   m.header.frame_id)

    def on_ref(self, m):
        self.ref_stamps.append(m.header.stamp.to_sec())

    def on_status(self, m):
        self.status.append((rospy.Time.now().to_sec(), m.data))

    def on_log(self, m):
        self.logs.append((m.header.stamp.to_sec(), m.name, m.level, m.msg))

    def on_timeouts(self, m):
        self.timeouts = m.data

    def find(self, pattern, node=None):
        return [(t, n, text) for (t, n, _, text) in self.logs
                if re.search(pattern, text) and (node is None or n == node)]


def tilt(q):
    r, p, _ = rpy(q)
    # Angle between body z and world z: acos(cos r cos p).
    return math.acos(max(-1.0, min(1.0, math.cos(r) * math.cos(p))))


class HardeningTest(unittest.TestCase):
    def setUp(self):
        self.ns = "/" + rospy.get_param("~ns", "hex").strip("/")
        self.end_time = float(rospy.get_param("~end_time", 10.0))
        self.scenario = rospy.get_param("~scenario")
        self.rec = Runs(self.ns)
        self.wall0 = time.time()

    def now(self):
        return rospy.Time.now().to_sec()

    def wait_until(self, pred, wall_limit, what, during=None):
        wall = time.time()
        while not rospy.is_shutdown() and not pred():
            if during:
                during(self.now())
            self.assertLess(time.time() - wall, wall_limit, "waited %.0f s wall for %s" %
                            (wall_limit, what))
            time.sleep(0.002)

    def settle(self):
        time.sleep(0.5)  # the last messages arrive
        print("[%s] %.1f s wall, %d run(s) of the simulator, %d lockstep timeouts (last run)" %
              (self.scenario, time.time() - self.wall0, len(self.rec.runs), self.rec.timeouts))

    def test_scenario(self):
        getattr(self, "check_" + self.scenario)()

    # -----------------------------------------------------------------------------------------
    def check_reference_killed(self):
        t_kill = float(rospy.get_param("~t_kill", 6.0))
        node = self.ns + "/trajectory"
        self.wait_until(lambda: self.now() >= t_kill, 60, "t_kill")
        rosnode.kill_nodes([node])
        t_killed = self.now()
        self.wait_until(lambda: self.now() >= self.end_time, 60, "end_time")
        self.settle()
        before = [t for t in self.rec.ref_stamps if t <= t_killed + 0.1]
        t_last = max(before)
        # Real time on a loaded machine may see a late reference before the kill too (held by
        # design): score the episode that starts after the last reference before the kill.
        def at(text):
            return float(re.search(r"at t = ([0-9.]+) s", text).group(1))
        stale = [x for x in self.rec.find(r"reference stale: the newest is") if at(x[2]) > t_last]
        self.assertTrue(stale, "no 'reference stale' warning")
        m = re.search(r"at t = ([0-9.]+) s .*holding \(([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\) m",
                      stale[0][2])
        t_warn = float(m.group(1))
        hold = tuple(float(m.group(i)) for i in (2, 3, 4))
        fresh = [x for x in self.rec.find(r"reference fresh again at t = ") if at(x[2]) > t_warn]
        t_fresh = float(re.search(r"t = ([0-9.]+)", fresh[0][2]).group(1)) if fresh else None
        t_to = t_fresh if t_fresh else self.end_time
        held = [x for x in self.rec.runs[0] if t_warn <= x[0] <= t_to]
        dev = max(dist(x[1], hold) for x in held)
        tl = max(tilt(x[2]) for x in held)
        after = [x for x in self.rec.runs[0] if t_fresh and t_fresh <= x[0] <= self.end_time]
        dev_after = max(dist(x[1], (0.0, 0.0, 1.0)) for x in after) if after else float("nan")
        print("  trajectory killed at %.3f s, last reference stamped %.3f s; 'reference stale' "
              "at %.3f s: after %.3f s (requirement < 0.5 s); holding %s: deviation max %.2f mm "
              "over %.2f s (requirement < 50 mm), tilt max %.4f rad (< 0.05 rad); respawned "
              "source flown again at %s s, deviation from (0, 0, 1) after it max %.2f mm (< 50 mm)"
              % (t_killed, t_last, t_warn, t_warn - t_last, hold, 1e3 * dev, t_to - t_warn, tl,
                 t_fresh, 1e3 * dev_after))
        self.assertLess(t_warn - t_last, 0.5)
        self.assertGreater(t_warn - t_last, 0.0)
        self.assertLess(dist(hold, (0.0, 0.0, 1.0)), 0.05)
        self.assertGreater(len(held), 0.5 * (t_to - t_warn) / PERIOD)
        self.assertLess(dev, 0.05)
        self.assertLess(tl, 0.05)
        self.assertIsNotNone(t_fresh, "the respawned reference source was not flown again")
        self.assertLess(dev_after, 0.05)

    def check_blind(self):
        t_drop = float(rospy.get_param("~t_drop", 6.0))
        self.wait_until(lambda: self.now() >= t_drop, 60, "t_drop")
        rosnode.kill_nodes([self.ns + "/state_relay_odometry", self.ns + "/state_relay_imu"])
        self.wait_until(lambda: self.now() >= self.end_time, 60, "end_time")
        self.settle()
        t_drop = max(self.rec.relayed.values())  # the newest state the relays passed on
        msgs = self.rec.find(r"blind failsafe, the trim torque")
        self.assertTrue(msgs, "no blind failsafe")
        stale = float(re.search(r"odometry stale for ([0-9.]+) s", msgs[0][2]).group(1))
        s = self.rec.runs[0]
        at_drop = [x for x in s if x[0] <= t_drop][-1]
        after = [x for x in s if x[0] >= t_drop]
        # Airborne: from the newest state to the first ground contact (z < 5 cm; the vehicle rests
        # at about 3 cm). The touchdown at about 1 m/s bounces it up to 2 cm and rocks it (seen:
        # 0.18 rad at z = 5.1 cm after an open-loop flight that never passed 0.023 rad): that is
        # the touchdown's figure, bounded by tl_all, not the open-loop flight's.
        contact = next((x for x in after if x[1][2] < 0.05), after[-1])
        tl = max(tilt(x[2]) for x in after if x[0] < contact[0])
        tl_all = max(tilt(x[2]) for x in after)
        drift = max(math.hypot(x[1][0] - at_drop[1][0], x[1][1] - at_drop[1][1]) for x in after)
        # Vertical speed from successive positions (world), before touchdown (z > 5 cm).
        vz = [(b[1][2] - a[1][2]) / (b[0] - a[0]) for a, b in zip(after[:-10:10], after[10::10])
              if b[0] > a[0] and a[1][2] > 0.05]
        vz_min = min(vz)
        z_end = s[-1][1][2]
        statuses = [d for (_, d) in self.rec.status]
        t_log = msgs[0][0]
        print("  relays killed, newest relayed state %.3f s, blind failsafe logged at %.3f s; "
              "odometry relayed until %.3f s, imu until %.3f s" %
              (t_drop, t_log, self.rec.relayed["odometry_relay"], self.rec.relayed["imu_relay"]))
        z_max = max(x[1][2] for x in after)

        def rate_near(t, half=0.01):  # body rate (odometry twist, noisy), mean over t +- half
            w = [x[3][11:14] for x in s if abs(x[0] - t) <= half]
            return [sum(c) / len(w) for c in zip(*w)] if w else [float("nan")] * 3
        w_entry = rate_near(t_log)
        w_later = rate_near(t_log + 0.3)
        predicted = re.search(r"predicted entry rate \(([-0-9., ]+)\)", msgs[0][2])
        print("  first ground contact %.3f s after the failsafe's start" % (contact[0] - t_log))
        print("  body rate at the failsafe's start (%.4f, %.4f, %.4f) rad/s (the controller predicted "
              "%s), 0.3 s later (after the rate cancel) (%.4f, %.4f, %.4f) rad/s" %
              (tuple(w_entry) + ((predicted.group(1) if predicted else "nothing"),) + tuple(w_later)))
        print("  odometry and imu stopped at %.2f s: blind failsafe after %.3f s without any state "
              "(requirement < 0.1 s imu_timeout + 0.02 s watchdog period + 0.03 s real-time "
              "jitter; odometry stale %.3f s). Open loop for 2 s: a body rate w0 left after the "
              "failsafe's rate cancel tilts it by w0 t and drifts it by g w0 t^3/6, a trim error "
              "d_tau by d_tau t^2 / (2 J) (w0 <= 0.15 rad/s: 0.3 rad, 2 m; d_tau 0.005 N m: "
              "0.1 rad): tilt max airborne %.4f rad (< 0.3 rad; asserted < 0.2 rad), with the "
              "touchdown %.4f rad (< 0.5 rad: it does not flip), horizontal drift max %.3f m (< 1.5 m), highest z "
              "%.3f m (no climb: < %.3f m + 0.05 m), fastest descent %.3f m/s (expected (1 - "
              "0.95) g 2 s = 0.98 m/s; < 1.3 m/s), z at the end %.3f m (< 0.1 m), status %s" %
              (t_drop, t_log - t_drop, stale, tl, tl_all, drift, z_max, at_drop[1][2], -vz_min,
               z_end, statuses))
        # The relays die one after the other: the failsafe is due imu_timeout (0.1 s) + one
        # watchdog period (0.02 s) after the newest state of either; 0.03 s real-time jitter.
        # ~imu_timeout_bound: 0.15 s; 0.2 s for a free-running controller (its timeouts >= 0.15 s).
        self.assertLess(t_log - t_drop, float(rospy.get_param("~imu_timeout_bound", 0.15)))
        # Measured (airborne until the first contact): 0.021-0.051 rad on an idle machine,
        # 0.032-0.058 rad with two busy loops per core; the core's starved-controller test reaches
        # 0.163 rad (lockstep_controller_participant_test). With the touchdown: 0.07-0.20 rad.
        self.assertLess(tl, 0.2)
        self.assertLess(tl_all, 0.5)
        self.assertLess(drift, 1.5)
        self.assertLess(z_max, at_drop[1][2] + 0.05)
        self.assertGreater(vz_min, -1.3)
        self.assertLess(z_end, 0.1)
        self.assertIn("blind_failsafe", statuses)
        self.assertEqual(statuses[-1], "disarmed")

    def check_time_jump(self):
        t_kill = float(rospy.get_param("~t_kill", 5.0))
        self.wait_until(lambda: self.now() >= t_kill, 60, "t_kill")
        rosnode.kill_nodes(["/sim"])
        self.wait_until(lambda: len(self.rec.runs) >= 2, 60, "the respawned simulator")
        self.wait_until(lambda: len(self.rec.runs[1]) > 0 and self.rec.runs[1][-1][0] >=
                        self.end_time, 90, "end_time in the second run")
        self.settle()
        run1, run2 = self.rec.runs[0], self.rec.runs[1]
        jump = run1[-1][0] - run2[0][0]
        ctrl = self.rec.find(r"time jumped back from .* law, stamps, reference")
        traj = self.rec.find(r"time jumped back from .* timeline restarted")
        hover = [x for x in run2 if x[0] >= self.end_time - 4.0]
        dev = max(dist(x[1], (0.0, 0.0, 1.0)) for x in hover)
        print("  simulator restarted: sim time %.3f s -> %.3f s (jump back %.3f s); controller: "
              "%r; trajectory: %r; second run hovers from %.1f s with deviation from (0, 0, 1) "
              "max %.2f mm (requirement < 50 mm), %d states, %d lockstep timeouts" %
              (run1[-1][0], run2[0][0], jump, ctrl[0][2] if ctrl else None,
               traj[0][2] if traj else None, self.end_time - 4.0, 1e3 * dev, len(run2),
               self.rec.timeouts))
        self.assertGreater(jump, 4.9)  # the issue: "jumps back 5 s" (at least)
        self.assertTrue(ctrl, "controller did not report the time jump")
        self.assertTrue(traj, "trajectory did not report the time jump")
        self.assertGreater(len(hover), 0.5 * 4.0 / PERIOD)
        self.assertLess(dev, 0.05)

    def check_far_reference(self):
        t0 = float(rospy.get_param("~inject_from", 6.0))
        t1 = float(rospy.get_param("~inject_until", 7.0))
        pub = rospy.Publisher(self.ns + "/reference/nominal", MultiDOFJointTrajectory,
                              queue_size=10)
        sent = [0]

        def inject(t):
            if t0 <= t < t1:
                m = MultiDOFJointTrajectory()
                m.header.stamp = rospy.Time.now()
                m.header.frame_id = "world"
                p = MultiDOFJointTrajectoryPoint()
                tf = Transform()
                tf.translation.x = 1000.0
                tf.translation.z = 1.0
                tf.rotation.w = 1.0
                p.transforms.append(tf)
                p.velocities.append(Twist())
                p.accelerations.append(Twist())
                m.points.append(p)
                pub.publish(m)
                sent[0] += 1

        self.wait_until(lambda: self.now() >= self.end_time, 90, "end_time", during=inject)
        self.settle()
        w = [x for x in self.rec.runs[0] if t0 - 1.0 <= x[0] <= self.end_time]
        dev = max(dist(x[1], (0.0, 0.0, 1.0)) for x in w)
        warned = self.rec.find(r"reference rejected by the limits: reference.p_W\[0\] = 1000 m "
                               r"is outside the workspace")
        print("  %d references 1 km away sent in [%.1f, %.1f) s: %d warning(s) (e.g. %r); "
              "position deviation from (0, 0, 1) max %.2f mm (requirement < 50 mm), %d lockstep "
              "timeouts" % (sent[0], t0, t1, len(warned), warned[0][2] if warned else "",
                            1e3 * dev, self.rec.timeouts))
        # command/attitude_thrust beside every command: stamped like the states, thrust against
        # the true weight (the law's integrator absorbs the model's 10 % mass error), attitude
        # the one flown.
        hover = [x for x in self.rec.runs[0] if 4.0 <= x[0] < t0]
        with_att = [x for x in hover if x[3][0] in self.rec.attitude]
        weight = 2.925 * 9.81  # urdf/hexarotor_tilted.urdf mass, N
        f_err = max(abs(math.sqrt(sum(c * c for c in self.rec.attitude[x[3][0]][1])) - weight)
                    for x in with_att) / weight
        q_err = max(quat_angle(self.rec.attitude[x[3][0]][0], x[2]) for x in with_att)
        frames = set(self.rec.attitude[x[3][0]][2] for x in with_att)
        print("  command/attitude_thrust for %d of %d states in [4, %.0f) s (requirement >= 80 %%): "
              "|thrust| within %.1f %% of the weight %.2f N (< 10 %%), attitude within %.4f rad of "
              "the vehicle's (< 0.05 rad), frames %s" % (len(with_att), len(hover), t0,
                                                       100 * f_err, weight, q_err, sorted(frames)))
        self.assertGreater(len(with_att), 0.8 * len(hover))
        self.assertLess(f_err, 0.1)
        self.assertLess(q_err, 0.05)
        self.assertEqual(frames, {"hex/base_link"})
        self.assertGreater(sent[0], 0)
        self.assertTrue(warned)
        self.assertGreater(len(w), 0.5 * (self.end_time - t0 + 1.0) / PERIOD)
        self.assertLess(dev, 0.05)
        self.assertEqual(self.rec.timeouts, 0)

    def check_estimate(self):
        t_nan = float(rospy.get_param("~t_nan", 2.0))
        t_stop = float(rospy.get_param("~t_stop", 3.0))
        pub = rospy.Publisher(self.ns + "/wrench/estimate", WrenchStamped, queue_size=100,
                              tcp_nodelay=True)
        sent = {"ok": 0, "nan": 0}

        def on_state(m):
            t = m.header.stamp.to_sec()
            if t >= t_stop or m._connection_header.get("callerid") != "/sim":
                return
            w = WrenchStamped()
            w.header.stamp = m.header.stamp
            w.header.frame_id = self.ns.strip("/") + "/base_link"
            if sent["nan"] == 0 and t >= t_nan:
                w.wrench.force.y = float("nan")
                sent["nan"] += 1
            else:
                sent["ok"] += 1
            pub.publish(w)

        rospy.Subscriber(self.ns + "/odometry", Odometry, on_state, queue_size=1000,
                         tcp_nodelay=True)
        self.wait_until(lambda: self.now() >= self.end_time, 90, "end_time")
        self.settle()
        nan = self.rec.find(r"wrench/estimate rejected: wrench.force is not finite; treated as zero")
        stale = self.rec.find(r"wrench/estimate stale at t = ")
        late = self.rec.find(r"wrench/estimate did not answer t = ")
        w = [x for x in self.rec.runs[0] if 5.0 <= x[0] <= self.end_time]
        dev = max(dist(x[1], (0.0, 0.0, 1.0)) for x in w)
        print("  %d estimates answered, 1 NaN at %.1f s, silent from %.1f s: NaN warning %r; "
              "%r; %r; %d lockstep timeouts (requirement <= 4: 3 for the simulator's drop of the "
              "optional observer, 1 for the controller's single wait); from 5 s to %.0f s deviation from "
              "(0, 0, 1) max %.2f mm (< 20 mm)" %
              (sent["ok"], t_nan, t_stop, nan[0][2] if nan else None,
               late[0][2] if late else None, stale[0][2] if stale else None, self.rec.timeouts,
               self.end_time, 1e3 * dev))
        self.assertGreater(sent["ok"], 0.9 * t_stop / PERIOD)
        self.assertTrue(nan)
        self.assertTrue(late)
        self.assertIn("republished", late[0][2])
        self.assertEqual(len(late), 1)
        self.assertTrue(stale)
        self.assertLessEqual(self.rec.timeouts, 4)
        self.assertGreater(len(w), 0.9 * (self.end_time - 5.0) / PERIOD)
        self.assertLess(dev, 0.02)

    def check_nodelet_source(self):
        # With a wrong ~state_source the controller would ignore every state: no answer, and the
        # simulator (lockstep, the controller required) would never get past t = 0.
        t_check = float(rospy.get_param("~t_check", 6.0))
        self.wait_until(lambda: self.rec.runs[0] and self.rec.runs[0][-1][0] >= t_check, 60,
                        "t_check")
        time.sleep(0.2)
        self.settle()
        # The hover of hover_and_reorient lasts until 20 s; the test may connect late (the
        # nodelets run at many times real time), so the hover is scored on what it recorded.
        s = [x for x in self.rec.runs[0] if t_check <= x[0] < 20.0]
        dev = max(dist(x[1], (0.0, 0.0, 1.0)) for x in s) if s else float("nan")
        status = self.rec.status[-1][1] if self.rec.status else None
        print("  ~state_source = /flight_manager: sim time reached %.1f s (lockstep: every state "
              "answered), controller status %s, %d lockstep timeouts (requirement 0); %d states "
              "recorded in [%.0f, 20) s, deviation from (0, 0, 1) max %.2f mm (< 20 mm)" %
              (self.rec.runs[0][-1][0], status, self.rec.timeouts, len(s), t_check, 1e3 * dev))
        self.assertEqual(status, "armed")
        self.assertEqual(self.rec.timeouts, 0)
        if s:
            self.assertLess(dev, 0.02)

    def check_bad_state(self):
        t_compare = float(rospy.get_param("~compare_until", 8.0))
        t_inject = float(rospy.get_param("~inject_at", 1.0))
        lead = float(rospy.get_param("~lead", 0.5))
        expect = rospy.get_param("~expect")  # regex of the controller's warning
        pub = rospy.Publisher(self.ns + "/odometry", Odometry, queue_size=10)
        self.wait_until(lambda: self.now() >= t_compare + 0.1, 60, "the first run")
        rosnode.kill_nodes(["/sim", self.ns + "/controller", self.ns + "/trajectory"])
        self.wait_until(lambda: len(self.rec.runs) >= 2, 60, "the respawned world")
        self.wait_until(lambda: self.rec.runs[1] and t_inject <= self.now() < t_compare, 60,
                        "t_inject")
        # One odometry with NaN position and one valid copy of the last state, stamped `lead`
        # ahead of the clock, from this node (not the simulator).
        stamp = rospy.Time.now() + rospy.Duration(lead)
        bad = Odometry()
        bad.header.stamp = stamp
        bad.header.frame_id = "world"
        bad.child_frame_id = self.ns.strip("/") + "/base_link"
        bad.pose.pose.position.x = float("nan")
        bad.pose.pose.orientation.w = 1.0
        copy = self.rec.last_odom
        copy.header.stamp = stamp
        pub.publish(bad)
        pub.publish(copy)
        t_sent = self.now()
        self.wait_until(lambda: self.rec.runs[1][-1][0] >= t_compare + 0.1, 60, "the second run")
        self.settle()
        a = {x[3][0]: x[3] for x in self.rec.runs[0] if x[0] <= t_compare}
        b = {x[3][0]: x[3] for x in self.rec.runs[1] if x[0] <= t_compare}
        common = sorted(set(a) & set(b))
        differ = [k for k in common if a[k] != b[k]]
        warned = self.rec.find(expect)
        traj = self.rec.find(r"trajectory: (future|foreign) state")
        first = ("first difference at t = %.3f s" % (1e-9 * differ[0])) if differ else ""
        print("  two odometry messages stamped %.3f s (%.3f s ahead of the clock) injected at "
              "%.3f s of the second run: %d of %d common states (of %d and %d recorded, "
              "of %d) bit-identical, %d differ (requirement 0) %s; "
              "controller: %r; trajectory: %r" %
              (stamp.to_sec(), lead, t_sent, len(common) - len(differ), len(common), len(a),
               len(b), int(t_compare / PERIOD), len(differ), first,
               warned[0][2] if warned else None, traj[0][2] if traj else None))
        # A Python recorder drops states under load (and connects late); any difference caused
        # by the injection would persist (the loop is chaotic at the noise level), so the states
        # after the injected stamp are what must match: at least 100 of them (0.2 s).
        after = [k for k in common if 1e-9 * k > stamp.to_sec()]
        print("  %d common states after the injected stamp (requirement >= 100)" % len(after))
        self.assertGreaterEqual(len(after), 100)
        self.assertEqual(len(differ), 0)
        self.assertTrue(warned, "the controller did not report the injected state")
        self.assertTrue(traj, "the trajectory did not report the injected state")


if __name__ == "__main__":
    rospy.init_node("hardening_test")
    rostest.rosrun(PKG, "hardening_" + rospy.get_param("~scenario", "x"), HardeningTest, sys.argv)
