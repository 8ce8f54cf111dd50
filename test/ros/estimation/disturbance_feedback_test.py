#!/usr/bin/python3
"""rostest, the haptic-interface paper Table 7 for two laws x two estimators (disturbance_feedback.test):
six Crazyflies in one lockstep world; per law (cascaded_pid, geometric) one without disturbance
feedback and one with it from each estimator (acceleration, momentum), shaped by the law's
config/crazyflie_x_<law>.yaml disturbance_feedback_shaping/; the same world-x impulse (0.25 N for
30 ms) and step (0.025 N held 5 s). As the seed: the peak-to-peak x displacement of each response
(max - min of x - x_hover over the impulse window, over the step), with feedback vs without.

Requirements (issue 16): with the cascaded PID, the impulse's peak-to-peak with feedback <= without
and the step's >= 50 % down, for both estimators; with the geometric law nothing worse than the
plain (unshaped) feedback. Asserted: the measured change plus a margin (the .test file gives both,
and the unshaped feedback's figures, printed beside). With feedback the steady-state error under the step (mean |x - x_hover| over its last
second) < 1 cm. The table is printed beside the seed's figures (impulse -25 %, step -53 %)."""
import os
import sys
import time
import unittest

import rospy
import rostest
from aerial_phri.msg import Push

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from estimation_test_util import LockstepRecorder  # noqa: E402


class DisturbanceFeedbackTest(unittest.TestCase):
    def test_table7(self):
        imp = rospy.get_param("~impulse")
        step = rospy.get_param("~step")
        w_imp = float(rospy.get_param("~impulse_window"))
        vehicles = rospy.get_param("~vehicles")  # ns -> [law, estimator]
        recs = {ns: LockstepRecorder("/" + ns, []) for ns in vehicles}
        pubs = {ns: rospy.Publisher("/%s/push" % ns, Push, queue_size=10) for ns in recs}
        deadline = time.time() + 60.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while any(p.get_num_connections() == 0 for p in pubs.values()) and time.time() < deadline:
            time.sleep(0.01)
        time.sleep(0.2)
        for ns, pub in pubs.items():
            for p in (imp, step):
                m = Push()
                m.header.stamp = rospy.Time.from_sec(p["t"])
                m.header.frame_id = "world"
                m.force.x = p["force"]
                m.duration = p["duration"]
                pub.publish(m)
        end = step["t"] + step["duration"] + 0.5
        wall0 = time.time()
        while not rospy.is_shutdown() and min(r.now() for r in recs.values()) < end and \
                time.time() < wall0 + 280.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.05)
        time.sleep(0.3)
        res = {}
        for ns, rec in recs.items():
            pos, _ = rec.snapshot()
            ks = sorted(pos)
            hover = [pos[k][0] for k in ks if imp["t"] - 1.0 <= k * 1e-9 < imp["t"]]
            x0 = sum(hover) / max(1, len(hover))
            xi = [pos[k][0] - x0 for k in ks if imp["t"] <= k * 1e-9 < imp["t"] + w_imp]
            xs = [pos[k][0] - x0 for k in ks if step["t"] <= k * 1e-9 < step["t"] + step["duration"]]
            last = [abs(pos[k][0] - x0) for k in ks
                    if step["t"] + step["duration"] - 1.0 <= k * 1e-9 < step["t"] + step["duration"]]
            self.assertTrue(xi and xs and last, "%s: no samples (run ended at %.3f s)" % (ns, rec.now()))
            res[ns] = dict(imp=max(xi) - min(xi), step=max(xs) - min(xs), ss=sum(last) / len(last),
                           n=(len(xi), len(xs)), timeouts=rec.timeouts_scored)
        off = {law: res[ns] for ns, (law, est) in vehicles.items() if est == "none"}
        rows = []
        for ns, (law, est) in sorted(vehicles.items()):
            if est == "none":
                continue
            r, o = res[ns], off[law]
            rows.append(dict(ns=ns, law=law, est=est, r=r, o=o, ci=r["imp"] / o["imp"] - 1.0,
                             cs=r["step"] / o["step"] - 1.0))
        print("\nTable No.7 (the haptic-interface paper) for 2 laws x 2 estimators: Crazyflie (x), model "
              "10 %% light, impulse %.2f N for %.0f ms, step %.3f N for %.0f s; peak-to-peak x displacement (m), "
              "change with feedback (the seed: impulse 0.1259 / 0.1678 = -25.0 %%, step 0.0551 / 0.1183 = -53.4 %%)"
              % (imp["force"], 1e3 * imp["duration"], step["force"], step["duration"]))
        print("law            estimator     impulse w/ fb  w/o fb   change   (asserted, unshaped) | step w/ fb  "
              "w/o fb   change   (asserted, unshaped) | step steady error w/ fb")
        lim_i, lim_s = rospy.get_param("~min_impulse_decrease"), rospy.get_param("~min_step_decrease")
        plain = rospy.get_param("~plain_feedback")
        for w in rows:
            pl = plain[w["law"]][w["est"]]
            print("%-14s %-13s %.4f        %.4f  %+6.1f %% (<= %+.0f %%, %+.1f %%)   | %.4f      %.4f  %+6.1f %% "
                  "(<= %+.0f %%, %+.1f %%)   | %.2f mm"
                  % (w["law"], w["est"], w["r"]["imp"], w["o"]["imp"], 100 * w["ci"], -100 * lim_i[w["law"]][w["est"]],
                     100 * pl[0], w["r"]["step"], w["o"]["step"], 100 * w["cs"], -100 * lim_s[w["law"]][w["est"]],
                     100 * pl[1], 1e3 * w["r"]["ss"]))
        bounds = rospy.get_param("~issue_bounds/cascaded_pid")
        print("issue 16's bounds: cascaded_pid impulse change <= %+.0f %%, step change <= %+.0f %% (both estimators); "
              "geometric: not worse than unshaped; steady error < %.0f mm; lockstep timeouts %d"
              % (100 * bounds["impulse"], 100 * bounds["step"], 1e3 * rospy.get_param("~max_step_error"),
                 max(r["timeouts"] for r in res.values())))
        sys.stdout.flush()
        for ns, r in res.items():
            self.assertEqual(r["timeouts"], 0, ns)
            self.assertGreater(r["n"][0], 0.9 * w_imp * 500, ns)
            self.assertGreater(r["n"][1], 0.9 * step["duration"] * 500, ns)
        for w in rows:
            what = "%s with the %s estimator" % (w["law"], w["est"])
            self.assertLessEqual(w["ci"], -float(lim_i[w["law"]][w["est"]]), what + ": impulse")
            self.assertLessEqual(w["cs"], -float(lim_s[w["law"]][w["est"]]), what + ": step")
            if w["law"] == "cascaded_pid":  # the bounds themselves (the limits above are inside)
                self.assertLessEqual(w["ci"], float(bounds["impulse"]), what + ": impulse")
                self.assertLessEqual(w["cs"], float(bounds["step"]), what + ": step")
            self.assertLess(w["r"]["ss"], float(rospy.get_param("~max_step_error")), what)

if __name__ == "__main__":
    rospy.init_node("disturbance_feedback_test")
    rostest.rosrun("aerial_phri", "disturbance_feedback", DisturbanceFeedbackTest, sys.argv)
