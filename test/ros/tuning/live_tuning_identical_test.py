#!/usr/bin/python3
"""Live changes keep a lockstep run deterministic (docs/live_tuning.md).

The test flies tuning_flight.launch twice against this rostest's master. In each run a 1.5 N
world-x push acts from 13 s (latched before the simulator starts, so it acts at its stamp), and
this node, the flight's `recorder` lockstep participant, changes the admittance's K_x from 30 to
20 N/m for t >= 16.001 s and to 45 N/m for t >= 20 s: each request is sent while the simulator
waits for this node's answer to the last state before that time, with apply_at set, so the
admittance applies it at its answer to the first state stamped at or after it (16.002 s, 20.000 s)
in every run. Requirement: odometry, motor commands, both references and the wrench estimate
recorded up to 24 s are byte for byte the same in both runs; the log of each run says the
changes applied at 16.002 s and 20.000 s; and the changes do something (the shaped offset
moves from F/30 towards F/20, then F/45)."""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
from aerial_phri.msg import Push

from tuning_util import LockstepTuner

PKG = "aerial_phri"
NS = "/hex"
T_END = 24.0
CHANGES = [(16.001, {"K_x": 20.0}), (20.0, {"K_x": 45.0})]
TOPICS = ["odometry", "motor_speed/command", "reference/nominal", "reference", "wrench/estimate"]


def fly(tmp, run):
    log_path = os.path.join(tmp, "launch_%d.log" % run)
    log = open(log_path, "w")
    tuner = LockstepTuner(NS, raw_topics=TOPICS, stop_at=T_END)
    for t, changes in CHANGES:
        tuner.at(t, "admittance", changes)
    wall0 = time.time()
    launch = subprocess.Popen(["roslaunch", PKG, "tuning_flight.launch"], stdout=log, stderr=subprocess.STDOUT,
                              preexec_fn=os.setsid)
    try:
        while tuner.last_stamp < T_END - 0.01 and time.time() - wall0 < 250.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")) and launch.poll() is None \
                and not rospy.is_shutdown():
            time.sleep(0.05)
        time.sleep(1.0)  # the answers to the last recorded states arrive
    finally:
        if launch.poll() is None:
            os.killpg(os.getpgid(launch.pid), signal.SIGINT)
            try:
                launch.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(os.getpgid(launch.pid), signal.SIGKILL)
                launch.wait()
        log.close()
        tuner.close()
    with open(log_path) as f:
        text = f.read()
    if tuner.last_stamp < T_END - 0.01:
        raise AssertionError("run %d reached only t = %.3f s; launch log:\n%s" % (run, tuner.last_stamp, text[-3000:]))
    applied = re.findall(r"admittance /hex: live change applied at t = ([0-9.]+) s: ([^\x1b\n]*)", text)
    return tuner, applied, time.time() - wall0


class LiveTuningIdentical(unittest.TestCase):
    def test_same_run_twice(self):
        push_pub = rospy.Publisher(NS + "/push", Push, queue_size=1, latch=True)
        p = Push()
        p.header.stamp = rospy.Time.from_sec(13.0)
        p.header.frame_id = "world"
        p.force.x = 1.5
        p.duration = 30.0
        push_pub.publish(p)
        with tempfile.TemporaryDirectory() as tmp:
            runs = []
            for run in (1, 2):
                tuner, applied, wall = fly(tmp, run)
                runs.append((tuner, applied))
                print("[live_tuning_identical] run %d: %.1f s sim in %.1f s wall; replies %s; applied %s" %
                      (run, T_END, wall, [(T, r["K_x"]) for T, _s, _c, r in tuner.replies], applied), flush=True)
                self.assertEqual([r["K_x"] for _T, _s, _c, r in tuner.replies], [20.0, 45.0])
                self.assertEqual([a[0] for a in applied], ["16.002", "20.000"],
                                 "run %d: the changes did not apply at the first period boundary at or after "
                                 "16.001 s and 20 s" % run)
            a, b = runs[0][0], runs[1][0]
            s15, _ = a.offset_x(15.5, 16.0)
            s20, _ = a.offset_x(19.5, 20.0)
            s24, _ = a.offset_x(23.5, 23.9)
            print("[live_tuning_identical] shaped offset: %.2f mm at 15.5-16 s (K_x 30, rising towards F/K %.1f mm), %.2f mm at "
                  "19.5-20 s (K_x 20: F/K %.1f mm), %.2f mm at 23.5-23.9 s (K_x 45: F/K %.1f mm)" %
                  (1e3 * s15, 1e3 * 1.5 / 30, 1e3 * s20, 1e3 * 1.5 / 20, 1e3 * s24, 1e3 * 1.5 / 45))
            self.assertGreater(s20, s15 + 0.01, "K_x 20 did not increase the offset")
            self.assertLess(s24, s20 - 0.01, "K_x 45 did not decrease the offset")
            # Requirement: the same loop, byte for byte, every recorded message up to T_END.
            last = int(round((T_END - 0.1) * 1e9))
            for t in TOPICS:
                ma = [m for s, m in sorted(a.raw[t], key=lambda x: x[0]) if s <= last]
                mb = [m for s, m in sorted(b.raw[t], key=lambda x: x[0]) if s <= last]
                self.assertGreater(len(ma), int(0.9 * (T_END - 0.1) / 0.002), t + ": not recorded")
                self.assertEqual(len(ma), len(mb), t + ": a different number of messages")
                first = next((k for k, (u, v) in enumerate(zip(ma, mb)) if u != v), None)
                self.assertIsNone(first, "%s differs first at message %s" % (t, first))
                print("[live_tuning_identical] %s: %d messages identical in both runs" % (t, len(ma)), flush=True)


if __name__ == "__main__":
    rospy.init_node("live_tuning_identical_test")
    rostest.rosrun(PKG, "live_tuning_identical", LiveTuningIdentical, sys.argv)
