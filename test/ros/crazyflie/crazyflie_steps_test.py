#!/usr/bin/python3
"""Crazyflie hover and 0.5 m steps (timeline_crazyflie_steps.yaml), flown directly on the simulator
(~mode direct, crazyflie_direct.test) or through the wire (~mode crtp, crazyflie_closed_loop.test):
  controller -> crazyflie_bridge -> cflib -> CRTP/UDP -> fake Crazyflie (the firmware's attitude
  and rate PID) -> simulator -> fake -> log blocks -> bridge -> controller.
Figures: hover position error (RMS, max) from 4.5 s to 7 s and attitude error RMS against the
reference's; per step (7 s, 12 s) and axis (x, y): overshoot (% of the step) and the time to settle
within 2 % of the step. Requirement (issue "Real boards"): through CRTP within 1.5x of the direct
run's bounds. The direct run's bounds are its measured figures plus a margin (DIRECT below); the
CRTP run asserts 1.5x those, and its own measured figures plus a margin (CRTP)."""
import math
import os
import sys
import time
import unittest
import warnings

import rospy
import rostest
from std_msgs.msg import String

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'control'))
from flight_test import Recorder, dist, quat_angle, rms  # noqa: E402

END_TIME = 17.0
HOVER = (4.5, 7.0)
STEPS = ((7.0, (0.5, 0.5), (0.0, 0.0)), (12.0, (0.0, 0.0), (0.5, 0.5)))
# Bounds = measured (lockstep, docs/conventions.md noise, model 10 % light) + margin.
# Direct run measured: 7.73 mm, 15.2 mm, 5.3 mrad, 4.9 %, 1.40 s.
DIRECT = {'hover_rms': 0.009, 'hover_max': 0.019, 'att_rms': 0.0075, 'overshoot': 0.065, 'settle': 1.8}
# Through CRTP measured: 7.71 mm, 14.2 mm, 4.1 mrad, 6.4 %, 1.40 s (on-board attitude kp 10,
# closed_loop_crazyflie.yaml; with the stock kp 6: 20 % and 3.2-3.8 s, beyond the requirement).
CRTP = {'hover_rms': 0.009, 'hover_max': 0.019, 'att_rms': 0.0075, 'overshoot': 0.085, 'settle': 1.8}


def metrics(s):
    h = [x for x in s if HOVER[0] <= x[0] < HOVER[1]]
    e = [dist(x[1], x[4]) for x in h]
    a = [quat_angle(x[2], x[5]) for x in h]
    out = {'hover_rms': rms(e), 'hover_max': max(e) if e else float('nan'), 'att_rms': rms(a),
           'overshoot': 0.0, 'settle': 0.0, 'n_hover': len(h)}
    for t_step, goal, start in STEPS:
        w = [x for x in s if t_step <= x[0] < t_step + 5.0]
        for axis in (0, 1):
            step = goal[axis] - start[axis]
            prog = [((x[1][axis] - start[axis]) / step, x[0]) for x in w]
            if not prog:
                out['overshoot'] = out['settle'] = float('inf')
                continue
            out['overshoot'] = max(out['overshoot'], max(0.0, max(p for p, _ in prog) - 1.0))
            late = [t for p, t in prog if abs(p - 1.0) > 0.02]
            out['settle'] = max(out['settle'], (late[-1] - t_step) if late else 0.0)
    return out


class CrazyflieSteps(unittest.TestCase):
    def test_steps(self):
        rospy.init_node('crazyflie_steps_test')
        mode = rospy.get_param('~mode', 'direct')
        ns = '/' + rospy.get_param('~ns', 'cf').strip('/')
        status = {}

        def on_status(m):
            status.update(kv.split('=', 1) for kv in m.data.split())
        rospy.Subscriber(ns + '/crazyflie_bridge/status', String, on_status, queue_size=10)
        rec = Recorder(ns)
        wall0 = time.time()
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < END_TIME and time.time() - wall0 < 200 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.05)
        time.sleep(0.5)
        s = [x for x in rec.samples() if x[0] <= END_TIME]
        m = metrics(s)
        print('[%s] %d states to %.0f s sim in %.1f s wall; lockstep timeouts %d' %
              (mode, len(s), END_TIME, time.time() - wall0, rec.timeouts))
        bound = DIRECT if mode == 'direct' else {k: 1.5 * v for k, v in DIRECT.items()}
        for k, unit, scale in (('hover_rms', 'mm', 1e3), ('hover_max', 'mm', 1e3), ('att_rms', 'mrad', 1e3),
                               ('overshoot', '% of the step', 100.0), ('settle', 's (2 %)', 1.0)):
            print('  %-9s %8.3f %s   (direct bound %.3f%s)' % (k, scale * m[k], unit, scale * DIRECT[k],
                                                              '' if mode == 'direct' else
                                                              ', CRTP limit 1.5x = %.3f' % (scale * bound[k])))
        if mode == 'crtp':
            print('  bridge status: %s' % ' '.join('%s=%s' % kv for kv in sorted(status.items())))
        rate = 500.0 if mode == 'direct' else 100.0
        self.assertGreater(m['n_hover'], 0.9 * (HOVER[1] - HOVER[0]) * rate)
        for k in ('hover_rms', 'hover_max', 'att_rms', 'overshoot', 'settle'):
            self.assertLess(m[k], bound[k], k)  # the requirement (crtp) / the direct bound
            if mode == 'crtp':
                self.assertLess(m[k], CRTP[k], k)  # measured + margin through the wire
        if mode == 'crtp':
            self.assertEqual(status.get('link'), 'healthy')
            self.assertEqual(int(status.get('rx_rejected', -1)), 0)
            self.assertEqual(int(status.get('tx_rejected', -1)), 0)
            self.assertEqual(int(status.get('rx_malformed', -1)), 0)
            self.assertGreater(int(status.get('tx_setpoints', 0)), 0.8 * END_TIME * rate)
        else:
            self.assertEqual(rec.timeouts, 0)


if __name__ == '__main__':
    # Debian's rospy calls the deprecated Condition.notifyAll() on every /clock tick.
    warnings.filterwarnings('ignore', category=DeprecationWarning)
    rostest.rosrun('aerial_phri', 'crazyflie_steps', CrazyflieSteps)
