#!/usr/bin/python3
"""Two identical haptic runs give the same run (issue 16 item 8: "two identical haptic.launch runs
(lockstep) diverge at 5.002 s (when the hand grabs), 15-25 um within 0.1 s"; the simulator applied
hand/pose on arrival, while the hand's lockstep answer was a separate hand/ack).

The test flies haptic_flight.launch (haptic.launch: hexarotor, wall, the scripted hand grabs at
5 s, rendering from 6 s, the hand pushes 2.5 cm behind the wall from 6 to 8 s) twice against this
rostest's master and compares the lockstep recorder's bags: every odometry t_0 ... t_N once and byte
for byte the same in both runs, and so every hand/wrench, hand/pose, rotor command and
haptic/wrench_desired. It also checks that no lockstep timeout fired and that the scenario does
something (the hand feels the wall: |hand/wrench| > 1 N at the end)."""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
import yaml
from std_msgs.msg import String

PKG = "aerial_phri"
NS = "/hex"
TOPICS = ["odometry", "hand/wrench", "hand/pose", "motor_speed/command", "haptic/wrench_desired"]


def fly(run, tmp, stop_after):
    bag = os.path.join(tmp, "haptic_%d.bag" % run)
    stats = os.path.join(tmp, "stats_%d.yaml" % run)
    log = open(os.path.join(tmp, "launch_%d.log" % run), "w")
    done = []
    sub = rospy.Subscriber(NS + "/recorder/done", String, lambda m: done.append(m.data))
    wall0 = time.time()
    launch = subprocess.Popen(["roslaunch", PKG, "haptic_flight.launch", "bag:=" + bag, "stats_file:=" + stats,
                               "stop_after:=%g" % stop_after], stdout=log, stderr=subprocess.STDOUT,
                              preexec_fn=os.setsid)
    try:
        while (bag not in done or not os.path.exists(stats)) and time.time() - wall0 < 130.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")) and \
                launch.poll() is None and not rospy.is_shutdown():
            time.sleep(0.05)
        wall = time.time() - wall0
    finally:
        if launch.poll() is None:
            os.killpg(os.getpgid(launch.pid), signal.SIGINT)
            try:
                launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(os.getpgid(launch.pid), signal.SIGKILL)
                launch.wait()
        sub.unregister()
        log.close()
    if bag not in done or not os.path.exists(stats):
        with open(log.name) as f:
            tail = f.read()[-3000:]
        raise AssertionError("run %d: no complete run (recorder/done %s, stats %s); launch log:\n%s"
                             % (run, done, os.path.exists(stats), tail))
    with open(stats) as f:
        return bag, yaml.safe_load(f), wall


def read_bag(path):
    """{topic: [serialized bytes]} in recording order (per topic: the publisher's order)."""
    out = {}
    with rosbag.Bag(path) as b:
        for topic, raw, _ in b.read_messages(raw=True):
            out.setdefault(topic, []).append(raw[1])
    return out


def odometry(path):
    st, p = [], []
    with rosbag.Bag(path) as b:
        for _, m, _ in b.read_messages(topics=[NS + "/odometry"]):
            st.append(m.header.stamp.to_nsec())
            q = m.pose.pose.position
            p.append((q.x, q.y, q.z))
    return st, p


def last_hand_force(path):
    f = None
    with rosbag.Bag(path) as b:
        for _, m, _ in b.read_messages(topics=[NS + "/hand/wrench"]):
            f = m.wrench.force
    return (f.x * f.x + f.y * f.y + f.z * f.z) ** 0.5 if f else 0.0


class HapticIdentical(unittest.TestCase):
    def test_two_runs_bit_identical(self):
        stop_after = float(rospy.get_param("~stop_after"))
        period = float(rospy.get_param("~period"))
        with tempfile.TemporaryDirectory() as tmp:
            runs = [fly(k, tmp, stop_after) for k in (0, 1)]
            for k, (bag, st, wall) in enumerate(runs):
                print("[haptic_identical] run %d: %.0f s sim in %.1f s wall incl. start-up, %d timeouts, dropped %s"
                      % (k, stop_after, wall, st["lockstep_timeouts"], st["dropped_participants"]), flush=True)
                self.assertEqual(st["lockstep_timeouts"], 0, "run %d: lockstep timeouts fired" % k)
                self.assertEqual(st["dropped_participants"], [], "run %d: a participant was dropped" % k)
            n = int(round(stop_after / period))
            expected = [k * int(round(period * 1e9)) for k in range(n + 1)]
            st_a, p_a = odometry(runs[0][0])
            st_b, p_b = odometry(runs[1][0])
            self.assertEqual(st_a, expected, "run 0: odometry stamps missing or repeated")
            self.assertEqual(st_b, expected, "run 1: odometry stamps missing or repeated")
            f_end = last_hand_force(runs[0][0])
            print("[haptic_identical] the hand feels %.3f N at %.1f s (the wall; requirement > 1 N: the scenario "
                  "is exercised)" % (f_end, stop_after))
            self.assertGreater(f_end, 1.0)
            a, b = read_bag(runs[0][0]), read_bag(runs[1][0])
            for t in TOPICS:
                ta, tb = a.get(NS + "/" + t, []), b.get(NS + "/" + t, [])
                self.assertGreater(len(ta), 100, t + ": not recorded")
                first = next((k for k, (u, v) in enumerate(zip(ta, tb)) if u != v), None)
                if first is not None and t == "odometry":
                    d = max(abs(x - y) for x, y in zip(p_a[first + 5], p_b[first + 5])) if first + 5 < len(p_a) else 0
                    self.fail("odometry differs first at t = %.3f s (%.1f um 10 ms later)" % (first * period, 1e6 * d))
                self.assertIsNone(first, "%s differs first at message %s" % (t, first))
                if t == "hand/pose":
                    # The scripted hand is another process: the recorder may close its bag (at the
                    # first state after stop_after) before the last pose or two reach it; the
                    # simulator had them (they are its answers). Every one recorded is identical.
                    self.assertLessEqual(abs(len(ta) - len(tb)), 2, t + ": lengths differ by more than 2")
                    self.assertGreaterEqual(min(len(ta), len(tb)), n - 2, t + ": poses missing")
                else:
                    self.assertEqual(len(ta), len(tb), t + ": a different number of messages")
            print("[haptic_identical] bit-identical in both runs (requirement): %s" %
                  ", ".join("%s %d" % (t, len(a[NS + "/" + t])) for t in TOPICS))


if __name__ == "__main__":
    rospy.init_node("haptic_identical_test")
    rostest.rosrun(PKG, "haptic_identical", HapticIdentical, sys.argv)
