#!/usr/bin/python3
"""The lockstep recorder loses nothing at full lockstep speed (see recorder_lossless.test).

Requirement: every state stamp t_0 ... t_N is in the bag exactly once (no loss, no duplicate,
no gap), and so is every answer (motor_speed/command, reference/nominal) to those states."""
import os
import sys
import time
import unittest

import rosbag
import rospy
import rostest
from std_msgs.msg import String, UInt64

PKG = "aerial_phri"


class RecorderLossless(unittest.TestCase):
    def test_every_stamp_once(self):
        ns = "/" + rospy.get_param("~ns", "hex").strip("/")
        stop_after = float(rospy.get_param("~stop_after"))
        period = float(rospy.get_param("~period"))
        done = []
        timeouts = [0]
        rospy.Subscriber(ns + "/recorder/done", String, lambda m: done.append(m.data))
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, lambda m: timeouts.__setitem__(0, m.data))
        wall0 = time.time()
        while not done and not rospy.is_shutdown() and time.time() - wall0 < 100.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.05)
        wall = time.time() - wall0
        self.assertTrue(done, "the recorder did not close its bag (recorder/done)")
        path = done[0]
        self.assertTrue(os.path.exists(path), path)
        stamps = {}
        with rosbag.Bag(path) as bag:
            for topic, msg, _ in bag.read_messages():
                stamps.setdefault(topic, []).append(msg.header.stamp.to_nsec())
        n = int(round(stop_after / period))
        expected = [k * int(round(period * 1e9)) for k in range(n + 1)]
        odom = stamps.get(ns + "/odometry", [])
        print("[recorder_lossless] %.1f s sim in %.1f s wall (%.1fx real time); %s; %d lockstep timeouts"
              % (stop_after, wall, stop_after / wall,
                 ", ".join("%s %d" % (t, len(v)) for t, v in sorted(stamps.items())), timeouts[0]))
        # Requirement: t_0 ... t_N each exactly once, in order.
        self.assertEqual(odom, expected, "state stamps missing, repeated or out of order in the bag")
        for topic in ("imu", "motor_speed/measured", "wrench/true"):
            got = sorted(stamps.get(ns + "/" + topic, []))
            self.assertEqual(got, expected, "%s: missing %s, extra %s" % (
                topic, sorted(set(expected) - set(got))[:5], sorted(set(got) - set(expected))[:5]))
        # Every state is answered before the simulator publishes the next one (which closed the bag).
        for topic in ("motor_speed/command", "reference/nominal"):
            got = stamps.get(ns + "/" + topic, [])
            self.assertEqual(sorted(set(got)), expected, topic + ": an answer is missing")
            self.assertEqual(len(got), len(expected), topic + ": an answer is repeated")
        self.assertEqual(timeouts[0], 0, "lockstep timeouts")


if __name__ == "__main__":
    rospy.init_node("recorder_lossless_test")
    rostest.rosrun(PKG, "recorder_lossless", RecorderLossless, sys.argv)
