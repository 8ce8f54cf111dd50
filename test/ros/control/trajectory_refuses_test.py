#!/usr/bin/python3
"""rostest: the trajectory node checks its timeline against the rotor envelope at start-up
(docs/timelines.md). Each case writes a timeline, sets parameters on this test's master and runs
the node binary: refusals must exit 1 naming the event or parameter; accepted timelines must be
running (stopped here with SIGINT) with the stretches left in ~envelope/stretches."""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from controller_refuses_test import find_binary  # noqa: E402

PKG = "aerial_phri"

LEAN = """name: lean
end_time: 30
events:
  - {t: 1.0, duration: 4.0, position: [0, 0, 1]}
  - {t: 10.0, duration: 5.0, rpy: [0.6, 0, 0], name: lean over}
"""
# 3 m in 2 s at level: peak 4.3 m/s^2 against ~2.45 m/s^2 of lateral envelope at hover.
DASH = """name: dash
end_time: 30
start: {position: [0, 0, 1], from_odometry: false}
events:
  - {t: 1.0, duration: 2.0, position: [3, 0, 1], name: dash}
"""


def urdf(vehicle):
    return os.path.join(rospkg.RosPack().get_path(PKG), "urdf", vehicle + ".urdf")


class TrajectoryRefuses(unittest.TestCase):
    def start(self, ns, timeline_text, params):
        f = tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False)
        f.write(timeline_text)
        f.close()
        base = {"timeline": f.name}
        base.update(params)
        rospy.set_param(ns + "/trajectory", base)
        return subprocess.Popen([find_binary("trajectory"), "__ns:=" + ns, "__name:=trajectory"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT)

    def run_to_exit(self, ns, timeline_text, params):
        p = self.start(ns, timeline_text, params)
        out = p.communicate(timeout=30)[0].decode(errors="replace")
        print("[%s] exit %d: %s" % (ns, p.returncode,
                                    [l for l in out.splitlines() if "refuses" in l]))
        return p.returncode, out

    def run_a_while(self, ns, timeline_text, params, key):
        """Starts the node, waits until it has set `key` (its check is done), stops it."""
        p = self.start(ns, timeline_text, params)
        wall0 = time.time()
        while not rospy.has_param(key) and p.poll() is None and time.time() - wall0 < 20 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.05)
        time.sleep(0.3)
        running = p.poll() is None
        p.send_signal(signal.SIGINT)
        out = p.communicate(timeout=20)[0].decode(errors="replace")
        return running, out

    def test_attitude_it_cannot_hold_is_refused_naming_the_event(self):
        code, out = self.run_to_exit("/lean", LEAN, {"urdf": urdf("hexarotor_tilted")})
        self.assertEqual(code, 1)
        self.assertIn("/lean/trajectory/timeline", out)
        self.assertIn("events[1] `lean over`", out)
        self.assertIn("cannot be held even at rest", out)

    def test_bad_share_is_named(self):
        code, out = self.run_to_exit("/bad_share", DASH, {"urdf": urdf("hexarotor_tilted"),
                                                          "envelope_share": 1.5})
        self.assertEqual(code, 1)
        self.assertIn("/bad_share/trajectory/envelope_share", out)

    def test_too_fast_segment_is_stretched_and_logged(self):
        key = "/dash/trajectory/envelope/stretches"
        running, out = self.run_a_while("/dash", DASH, {"urdf": urdf("hexarotor_tilted")}, key)
        lines = rospy.get_param(key, [])
        print("[dash] stretches: %s" % lines)
        self.assertTrue(running, out)
        self.assertIs(rospy.get_param("/dash/trajectory/envelope/checked"), True)
        self.assertEqual(len(lines), 1)
        self.assertIn("events[0] `dash`", lines[0])
        self.assertIn("duration 2.000 s ->", lines[0])
        self.assertIn("envelope stretch", out)

    def test_quadrotor_is_not_checked(self):
        # A quadrotor's law tilts to move and ignores the reference attitude: no refusal.
        key = "/quad/trajectory/envelope/checked"
        running, out = self.run_a_while("/quad", LEAN, {"urdf": urdf("crazyflie_x")}, key)
        self.assertTrue(running, out)
        self.assertIs(rospy.get_param(key), False)
        self.assertIn("not fully actuated", out)


if __name__ == "__main__":
    rospy.init_node("trajectory_refuses_test")
    rostest.rosrun(PKG, "trajectory_refuses", TrajectoryRefuses, sys.argv)
