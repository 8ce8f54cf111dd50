#!/usr/bin/python3
"""Live tuning of the admittance and the observer with dynamic_reconfigure (docs/live_tuning.md),
in the lockstep interaction flight (live_tuning_admittance.test).

Valid change: a 1.5 N world-x push from 13 s holds the shaped offset (reference - nominal) at
F/K = 50 mm with K_x = 30 N/m; `rosrun dynamic_reconfigure dynparam set /hex/admittance K_x 20`
(the README's command, exit code 0) moves it to F/K = 75 mm. Requirement: each steady offset
within 5 % of F/K (the admittance integrates the observer's estimate of the push, not the push).
Refused changes: K_x = -5, M_x = 0 (mass > 0) and force_deadband = 60 (>= max_force) are refused,
the reply reports the old value (K_x 20), a warning names the parameter and the number, and the
offset stays at 75 mm; the observer refuses momentum_gain_fx = 2000 ((0, 1000] rad/s) and
reports the old 0.8; the controller (super_twisting) refuses position_lambda_x = -1 (reports the
YAML's 6) and accepts reference_max_speed = 4 m/s."""
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from aerial_phri.msg import Push
from dynamic_reconfigure.srv import Reconfigure
from rosgraph_msgs.msg import Log

from tuning_util import LockstepTuner, config_msg, reply_values

F = 1.5  # N, world x
# s: the push holds until the test is over. The README's `dynparam set` runs while the lockstep
# flight goes on, so how much sim time passes before the next window depends on the machine:
# under load it took 28 s (set at t = 48.15 s), and a 40 s push ended inside the window after it.
PUSH_DURATION = 1000.0


def wait_sim(tuner, t, wall_limit=300.0):
    deadline = time.time() + wall_limit
    while not rospy.is_shutdown() and tuner.last_stamp < t and time.time() < deadline:
        time.sleep(0.01)
    return tuner.last_stamp >= t


