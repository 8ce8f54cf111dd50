#!/usr/bin/python3
"""rostest for the wrench observer ("Feel and yield", observer part). launch/flight.launch flies a
vehicle in lockstep (docs/conventions.md default noise, one-period command delay, controller and observer
model 10 % light) with the momentum observer on wrench/estimate (the declared participant) and an
acceleration-mode observer nodelet on wrench/estimate_acceleration; this script is the recorder
participant (recorder:=true, estimation_test_util.py), so no state is lost. The latter is not
awaited by the simulator but runs in the same manager, far faster than this recorder.
After the automatic tares, pushes (aerial_phri/Push on `push`, body frame, sent at start-up with
their stamps from ~push_start) act one after the other; the truth is wrench/true (the simulator's
external wrench on the vehicle, CoM, body frame).

Checks, per observer and push (~pushes): over [onset + 3 time constants of the pushed axis, end of
the push] the mean estimate of the pushed component is within ~pushes[i].tol (the requirement: 5 %
hexarotor, 10 % Crazyflie) of the mean of wrench/true. Over ~quiet (no push, after the tare): RMS
of |force| and |torque| below ~quiet_force_rms / ~quiet_torque_rms; the same window without the
tare (estimate + the published wrench/bias = the raw estimate) exceeds them, so the tare is seen
to matter; no lockstep timeout. Every figure is printed beside its requirement."""
import math
import os
import sys
import time
import unittest

import rospy
import rostest
from aerial_phri.msg import Push

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "control"))
from estimation_test_util import AXES, LockstepRecorder  # noqa: E402
from flight_test import rms  # noqa: E402  (the control tests' helpers; not edited here)


def send_pushes(ns, pushes, t0):
    pub = rospy.Publisher(ns + "/push", Push, queue_size=100)
    deadline = time.time() + 30.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
    while pub.get_num_connections() == 0 and time.time() < deadline:
        time.sleep(0.01)
    time.sleep(0.2)
    for p in pushes:
        p["t"] = t0 + p["at"]
        m = Push()
        m.header.stamp = rospy.Time.from_sec(p["t"])
        m.header.frame_id = ns.strip("/") + "/base_link"
        m.force.x, m.force.y, m.force.z = p.get("force", [0, 0, 0])
        m.torque.x, m.torque.y, m.torque.z = p.get("torque", [0, 0, 0])
        m.duration = p["duration"]
        pub.publish(m)
    return pub


