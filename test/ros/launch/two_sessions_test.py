#!/usr/bin/python3
"""Two sessions on one master (docs/launch_files.md "Sessions"): this rostest's launch runs
`interaction.launch ns:=hexA` with its defaults (paced lockstep at real-time factor 1); the test
starts a second, separate `roslaunch interaction.launch ns:=hexB` on the same master with
ROS_NAMESPACE=lab (so the second session is /lab/hexB: ROS_NAMESPACE is honoured too). Each is a
session of its own (session:=own, the default when ns is given): its own simulator (a world of its
own), its own sim time on <session>/clock, its own /sim statistics under <session>/sim/.

Requirements (issue "the researcher's bench": "two interaction.launch ns:=hexA / ns:=hexB on one
master both fly"): both vehicles take off and hover at the timeline's (0, 0, 1) m, scored by the
mean position error over [HOVER_FROM, HOVER_TO] s of each session's sim time (ASSERT: the measured
figure plus a margin); the global /clock has no publisher (nobody's sim time is mixed into the
other's); each session's lockstep timeout counter is 0; the node names of the two do not clash
(both managers and both simulators are up to the end). And the two runs are the same run: both
worlds start alike with the same noise seed and lockstep is deterministic, so their odometry at
equal stamps is identical (0 m apart) unless one session's clock or messages reach the other."""
import math
import os
import signal
import subprocess
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt64

HOVER_FROM, HOVER_TO = 10.0, 20.0
TARGET = (0.0, 0.0, 1.0)
# Asserted: the measured mean hover error (this commit, lockstep, default noise) plus a margin.
ASSERT_HOVER_ERROR = 0.001  # m; measured 0.03 mm (mean position vs the target) in both sessions
ASSERT_HOVER_MAX = 0.008  # m; measured 4.18 mm (largest distance from the target, sensor noise and all)
SESSIONS = {"hexA": "/hexA", "hexB": "/lab/hexB"}


class Session(object):
    def __init__(self, full):
        self.full = full
        self.lock = threading.Lock()
        self.odom = {}
        self.timeouts = None
        rospy.Subscriber(full + "/odometry", Odometry, self.on_odom, queue_size=100000, buff_size=2 ** 24)
        rospy.Subscriber(full + "/sim/lockstep_timeouts", UInt64, self.on_timeouts, queue_size=10)

    def on_odom(self, m):
        p = m.pose.pose.position
        with self.lock:
            self.odom[m.header.stamp.to_sec()] = (p.x, p.y, p.z)

    def on_timeouts(self, m):
        self.timeouts = m.data

    def now(self):
        with self.lock:
            return max(self.odom) if self.odom else 0.0


def launch_path(name):
    pkg = subprocess.check_output(["rospack", "find", "aerial_phri"], universal_newlines=True).strip()
    return os.path.join(pkg, "launch", name)


class TwoSessionsTest(unittest.TestCase):
    def test_two_sessions(self):
        env = dict(os.environ, ROS_NAMESPACE="lab")
        cmd = ["roslaunch", launch_path("interaction.launch"), "ns:=hexB"]
        print("second session: ROS_NAMESPACE=lab " + " ".join(cmd))
        log = open(os.path.join(os.environ.get("ROS_HOME", "/tmp"), "two_sessions_hexB.log"), "w")
        second = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            self.check(second)
        finally:
            try:
                os.killpg(second.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
            try:
                second.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(second.pid, signal.SIGKILL)

    def check(self, second):
        sessions = {k: Session(v) for k, v in SESSIONS.items()}
        deadline = time.time() + 400.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while time.time() < deadline and min(s.now() for s in sessions.values()) < HOVER_TO:
            self.assertIsNone(second.poll(), "the second roslaunch ended (exit %s)" % second.poll())
            time.sleep(0.2)
        for k, s in sessions.items():
            self.assertGreaterEqual(s.now(), HOVER_TO, "%s did not reach %.0f s of its sim time (at %.2f s)" %
                                    (s.full, HOVER_TO, s.now()))
        master = rosgraph.Master("/two_sessions_test")
        pubs, _, _ = master.getSystemState()
        pubs = dict(pubs)
        nodes = set(n for _, ns in master.getSystemState()[0] for n in ns)
        print("\n=== two sessions on one master ===")
        print("  /clock publishers: %s (requirement: none; each session has its own)" % pubs.get("/clock", []))
        self.assertNotIn("/clock", pubs)
        for k, s in sessions.items():
            clock_pubs = pubs.get(s.full + "/clock", [])
            print("  %s/clock publishers: %s" % (s.full, clock_pubs))
            self.assertEqual(clock_pubs, [s.full + "_flight_manager"])
            sim = s.full + "_sim"
            self.assertIn(sim, nodes, "the simulator node %s is not up" % sim)
            with s.lock:
                win = [p for t, p in s.odom.items() if HOVER_FROM <= t <= HOVER_TO]
            self.assertGreater(len(win), 1000, "%s: too few odometry samples in the hover window" % s.full)
            mean = [sum(p[i] for p in win) / len(win) for i in range(3)]
            err = math.dist(mean, TARGET)
            worst = max(math.dist(p, TARGET) for p in win)
            print("  %s: hover over [%.0f, %.0f] s (%d states): mean position [%.4f, %.4f, %.4f] m, error %.2f mm "
                  "(ASSERT < %.0f mm), max %.2f mm; lockstep timeouts %s (requirement 0)" %
                  (s.full, HOVER_FROM, HOVER_TO, len(win), mean[0], mean[1], mean[2], 1000 * err,
                   1000 * ASSERT_HOVER_ERROR, 1000 * worst, s.timeouts))
            self.assertLess(err, ASSERT_HOVER_ERROR)
            self.assertLess(worst, ASSERT_HOVER_MAX)
            self.assertEqual(s.timeouts, 0)
        a, b = sessions["hexA"], sessions["hexB"]
        with a.lock, b.lock:
            common = [t for t in a.odom if t in b.odom and t <= HOVER_TO]
            apart = max(math.dist(a.odom[t], b.odom[t]) for t in common) if common else float("nan")
        print("  the two runs at %d equal stamps up to %.0f s: %.3g m apart at most (requirement: 0, the same run)" %
              (len(common), HOVER_TO, apart))
        self.assertGreater(len(common), 5000)
        self.assertEqual(apart, 0.0)


if __name__ == "__main__":
    rospy.init_node("two_sessions_test")
    rostest.rosrun("aerial_phri", "two_sessions_test", TwoSessionsTest)
