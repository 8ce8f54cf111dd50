#!/usr/bin/python3
"""A push is a hand (issue 16; DESIGN.md), free-floating vehicles (gravity off, lockstep, noise off):
- two publishers push /hexsum at once: wrench/true is the sum; a new push from one replaces only
  its own (this node: 1 N x from 0.1 s, then -0.5 N x from 0.3 s; `rostopic pub`: 0.5 N y for 0.1-0.5 s);
- a held 5 N push on /hexstroke stops once the vehicle is 0.5 m (~push/contact_stroke) from where
  the push started acting (x = a t^2 / 2: after 0.765 s), with a warning naming the stroke; the
  vehicle then coasts; /hexfree (its own push/contact_stroke 0 = unbounded) is still pushed;
- /quad (Crazyflie, 0.030 kg): 2 N (7 x its weight) is refused, naming ~push/max_force and the
  vehicle's limit 3 m g = 0.8829 N; 0.5 N is accepted.
- push/applied (AppliedPush) tells each accepted push with its source and the sim time it acts
  from (a refused one: nothing), and the stroke's stop within a period of the last pushed state;
  the vehicle's limits are parameters <ns>/push/limits/... .
"""
import math
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
import rospkg
from rosgraph_msgs.msg import Log

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_test_util import Participant, RejectedCounter, TimeoutCounter, urdf_mass_inertia  # noqa: E402
from aerial_phri.msg import AppliedPush, Push  # noqa: E402

URDF = os.path.join(rospkg.RosPack().get_path('aerial_phri'), 'urdf', 'hexarotor_tilted.urdf')
STROKE = 0.5  # m, config/sim.yaml push/contact_stroke


def push(t, fx=0.0, fy=0.0, duration=0.0):
    p = Push()
    p.header.stamp = rospy.Time.from_sec(t)
    p.header.frame_id = 'world'
    p.force.x, p.force.y = fx, fy
    p.duration = duration
    return p