class ObserverTest(unittest.TestCase):
    def test_observer(self):
        ns = "/" + rospy.get_param("~ns").strip("/")
        t_push = float(rospy.get_param("~push_start"))  # s sim
        pushes = rospy.get_param("~pushes")  # {at: s after push_start, duration, force|torque, tol}
        quiet = rospy.get_param("~quiet")    # [from, to], s after push_start
        q_force = float(rospy.get_param("~quiet_force_rms"))
        q_torque = rospy.get_param("~quiet_torque_rms", None)  # None: no requirement
        observers = rospy.get_param("~observers")  # [{name, estimate, bias, tau: [6]}]
        topics = ["wrench/true"] + [o[k] for o in observers for k in ("estimate", "bias")]
        rec = LockstepRecorder(ns, topics)
        pub = send_pushes(ns, pushes, t_push)  # noqa: F841 (kept alive)
        quiet = [t_push + quiet[0], t_push + quiet[1]]
        end = max([p["t"] + p["duration"] for p in pushes] + [quiet[1]])
        wall0 = time.time()
        while not rospy.is_shutdown() and rec.now() < end + 0.1 and time.time() < wall0 + 170.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.05)
        time.sleep(0.3)
        _, data = rec.snapshot()
        truth = data["wrench/true"]
        print("\n%.1f s of sim time in %.1f s wall; %d states of wrench/true, %s; %d lockstep timeouts"
              % (rec.now(), time.time() - wall0, len(truth),
                 ", ".join("%d %s" % (len(data[o["estimate"]]), o["estimate"]) for o in observers),
                 rec.timeouts_scored))
        self.assertGreater(rec.now(), end, "the flight did not reach the last window")
        failures, out = [], []

        def check(ok, what):
            out.append("    %s  %s" % ("ok  " if ok else "FAIL", what))
            if not ok:
                failures.append(what)

        for o in observers:
            est, bias = data[o["estimate"]], data[o["bias"]]
            tau = o["tau"]
            out.append("  observer %s (%s), time constants %s s:" %
                       (o["name"], o["estimate"], ", ".join("%.3f" % x for x in tau)))
            if not bias:
                check(False, "no tare (wrench/bias) before the end")
                continue
            b = bias[max(bias)]  # latched, one message per tare
            out.append("    tare at t = %.3f s: bias force_B (%.4f, %.4f, %.4f) N, torque_B "
                       "(%.5f, %.5f, %.5f) N m" % ((min(bias) * 1e-9,) + tuple(b)))
            check(min(bias) * 1e-9 < t_push, "tared before the first push (t = %.3f s < %.1f s)" %
                  (min(bias) * 1e-9, t_push))
            for p in pushes:
                vec = list(p.get("force", [0, 0, 0])) + list(p.get("torque", [0, 0, 0]))
                j = max(range(6), key=lambda i: abs(vec[i]))
                t0 = p["t"] + 3.0 * tau[j]
                t1 = p["t"] + p["duration"]
                ks = [k for k in sorted(est) if k in truth and t0 <= k * 1e-9 < t1]
                expect = 0.9 * (t1 - t0) * 500
                if len(ks) < expect:
                    check(False, "%s push at %.1f s: %d samples, expected %d" % (AXES[j], p["t"], len(ks), expect))
                    continue
                e = sum(est[k][j] for k in ks) / len(ks)
                w = sum(truth[k][j] for k in ks) / len(ks)
                worst = max(abs(est[k][j] - truth[k][j]) for k in ks)
                rel = abs(e - w) / max(abs(w), 1e-12)
                check(abs(w - vec[j]) < 1e-3 * abs(vec[j]) and rel < p["tol"],
                      "%s %.3g step at %.1f s for %.1f s: over [onset + 3 tau = %.2f, %.2f] s mean "
                      "estimate %.4f vs wrench/true %.4f: error %.2f %% (requirement < %.0f %%; "
                      "largest single-sample deviation %.4f, %d samples)" %
                      (AXES[j], vec[j], p["t"], p["duration"], t0, t1, e, w, 100 * rel,
                       100 * p["tol"], worst, len(ks)))
            ks = [k for k in sorted(est) if quiet[0] <= k * 1e-9 < quiet[1]]
            if len(ks) < 0.9 * (quiet[1] - quiet[0]) * 500:
                check(False, "quiet window: only %d estimate samples" % len(ks))
                continue
            f = rms([math.sqrt(sum(x * x for x in est[k][:3])) for k in ks])
            t = rms([math.sqrt(sum(x * x for x in est[k][3:])) for k in ks])
            raw = [[a + c for a, c in zip(est[k], b)] for k in ks]
            f_raw = rms([math.sqrt(sum(x * x for x in r[:3])) for r in raw])
            t_raw = rms([math.sqrt(sum(x * x for x in r[3:])) for r in raw])
            check(f < q_force, "no push [%.1f, %.1f] s: RMS |force| %.4f N (requirement < %.3f N)" %
                  (quiet[0], quiet[1], f, q_force))
            if q_torque is not None:
                check(t < float(q_torque),
                      "no push: RMS |torque| %.5f N m (requirement < %.3f N m)" % (t, float(q_torque)))
            else:
                out.append("    (no push: RMS |torque| %.2e N m, no requirement)" % t)
            check(f_raw > q_force,
                  "the same window without the tare (estimate + wrench/bias): RMS |force| %.4f N, "
                  "|torque| %.5f N m, over the requirement: the tare matters" % (f_raw, t_raw))
        check(rec.timeouts_scored == 0,
              "lockstep timeouts during the run: %d (requirement 0)" % rec.timeouts_scored)
        print("\n".join(out))
        sys.stdout.flush()
        self.assertEqual(failures, [])


if __name__ == "__main__":
    rospy.init_node("observer_test")
    rostest.rosrun("aerial_phri", "observer_test", ObserverTest, sys.argv)
