#!/usr/bin/python3
"""A plain ros::Subscriber in the simulator's nodelet manager gets every message (issue 20).

Before, while the simulator ran inline, the direct hand-over of the lockstep topics skipped roscpp
when no other process subscribed, so a nodelet of the manager that subscribed with a plain
ros::Subscriber got nothing (and everything once `rostopic echo` attached). Now a hand-over counts
roscpp's in-process callbacks of the topic against this process's LockstepSubscribers and keeps the
hand-over off (one named warning) for a topic with a foreign one.

The test flies plain_subscriber.launch (executor inline, lockstep) with the plain_subscriber_probe
nodelet in the manager and asserts, from the probe's counts, that it got every state t_0 .. t_N of
`odometry` (the simulator's) and every answer t_0 .. t_N on `motor_speed/command` (the controller's,
an inline participant), once each, in order, and every `imu` from the period it subscribed in (a
plain subscriber that appears after the claim); that the simulator ran inline with no lockstep
timeout; and that the warning named each of those topics."""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
import yaml
from rosgraph_msgs.msg import Log
from std_msgs.msg import String

PKG = "aerial_phri"
NS = "/hex"
WARNING = "direct hand-over off for this topic"


class PlainSubscriber(unittest.TestCase):
    def test_plain_subscriber_gets_every_message(self):
        stop_after = float(rospy.get_param("~stop_after"))
        period = float(rospy.get_param("~period"))
        period_ns = int(round(period * 1e9))
        n = int(round(stop_after / period))
        warnings = []
        rosout = rospy.Subscriber("/rosout", Log, lambda m: warnings.append(m.msg) if WARNING in m.msg else None,
                                  queue_size=1000)
        result = []
        sub = rospy.Subscriber(NS + "/probe/result", String, lambda m: result.append(m.data))
        with tempfile.TemporaryDirectory() as tmp:
            stats_path = os.path.join(tmp, "stats.yaml")
            log = open(os.path.join(tmp, "launch.log"), "w")
            launch = subprocess.Popen(["roslaunch", PKG, "plain_subscriber.launch", "stats_file:=" + stats_path,
                                       "stop_after:=%g" % stop_after],
                                      stdout=log, stderr=subprocess.STDOUT, preexec_fn=os.setsid)
            wall0 = time.time()
            try:
                while (not result or not os.path.exists(stats_path)) and time.time() - wall0 < 90.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")) and \
                        launch.poll() is None and not rospy.is_shutdown():
                    time.sleep(0.05)
                time.sleep(0.5)  # the last /rosout lines
            finally:
                if launch.poll() is None:
                    os.killpg(os.getpgid(launch.pid), signal.SIGINT)
                    try:
                        launch.wait(timeout=20)
                    except subprocess.TimeoutExpired:
                        os.killpg(os.getpgid(launch.pid), signal.SIGKILL)
                        launch.wait()
                sub.unregister()
                rosout.unregister()
                log.close()
            with open(log.name) as f:
                tail = f.read()[-3000:]
            self.assertTrue(result and os.path.exists(stats_path),
                            "no complete run (probe/result %s, stats %s); launch log:\n%s"
                            % (bool(result), os.path.exists(stats_path), tail))
            with open(stats_path) as f:
                stats = yaml.safe_load(f)
        seen = yaml.safe_load(result[0])
        print("[plain_subscriber] probe saw: %s" % seen, flush=True)
        print("[plain_subscriber] simulator: executor %s, %s participants inline, %d timeouts, %.1fx real time"
              % (stats["executor"], stats.get("inline_participants"), stats["lockstep_timeouts"],
                 stats["realtime_factor"]), flush=True)
        self.assertEqual(stats["executor"], "inline", "the simulator did not run inline: nothing is tested")
        self.assertGreaterEqual(stats["inline_participants"], 2, "controller and trajectory not inline")
        self.assertEqual(stats["lockstep_timeouts"], 0, "lockstep timeouts fired (the probe answered late or never)")
        self.assertEqual(stats["dropped_participants"], [], "a participant was dropped")
        # Requirement: every message, once, in order: t_0 .. t_N (N = stop_after / period).
        for topic in ("odometry", "command"):
            s = seen[topic]
            print("[plain_subscriber] %s: %d of %d states (requirement: all), first %.3f s, last %.3f s, %d gaps, "
                  "%d repeated" % (topic, s["count"], n + 1, s["first_ns"] * 1e-9, s["last_ns"] * 1e-9, s["gaps"],
                                   s["repeats_or_out_of_order"]), flush=True)
            self.assertEqual(s["count"], n + 1, "%s: the plain subscriber did not get every message" % topic)
            self.assertEqual((s["first_ns"], s["last_ns"]), (0, n * period_ns), topic + ": not t_0 .. t_N")
            self.assertEqual((s["gaps"], s["repeats_or_out_of_order"]), (0, 0), topic + ": gaps or repeats")
        # A plain subscriber that appears mid-run (after the claim) gets every message from then on.
        late, t_sub = seen["late"], seen["late_subscribed_ns"]
        print("[plain_subscriber] %s subscribed at t = %.3f s: %d messages from %.3f s to %.3f s, %d gaps"
              % (seen["late_topic"], t_sub * 1e-9, late["count"], late["first_ns"] * 1e-9, late["last_ns"] * 1e-9,
                 late["gaps"]), flush=True)
        self.assertGreater(t_sub, 0, "the probe never subscribed late")
        # Subscribed inside the callback of the state t_sub: that state's imu may already be out.
        self.assertLessEqual(late["first_ns"], t_sub + period_ns, "the late subscriber missed its first messages")
        self.assertEqual(late["last_ns"], n * period_ns)
        self.assertEqual(late["count"], (late["last_ns"] - late["first_ns"]) // period_ns + 1)
        self.assertEqual((late["gaps"], late["repeats_or_out_of_order"]), (0, 0))
        # Never silently: each topic it took off the hand-over is named once.
        print("[plain_subscriber] warnings: %s" % warnings, flush=True)
        for topic in ("odometry", "motor_speed/command", seen["late_topic"]):
            named = [w for w in warnings if "lockstep topic %s/%s:" % (NS, topic) in w]
            self.assertEqual(len(named), 1, "expected one named warning for %s/%s, got %s" % (NS, topic, named))


if __name__ == "__main__":
    rospy.init_node("plain_subscriber_test")
    rostest.rosrun(PKG, "plain_subscriber", PlainSubscriber, sys.argv)