class LiveTuningAdmittance(unittest.TestCase):
    def test_live_tuning(self):
        ns = "/" + rospy.get_param("~ns", "hex").strip("/")
        warnings = []
        rospy.Subscriber("/rosout", Log, lambda m: warnings.append(m.msg) if m.level >= Log.WARN else None,
                         queue_size=1000)
        tuner = LockstepTuner(ns)
        push_pub = rospy.Publisher(ns + "/push", Push, queue_size=1, latch=True)
        p = Push()
        p.header.stamp = rospy.Time.from_sec(13.0)
        p.header.frame_id = "world"
        p.force.x = F
        p.duration = PUSH_DURATION
        push_pub.publish(p)

        self.assertTrue(wait_sim(tuner, 20.0), "the flight did not reach 20 s")
        before, before_v = tuner.offset_x(18.0, 20.0)
        # The README's command, as a person types it (the sim runs on meanwhile). dynparam starts
        # with `#!/usr/bin/env python3`: put Debian's python3 (with the ROS modules) first, as on
        # a plain Debian 12 (a PATH may list another python3 before it).
        env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
        out = subprocess.run(["rosrun", "dynamic_reconfigure", "dynparam", "set", ns + "/admittance", "K_x", "20"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60, universal_newlines=True,
                             env=env)
        t_set = tuner.last_stamp
        self.assertEqual(out.returncode, 0, "dynparam set failed: " + out.stdout)
        self.assertTrue(wait_sim(tuner, t_set + 8.0))
        after, after_v = tuner.offset_x(t_set + 6.0, t_set + 8.0)

        srv = rospy.ServiceProxy(ns + "/admittance/set_parameters", Reconfigure)
        refused = {}
        for name, value in (("K_x", -5.0), ("M_x", 0.0), ("force_deadband", 60.0)):
            refused[name] = reply_values(srv(config_msg({name: value})))
        t_bad = tuner.last_stamp
        obs = reply_values(rospy.ServiceProxy(ns + "/observer/set_parameters", Reconfigure)(
            config_msg({"momentum_gain_fx": 2000.0})))
        ctrl_srv = rospy.ServiceProxy(ns + "/controller/set_parameters", Reconfigure)
        ctrl_bad = reply_values(ctrl_srv(config_msg({"position_lambda_x": -1.0})))
        ctrl_ok = reply_values(ctrl_srv(config_msg({"reference_max_speed": 4.0})))
        self.assertTrue(wait_sim(tuner, t_bad + 4.0))
        self.assertLess(t_bad + 4.0, 13.0 + PUSH_DURATION, "the flight outran the push: no steady offset to measure")
        kept, kept_v = tuner.offset_x(t_bad + 2.0, t_bad + 4.0)
        time.sleep(0.5)  # the last warnings reach /rosout

        print("\n[live_tuning] push %.1f N x: shaped offset %.2f mm with K_x 30 (F/K = %.2f mm, requirement "
              "within 5 %%), vehicle %.2f mm" % (F, 1e3 * before, 1e3 * F / 30, 1e3 * before_v))
        print("[live_tuning] `dynparam set %s/admittance K_x 20` at t = %.2f s (exit %d): shaped offset %.2f mm "
              "(F/K = %.2f mm, requirement within 5 %%), vehicle %.2f mm" %
              (ns, t_set, out.returncode, 1e3 * after, 1e3 * F / 20, 1e3 * after_v))
        print("[live_tuning] refused at t = %.2f s: K_x -5 -> reply K_x %g; M_x 0 -> reply M_x %g; force_deadband 60 -> "
              "reply %g; observer momentum_gain_fx 2000 -> reply %g; offset after %.2f mm (requirement: still %.2f "
              "mm within 5 %%)" % (t_bad, refused["K_x"]["K_x"], refused["M_x"]["M_x"],
                                   refused["force_deadband"]["force_deadband"], obs["momentum_gain_fx"],
                                   1e3 * kept, 1e3 * F / 20))
        print("[live_tuning] controller (super_twisting): position_lambda_x -1 -> reply %g (YAML 6); "
              "reference_max_speed 4 -> reply %g" % (ctrl_bad["position_lambda_x"], ctrl_ok["reference_max_speed"]))
        named = [w for w in warnings if "K_x = -5 refused" in w]
        print("[live_tuning] warning: %s" % (named[0] if named else "(none)"))

        self.assertLess(abs(before - F / 30) / (F / 30), 0.05)
        self.assertLess(abs(after - F / 20) / (F / 20), 0.05)
        self.assertEqual(refused["K_x"]["K_x"], 20.0)
        self.assertEqual(refused["M_x"]["M_x"], 3.0)
        self.assertEqual(refused["force_deadband"]["force_deadband"], 0.3)
        self.assertEqual(obs["momentum_gain_fx"], 0.8)
        self.assertEqual(ctrl_bad["position_lambda_x"], 6.0)
        self.assertEqual(ctrl_ok["reference_max_speed"], 4.0)
        self.assertTrue(any("position_lambda_x = -1 refused: `super_twisting/position/lambda[0]` must be > 0, got -1"
                            in w for w in warnings))
        self.assertLess(abs(kept - F / 20) / (F / 20), 0.05)
        self.assertTrue(named, "no warning naming K_x = -5")
        self.assertIn("`admittance/stiffness[0]` must be >= 0, got -5; keeping K_x = 20", named[0])
        self.assertTrue(any("M_x = 0 refused: `admittance/mass[0]` must be > 0, got 0" in w for w in warnings))
        self.assertTrue(any("momentum_gain_fx = 2000 refused: `momentum/gain[0]` must be in (0, 1000] rad/s"
                            in w for w in warnings))


if __name__ == "__main__":
    rospy.init_node("live_tuning_admittance_test")
    rostest.rosrun("aerial_phri", "live_tuning_admittance", LiveTuningAdmittance, sys.argv)
