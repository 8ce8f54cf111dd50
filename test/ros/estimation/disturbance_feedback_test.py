#!/usr/bin/python3
"""rostest, the haptic-interface paper Table 7 side by side (disturbance_feedback.test): two Crazyflies in one
lockstep world, /fb with the controller's disturbance feedback from the acceleration-based
observer, /nofb without; the same world-x impulse (0.3 N for 20 ms) and step (0.03 N held 5 s).
As the seed: the peak-to-peak x displacement of each response (max - min of x - x_hover over the
impulse window, over the step). Requirements: feedback lowers the impulse peak-to-peak by >= 25 %
and the step's by >= 50 %; with feedback the steady-state error under the step (mean |x - x_hover|
over its last second) < 1 cm. Both rows are printed as the seed's table, beside its figures."""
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
        recs = {ns: LockstepRecorder("/" + ns, ["wrench/estimate", "wrench/true", "wrench/bias"]) for ns in ("fb", "nofb")}
        pubs = {ns: rospy.Publisher("/%s/push" % ns, Push, queue_size=10) for ns in recs}
        deadline = time.time() + 30.0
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
                time.time() < wall0 + 170.0:
            time.sleep(0.05)
        time.sleep(0.3)
        res = {}
        snaps = {ns: rec.snapshot() for ns, rec in recs.items()}
        for ns, rec in recs.items():
            pos, wr = snaps[ns]
            ks = sorted(pos)
            hover = [pos[k][0] for k in ks if imp["t"] - 1.0 <= k * 1e-9 < imp["t"]]
            x0 = sum(hover) / len(hover)
            xi = [pos[k][0] - x0 for k in ks if imp["t"] <= k * 1e-9 < imp["t"] + w_imp]
            xs = [pos[k][0] - x0 for k in ks if step["t"] <= k * 1e-9 < step["t"] + step["duration"]]
            last = [abs(pos[k][0] - x0) for k in ks
                    if step["t"] + step["duration"] - 1.0 <= k * 1e-9 < step["t"] + step["duration"]]
            tare = min(wr["wrench/bias"] or [float("inf")]) * 1e-9  # latched, once per tare
            res[ns] = dict(imp=max(xi) - min(xi), step=max(xs) - min(xs), ss=sum(last) / len(last),
                           n=(len(xi), len(xs)), timeouts=rec.timeouts_scored, tare=tare)
        fb, nofb = res["fb"], res["nofb"]
        dec_i = (nofb["imp"] - fb["imp"]) / nofb["imp"]
        dec_s = (nofb["step"] - fb["step"]) / nofb["step"]
        print("\nTable No.7 (the haptic-interface paper) side by side: Crazyflie, acceleration-based estimator, model 10 % light")
        print("S.No  Disturbance            Peak to peak w/ feedback  w/o feedback  Percent decrease with feedback")
        print("1     Impulse 0.3 N, 20 ms   %.4f m                  %.4f m      %.1f %% (requirement >= %.0f %%; seed 0.1259 / 0.1678: 24.97 %%)"
              % (fb["imp"], nofb["imp"], 100 * dec_i, 100 * rospy.get_param("~min_impulse_decrease")))
        print("2     Step 0.03 N, 5 s       %.4f m                  %.4f m      %.1f %% (requirement >= %.0f %%; seed 0.0551 / 0.1183: 53.4 %%, printed as 114.7 = w/o / w/ - 1: here %.1f %%)"
              % (fb["step"], nofb["step"], 100 * dec_s, 100 * rospy.get_param("~min_step_decrease"),
                 100 * (nofb["step"] / fb["step"] - 1.0)))
        print("steady-state error under the step (last 1 s): with feedback %.2f mm (requirement < %.0f mm), "
              "without %.2f mm; samples %s / %s; lockstep timeouts %d" %
              (1e3 * fb["ss"], 1e3 * rospy.get_param("~max_step_error"), 1e3 * nofb["ss"], fb["n"],
               nofb["n"], fb["timeouts"]))
        print("automatic tare at t = %.3f s (fb), %.3f s (nofb); the impulse at %.1f s" %
              (fb["tare"], nofb["tare"], imp["t"]))
        sys.stdout.flush()
        self.assertEqual(fb["timeouts"], 0)
        self.assertLess(fb["tare"], imp["t"])  # the pushes come after the automatic tare
        self.assertLess(nofb["tare"], imp["t"])
        for r in (fb, nofb):
            self.assertGreater(r["n"][0], 0.9 * w_imp * 500)
            self.assertGreater(r["n"][1], 0.9 * step["duration"] * 500)
        self.assertGreaterEqual(dec_i, float(rospy.get_param("~min_impulse_decrease")))
        self.assertGreaterEqual(dec_s, float(rospy.get_param("~min_step_decrease")))
        self.assertLess(fb["ss"], float(rospy.get_param("~max_step_error")))


if __name__ == "__main__":
    rospy.init_node("disturbance_feedback_test")
    rostest.rosrun("aerial_phri", "disturbance_feedback", DisturbanceFeedbackTest, sys.argv)