class PushSourcesTest(unittest.TestCase):
    def test_push_sources(self):
        m, _ = urdf_mass_inertia(URDF)
        timeouts, rejected = TimeoutCounter(), RejectedCounter()
        logs = []
        rospy.Subscriber('/rosout', Log, lambda msg: logs.append((msg.level, msg.msg)), queue_size=10000)
        seen = []  # (callerid, stamp) of every push on /hexsum/push
        rospy.Subscriber('/hexsum/push', Push, lambda msg: seen.append((msg._connection_header['callerid'],
                                                                          msg.header.stamp.to_sec())))
        applied = {ns: [] for ns in ('hexsum', 'hexstroke', 'quad')}
        for ns, store in applied.items():
            rospy.Subscriber('/%s/push/applied' % ns, AppliedPush, store.append, queue_size=100)
        pubs = {ns: rospy.Publisher('/%s/push' % ns, Push, queue_size=10, latch=True)
                for ns in ('hexsum', 'hexstroke', 'hexfree', 'quad')}
        other = {'proc': None}
        me = rospy.get_name()

        def send_all(t, s):
            if t != 0.0 or other['proc'] is not None:
                return None
            deadline = time.time() + 20.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
            while any(p.get_num_connections() < 1 for p in pubs.values()) and time.time() < deadline:
                time.sleep(0.01)
            pubs['hexsum'].publish(push(0.1, fx=1.0))         # held ...
            pubs['hexsum'].publish(push(0.3, fx=-0.5))        # ... replaced by this node's own from 0.3 s
            pubs['hexstroke'].publish(push(0.1, fx=5.0))      # held: stopped by the stroke
            pubs['hexfree'].publish(push(0.1, fx=5.0))        # held: no stroke on this vehicle
            pubs['quad'].publish(push(0.1, fx=2.0, duration=3.0))  # 7 x the Crazyflie's weight: refused
            pubs['quad'].publish(push(0.1, fy=0.5, duration=3.0))  # 1.7 x: accepted
            # A second source: another node (rostopic) pushes the same vehicle at the same time.
            other['proc'] = subprocess.Popen(
                ['rostopic', 'pub', '-l', '/hexsum/push', 'aerial_phri/Push',
                 '{header: {stamp: {secs: 0, nsecs: 100000000}, frame_id: world}, force: {y: 0.5}, duration: 0.4}'])
            while len({c for c, _ in seen}) < 2 and time.time() < deadline + 40.0:
                time.sleep(0.02)
            time.sleep(0.5)  # every push is in the simulator before it may advance past t = 0
            return None

        p_sum = Participant('/hexsum', send_all)
        p_stroke = Participant('/hexstroke')
        p_free = Participant('/hexfree')
        p_quad = Participant('/quad')
        try:
            for p in (p_sum, p_stroke, p_free, p_quad):
                self.assertTrue(p.wait_until(1.6, timeout=120.0), '%s did not reach 1.6 s' % p.ns)
        finally:
            if other['proc'] is not None:
                other['proc'].terminate()
                other['proc'].wait()
        sources = sorted({c for c, _ in seen})
        print('push sources on /hexsum/push: %s' % sources)
        self.assertEqual(len(sources), 2)
        self.assertIn(me, sources)

        # 1. Sum and per-source replacement (wrench/true of t_k: the mean over [t_k - 2 ms, t_k)).
        for t, want in ((0.2, (1.0, 0.5)), (0.4, (-0.5, 0.5)), (0.6, (-0.5, 0.0))):
            w = p_sum.at(t).wrench
            print('[sources] t = %.1f s: wrench/true force (%.6f, %.6f, %.6f) N, expected (%.1f, %.1f, 0): '
                  'the sum of both sources' % (t, w[0], w[1], w[2], want[0], want[1]))
            self.assertAlmostEqual(w[0], want[0], delta=1e-6)
            self.assertAlmostEqual(w[1], want[1], delta=1e-6)
            self.assertAlmostEqual(w[2], 0.0, delta=1e-6)

        # 2. The contact stroke.
        a = 5.0 / m
        t_cut_expected = 0.1 + math.sqrt(2.0 * STROKE / a)
        pushed = [s for s in p_stroke.samples if s.t > 0.1e9 and abs(s.wrench[0]) > 1e-9]
        t_last = pushed[-1].t * 1e-9
        x0 = p_stroke.at(0.1).p[0]
        d_cut = p_stroke.at(t_last + 0.002).p[0] - x0
        print('[stroke] 5 N held on %.3f kg: acts until t = %.3f s (x = a t^2/2 reaches %.1f m at %.3f s), %.4f m '
              'from its start' % (m, t_last, STROKE, t_cut_expected, d_cut))
        self.assertAlmostEqual(t_last, t_cut_expected, delta=0.006)  # a few periods
        self.assertGreater(d_cut, STROKE - 0.01)
        self.assertLess(d_cut, STROKE + 0.01)
        self.assertEqual(p_stroke.at(1.2).wrench[0], 0.0)
        self.assertAlmostEqual(p_stroke.at(1.5).v_B[0], p_stroke.at(1.1).v_B[0], delta=1e-9)  # coasting
        warned = [msg for lvl, msg in logs if 'hexstroke/push' in msg and 'beyond the contact stroke 0.500 m' in msg]
        print('[stroke] %s' % (warned[0] if warned else 'NO WARNING'))
        self.assertTrue(warned)
        self.assertIn('contact_stroke', warned[0])
        w_free = p_free.at(1.5).wrench[0]
        d_free = p_free.at(1.5).p[0] - p_free.at(0.1).p[0]
        print('[stroke 0 = unbounded] hexfree: still pushed %.3f N at %.3f m from its start' % (w_free, d_free))
        self.assertAlmostEqual(w_free, 5.0, delta=1e-6)
        self.assertGreater(d_free, 1.5 * STROKE)

        # 3. The Crazyflie's limit.
        refusal = [msg for lvl, msg in logs if lvl >= Log.WARN and 'quad/push from %s rejected' % me in msg]
        print('[limit] %s' % (refusal[0] if refusal else 'NO MESSAGE'))
        self.assertTrue(refusal)
        self.assertIn('|force| 2 N exceeds push/max_force 0.8829 N', refusal[0])
        self.assertIn('max_force_per_weight', refusal[0])
        # (0.5 N on 0.030 kg: 16.7 m/s^2, it reaches the 0.5 m stroke at 0.1 + 0.245 s.)
        w_quad = p_quad.at(0.2).wrench
        print('[limit] quad wrench/true at 0.2 s: (%.4f, %.4f) N: only the 0.5 N push acts' % (w_quad[0], w_quad[1]))
        self.assertEqual(w_quad[0], 0.0)
        self.assertAlmostEqual(w_quad[1], 0.5, delta=1e-6)
        deadline = time.time() + 5.0
        while (rejected.by_topic is None or 'quad/push' not in rejected.by_topic) and time.time() < deadline:
            time.sleep(0.05)
        print('[limit] rejected by topic:\n%s' % rejected.by_topic)
        self.assertIn('quad/push: {total: 1, foreign: 0, invalid: 1', rejected.by_topic)
        self.assertEqual(rejected.value, 1)
        self.assertEqual(timeouts.value, 0)

        # 4. push/applied: what acts, from when, from whom.
        def show(ns):  # up to 1.6 s (the vehicles run on: /hexsum leaves its stroke later)
            return [(a.source, a.event, round(a.stamp.to_sec(), 6), round(a.end.to_sec(), 6), a.force.x, a.force.y)
                    for a in applied[ns] if a.stamp.to_sec() <= 1.6]
        for ns in applied:
            print('[applied] %s/push/applied: %s' % (ns, show(ns)))
        other_src = [c for c in sources if c != me][0]
        self.assertEqual(sorted(show('hexsum')), sorted([(me, 'accepted', 0.1, 0.0, 1.0, 0.0),
                                                         (me, 'accepted', 0.3, 0.0, -0.5, 0.0),
                                                         (other_src, 'accepted', 0.1, 0.5, 0.0, 0.5)]))
        quad = show('quad')  # the refused 2 N: nothing; the 0.5 N one, and its stroke's stop (0.1 + 0.245 s)
        self.assertEqual(quad[0], (me, 'accepted', 0.1, 3.1, 0.0, 0.5))
        self.assertEqual([q[:2] for q in quad[1:]], [(me, 'beyond_stroke')])
        self.assertAlmostEqual(quad[1][2], 0.1 + math.sqrt(2.0 * STROKE / (0.5 / 0.030)), delta=0.004)
        stroke = show('hexstroke')
        self.assertEqual(stroke[0], (me, 'accepted', 0.1, 0.0, 5.0, 0.0))
        self.assertEqual(len(stroke), 2)
        self.assertEqual(stroke[1][:2], (me, 'beyond_stroke'))
        print('[applied] the stroke stopped the push at %.3f s; last pushed state %.3f s' % (stroke[1][2], t_last))
        self.assertLessEqual(abs(stroke[1][2] - t_last), 0.002 + 1e-9)
        self.assertAlmostEqual(rospy.get_param('/quad/push/limits/max_force'), 0.8829, delta=1e-4)
        self.assertEqual(rospy.get_param('/hexfree/push/limits/contact_stroke'), 0.0)


if __name__ == '__main__':
    rospy.init_node('sim_push_sources_test')
    rostest.rosrun('aerial_phri', 'sim_push_sources', PushSourcesTest)
