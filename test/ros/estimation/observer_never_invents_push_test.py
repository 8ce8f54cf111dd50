#!/usr/bin/python3
"""rostest (observer_never_invents_push.test): "the observer never invents a push" (issue 16,
items 5-7) through the real wrench_observer in a lockstep flight of the tilted hexarotor (model
10 % light, default noise).

This script is the recorder participant: it answers every state on recorder/ack, and before it
does, relays the state's motor_speed/measured and odometry to a second observer (gap/...) and
waits for that observer's answer, so the second observer is in lockstep too. Over ~gap it relays
nothing: the second observer sees a 0.1 s input gap and restarts. The service calls are made
while the state they are timed at is held (before its answer), so they land between two known
states.

Checks (each printed beside its requirement):
 1. The gap observer answered identically to the flight's observer before the gap (same inputs,
    same parameters: the comparison is meaningful), and after the restart its tared force has no
    transient: every component of its running mean over ~mean_window stays below ~bound (0.05 N)
    over the 2 s after the gap; the difference to the flight's observer (which saw no gap) is
    printed. The old restart (residual zeroed, bias kept) stepped f_z by +2.845 N.
 2. `tare` while hovering steadily: accepted. `tare` 0.5 s into a 1.5 N push and 7 s into it:
    refused (success false) with a message naming the guard (a `tare/...` parameter); no tare
    happens then (wrench/bias: the automatic one and the accepted one only). After the release no
    phantom: |mean tared force| over ~release_check < ~bound.
 3. A 0.2 rad roll in 2 s (the timeline), held: every component of the tared force's running mean
    over ~mean_window stays below ~bound from the roll's start to ~roll_end (issue: 0.33 N with the
    body-frame residual). The running mean removes the per-sample white noise of the momentum
    residual (K m sigma_v = 0.021 N per axis, scored by the quiet-window tests of
    hexarotor_observer.test) and keeps a tilt error, which varies over the observer's 1.25 s time
    constant; the largest single sample is printed too.
 4. `tare/force` is accepted. No lockstep timeout."""
import math
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from aerial_phri.msg import Push, RotorSpeeds
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt64
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from estimation_test_util import vec6  # noqa: E402


def running_mean_peak(samples, t0, t1, window):
    """samples: sorted [(t, (fx, fy, fz))]; the largest |component| of the running mean over
    `window` s (trailing), for windows ending in [t0 + window, t1]; returns (peak, t, axis)."""
    sel = [(t, f) for t, f in samples if t0 <= t <= t1]
    best = (0.0, None, None)
    acc = [0.0, 0.0, 0.0]
    q = []
    for t, f in sel:
        q.append((t, f))
        for i in range(3):
            acc[i] += f[i]
        while q and q[0][0] <= t - window + 1e-9:
            for i in range(3):
                acc[i] -= q[0][1][i]
            q.pop(0)
        if t - t0 < window - 1e-9:
            continue
        for i in range(3):
            m = abs(acc[i] / len(q))
            if m > best[0]:
                best = (m, t, "xyz"[i])
    return best


class NeverInventsPush(unittest.TestCase):
    def setUp(self):
        p = lambda k: rospy.get_param("~" + k)  # noqa: E731
        self.ns = "/" + p("ns").strip("/")
        self.gap = p("gap")
        self.tare_steady = float(p("tare_steady"))
        self.push = p("push")
        self.tare_in_push = p("tare_in_push")
        self.release_check = p("release_check")
        self.roll = p("roll")
        self.roll_end = float(p("roll_end"))
        self.tare_force = float(p("tare_force"))
        self.bound = float(p("bound"))
        self.mean_window = float(p("mean_window"))
        self.gap_max, self.roll_max = float(p("gap_max")), float(p("roll_max"))
        self.release_max = float(p("release_max"))
        self.lock = threading.Lock()
        self.cv = threading.Condition(self.lock)
        self.rec = {k: {} for k in ("wrench/estimate", "wrench/estimate/untared", "gap/wrench/estimate",
                                     "gap/wrench/estimate/untared", "wrench/true")}
        self.bias = {}  # stamp_ns -> vec6 (wrench/bias, one per tare)
        self.calls = []  # (t, service, success, message)
        self.timeouts = 0
        self.last_stamp = 0.0
        self.actions = sorted([(self.tare_steady, "tare"), (self.tare_in_push[0], "tare"),
                               (self.tare_in_push[1], "tare"), (self.tare_force, "tare/force")])
        ns = self.ns
        self.gap_odom = rospy.Publisher(ns + "/gap/odometry", Odometry, queue_size=1000, tcp_nodelay=True)
        self.gap_rotors = rospy.Publisher(ns + "/gap/motor_speed/measured", RotorSpeeds, queue_size=1000,
                                          tcp_nodelay=True)
        self.ack = None  # created last: the simulator starts once it sees this publisher
        subs = []
        for t in self.rec:
            subs.append(rospy.Subscriber(ns + "/" + t, WrenchStamped, self.on_wrench, callback_args=t,
                                         queue_size=100000, buff_size=2 ** 24, tcp_nodelay=True))
        rospy.Subscriber(ns + "/wrench/bias", WrenchStamped, self.on_bias, queue_size=100)
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, self.on_timeouts, queue_size=10)
        # The gap observer must be connected both ways before the first state is relayed.
        deadline = time.time() + 60 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while time.time() < deadline and (self.gap_odom.get_num_connections() == 0 or
                                          self.gap_rotors.get_num_connections() == 0 or
                                          subs[2].get_num_connections() == 0):
            time.sleep(0.05)
        self.assertGreater(self.gap_odom.get_num_connections(), 0, "the gap observer did not subscribe")
        rospy.wait_for_service(ns + "/tare", timeout=60)
        self.srv = {"tare": rospy.ServiceProxy(ns + "/tare", Trigger),
                    "tare/force": rospy.ServiceProxy(ns + "/tare/force", Trigger)}
        self.send_push()
        rospy.Subscriber(ns + "/motor_speed/measured", RotorSpeeds, self.on_rotors, queue_size=100000,
                         buff_size=2 ** 24, tcp_nodelay=True)
        odom = rospy.Subscriber(ns + "/odometry", Odometry, self.on_odom, queue_size=100000,
                                buff_size=2 ** 24, tcp_nodelay=True)
        deadline = time.time() + 60 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while time.time() < deadline and odom.get_num_connections() == 0:
            time.sleep(0.05)
        time.sleep(0.3)
        self.ack = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=1000, tcp_nodelay=True)

    def send_push(self):
        pub = rospy.Publisher(self.ns + "/push", Push, queue_size=10)
        deadline = time.time() + 30 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.01)
        time.sleep(0.2)
        m = Push()
        m.header.stamp = rospy.Time.from_sec(self.push["t"])
        m.header.frame_id = self.ns.strip("/") + "/base_link"
        m.force.x, m.force.y, m.force.z = self.push["force"]
        m.duration = self.push["duration"]
        pub.publish(m)
        self.push_pub = pub

    def in_gap(self, t):
        return self.gap[0] < t < self.gap[1]

    def on_wrench(self, m, topic):
        with self.cv:
            self.rec[topic][m.header.stamp.to_nsec()] = vec6(m)
            self.cv.notify_all()

    def on_bias(self, m):
        with self.lock:
            self.bias[m.header.stamp.to_nsec()] = vec6(m)

    def on_timeouts(self, m):
        self.timeouts = m.data

    def on_rotors(self, m):
        if not self.in_gap(m.header.stamp.to_sec()):
            self.gap_rotors.publish(m)

    def on_odom(self, m):
        stamp = m.header.stamp
        t = stamp.to_sec()
        if not self.in_gap(t):
            self.gap_odom.publish(m)
            with self.cv:
                self.cv.wait_for(lambda: stamp.to_nsec() in self.rec["gap/wrench/estimate"], timeout=20.0)
        while self.actions and t >= self.actions[0][0]:
            _, name = self.actions.pop(0)
            r = self.srv[name]()
            self.calls.append((t, name, r.success, r.message))
            print("  [t = %.3f s] %s -> success %s: %s" % (t, name, r.success, r.message))
            sys.stdout.flush()
        with self.lock:
            self.last_stamp = max(self.last_stamp, t)
        a = PointStamped()
        a.header.stamp = stamp
        self.ack.publish(a)

    def series(self, topic, t0, t1):
        d = self.snap[topic]
        return [(k * 1e-9, d[k][:3]) for k in sorted(d) if t0 <= k * 1e-9 <= t1]

    def test_never_invents_push(self):
        wall0 = time.time()
        end = self.tare_force + 0.5
        while not rospy.is_shutdown() and self.last_stamp < end and time.time() < wall0 + 400 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.1)
        time.sleep(0.5)
        with self.lock:
            rec = {k: dict(v) for k, v in self.rec.items()}
            bias = dict(self.bias)
            timeouts = self.timeouts
        self.snap = rec  # the callbacks keep writing into self.rec
        print("\n%.1f s of sim time in %.1f s wall; %d states of wrench/estimate, %d of gap/wrench/estimate"
              % (self.last_stamp, time.time() - wall0, len(rec["wrench/estimate"]),
                 len(rec["gap/wrench/estimate"])))
        self.assertGreaterEqual(self.last_stamp, end, "the flight did not reach the end")
        failures, out = [], []

        def check(ok, what):
            out.append("  %s  %s" % ("ok  " if ok else "FAIL", what))
            if not ok:
                failures.append(what)

        tares = sorted(k * 1e-9 for k in bias)
        out.append("  tares (wrench/bias) at %s s" % ", ".join("%.3f" % x for x in tares))
        check(len(tares) >= 1 and tares[0] < self.gap[0],
              "automatic tare before the gap (%s s < %.1f s)" % ("%.3f" % tares[0] if tares else "none", self.gap[0]))

        # 1. The gap.
        main, gap = rec["wrench/estimate"], rec["gap/wrench/estimate"]
        before = [k for k in sorted(gap) if self.gap[0] - 1.0 <= k * 1e-9 <= self.gap[0] and k in main]
        same = max(max(abs(a - b) for a, b in zip(main[k], gap[k])) for k in before) if before else float("inf")
        check(len(before) > 400 and same < 1e-9,
              "before the gap the gap observer answers as the flight's observer: %d states, largest "
              "difference %.2e (requirement < 1e-9)" % (len(before), same))
        skipped = [k for k in main if self.gap[0] < k * 1e-9 < self.gap[1] and k not in gap]
        out.append("  gap: %d states not relayed (%.3f s)" % (len(skipped), 0.002 * len(skipped)))
        g0, g1 = self.gap[1], self.gap[1] + 2.0
        gs = self.series("gap/wrench/estimate", g0, g1)
        peak, pt, ax = running_mean_peak(gs, g0, g1, self.mean_window)
        single = max(math.sqrt(sum(x * x for x in f)) for _, f in gs)
        diff = max(math.sqrt(sum((a - b) ** 2 for a, b in zip(gap[k][:3], main[k][:3])))
                   for k in gap if g0 <= k * 1e-9 <= g1 and k in main)
        first = [gap[k][:3] for k in sorted(gap) if k * 1e-9 >= g0][0]
        ugap = rec["gap/wrench/estimate/untared"]
        ustep = [ugap[k][2] for k in sorted(ugap) if self.gap[0] - 0.01 <= k * 1e-9 <= g0 + 0.01]
        check(len(skipped) >= 45 and peak < self.gap_max,
              "after the 0.1 s gap: tared force running mean (%.1f s) peak %.4f N (f_%s at t = %.3f s; "
              "asserted < %.3f N, requirement < %.2f N; issue: +2.845 N); first answer after it (%.4f, %.4f, %.4f) N; "
              "largest single sample |f| %.4f N; largest |difference| to the observer without the gap "
              "%.4f N; untared f_z around the gap %.4f..%.4f N" %
              (self.mean_window, peak, ax, pt or 0, self.gap_max, self.bound, first[0], first[1], first[2], single, diff,
               min(ustep) if ustep else 0, max(ustep) if ustep else 0))

        # 2. tare guards.
        by_time = sorted(self.calls)
        steady = [c for c in by_time if c[1] == "tare" and c[0] < self.push["t"]]
        inpush = [c for c in by_time if c[1] == "tare" and self.push["t"] <= c[0] < self.push["t"] + self.push["duration"]]
        forced = [c for c in by_time if c[1] == "tare/force"]
        check(len(steady) == 1 and steady[0][2],
              "`tare` while hovering at t = %.2f s: accepted (%s)" % (steady[0][0], steady[0][3]) if steady else
              "`tare` while hovering: not called")
        for c in inpush:
            check(not c[2] and "refused" in c[3] and "tare/" in c[3],
                  "`tare` %.1f s into the 1.5 N push: success %s, \"%s\" (requirement: refused, the guard named)"
                  % (c[0] - self.push["t"], c[2], c[3]))
        check(len(inpush) == 2, "`tare` called twice during the push (%d)" % len(inpush))
        push_end = self.push["t"] + self.push["duration"]
        during = [t for t in tares if self.push["t"] <= t <= push_end + 1.5]
        check(not during, "no tare completed during the push or just after it (%s)" % during)
        rs = self.series("wrench/estimate", self.release_check[0], self.release_check[1])
        mean = [sum(f[i] for _, f in rs) / max(len(rs), 1) for i in range(3)]
        check(len(rs) > 400 and math.sqrt(sum(x * x for x in mean)) < self.release_max,
              "after the release, over [%.1f, %.1f] s: mean tared force (%.4f, %.4f, %.4f) N, |.| %.4f N "
              "(asserted < %.3f N, requirement < %.2f N: no phantom; a tare taken during the push leaves "
              "-1.5 N)" % (self.release_check[0], self.release_check[1], mean[0], mean[1], mean[2],
                           math.sqrt(sum(x * x for x in mean)), self.release_max, self.bound))

        # 3. roll.
        r0, r1 = self.roll[0], self.roll_end
        rs = self.series("wrench/estimate", r0, r1)
        peak, pt, ax = running_mean_peak(rs, r0, r1, self.mean_window)
        single = max(math.sqrt(sum(x * x for x in f)) for _, f in rs)
        quiet = self.series("wrench/estimate", r0 - 1.0, r0)
        qpeak, _, _ = running_mean_peak(quiet, r0 - 1.0, r0, self.mean_window)
        check(len(rs) > 0.9 * 500 * (r1 - r0) and peak < self.roll_max,
              "0.2 rad roll in 2 s from t = %.1f s, held to %.1f s: tared force running mean (%.1f s) peak "
              "%.4f N (f_%s at t = %.3f s; asserted < %.3f N, requirement < %.2f N; issue: 0.33 N); the 1 s "
              "before the roll (the push's tail): %.4f N; largest single sample |f| %.4f N" %
              (r0, r1, self.mean_window, peak, ax, pt or 0, self.roll_max, self.bound, qpeak, single))

        # 4. tare/force, timeouts.
        check(len(forced) == 1 and forced[0][2], "`tare/force` accepted (%s)" % (forced[0][3] if forced else "not called"))
        check(timeouts == 0, "lockstep timeouts: %d (requirement 0)" % timeouts)
        print("\n".join(out))
        sys.stdout.flush()
        self.assertEqual(failures, [])


if __name__ == "__main__":
    rospy.init_node("observer_never_invents_push_test")
    rostest.rosrun("aerial_phri", "observer_never_invents_push", NeverInventsPush, sys.argv)
