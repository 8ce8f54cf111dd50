#!/usr/bin/python3
"""A hand that left lets go (docs/conventions.md "A push is a hand"). Free-floating hexarotors
(gravity off, lockstep, noise off), each pushed with 1 N along x from t = 0.1 s by a hand in its
own process (sim_pusher.py), the test holding the lockstep while the hands come and go:
- /hexleft: held; its publisher is stopped (SIGTERM) while t = 0.5 s is open: the push ends at
  exactly 0.5 s (push/applied 'publisher_left', stamp 0.5 s), wrench/true is zero from then;
- /hexkilled: held; its publisher is killed (SIGKILL: it never unregisters, the master still lists
  it): the same, found because its process no longer answers the ROS slave API;
- /hextimed: 1 s long; its publisher exits at t = 0, before the push even starts: the push acts
  for its whole second (0.1-1.1 s) and no 'publisher_left' comes;
- /hexstay: held by this node, which stays: still pushed at the end (1.6 s).
"""
import os
import signal
import subprocess
import sys
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_test_util import Participant, TimeoutCounter  # noqa: E402
from aerial_phri.msg import AppliedPush, Push  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
VEHICLES = ('hexleft', 'hexkilled', 'hextimed', 'hexstay')
T_LEAVE = 0.5  # s, sim time open while the hands of /hexleft and /hexkilled leave


class PushLeftTest(unittest.TestCase):
    def test_a_hand_that_left_lets_go(self):
        timeouts = TimeoutCounter()
        logs = []
        rospy.Subscriber('/rosout', Log, lambda msg: logs.append(msg.msg), queue_size=10000)
        applied = {ns: [] for ns in VEHICLES}
        cv = threading.Condition()

        def on_applied(ns, a):
            with cv:
                applied[ns].append(a)
                cv.notify_all()
        for ns in VEHICLES:
            rospy.Subscriber('/%s/push/applied' % ns, AppliedPush, lambda a, ns=ns: on_applied(ns, a), queue_size=100)
        mine = rospy.Publisher('/hexstay/push', Push, queue_size=1, latch=True)
        procs = {}

        def wait_events(want, what):  # want: {ns: event}
            deadline = time.time() + 60.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
            with cv:
                ok = cv.wait_for(lambda: all(any(a.event == e for a in applied[ns]) for ns, e in want.items()),
                                 timeout=max(0.0, deadline - time.time()))
            self.assertTrue(ok, 'no push/applied %s for %s' % (what, want))

        def hold_start(t, s):
            if t != 0.0 or procs:
                return None
            for ns, duration in (('hexleft', 0.0), ('hexkilled', 0.0), ('hextimed', 1.0)):
                procs[ns] = subprocess.Popen([os.path.join(HERE, 'sim_pusher.py'), '/%s/push' % ns, '0.1', '1.0',
                                              str(duration), '__name:=hand_%s' % ns])
            p = Push()
            p.header.stamp = rospy.Time.from_sec(0.1)
            p.header.frame_id = 'world'
            p.force.x = 1.0
            mine.publish(p)
            wait_events({ns: 'accepted' for ns in VEHICLES}, 'accepted')
            # The timed push's hand leaves before its push starts (t = 0 is still open).
            procs['hextimed'].send_signal(signal.SIGTERM)
            procs['hextimed'].wait()
            return None

        def hands_leave(t, s):
            if abs(t - T_LEAVE) > 1e-9 or procs['hexleft'].poll() is not None:
                return None
            procs['hexleft'].send_signal(signal.SIGTERM)   # stopped: unregisters from the master
            procs['hexkilled'].send_signal(signal.SIGKILL)  # killed: the master still lists it
            procs['hexleft'].wait()
            procs['hexkilled'].wait()
            wait_events({'hexleft': 'publisher_left', 'hexkilled': 'publisher_left'}, 'publisher_left')
            return None

        parts = {'hexleft': Participant('/hexleft', hands_leave), 'hexkilled': Participant('/hexkilled'),
                 'hextimed': Participant('/hextimed', hold_start), 'hexstay': Participant('/hexstay')}
        try:
            for p in parts.values():
                self.assertTrue(p.wait_until(1.6, timeout=150.0), '%s did not reach 1.6 s' % p.ns)
        finally:
            for proc in procs.values():
                if proc.poll() is None:
                    proc.kill()
                    proc.wait()

        def show(ns):
            return [(a.source, a.event, round(a.stamp.to_sec(), 6), round(a.end.to_sec(), 6)) for a in applied[ns]]
        for ns in VEHICLES:
            print('[applied] %s/push/applied: %s' % (ns, show(ns)))

        # The hands that left: pushed up to 0.5 s, let go exactly there (wrench/true of t_k is the
        # mean over [t_k - 2 ms, t_k)).
        for ns in ('hexleft', 'hexkilled'):
            p = parts[ns]
            w_before, w_after, w_end = p.at(T_LEAVE).wrench[0], p.at(T_LEAVE + 0.002).wrench[0], p.at(1.6).wrench[0]
            print('[left] %s: wrench/true x %.6f N at %.3f s, %.6f N at %.3f s, %.6f N at 1.6 s (hand gone at %.1f s)'
                  % (ns, w_before, T_LEAVE, w_after, T_LEAVE + 0.002, w_end, T_LEAVE))
            self.assertAlmostEqual(p.at(0.2).wrench[0], 1.0, delta=1e-9)
            self.assertAlmostEqual(w_before, 1.0, delta=1e-9)
            self.assertEqual(w_after, 0.0)
            self.assertEqual(w_end, 0.0)
            self.assertEqual(show(ns), [('/hand_%s' % ns, 'accepted', 0.1, 0.0),
                                        ('/hand_%s' % ns, 'publisher_left', T_LEAVE, 0.0)])
        said = {ns: [m for m in logs if '%s/push from /hand_%s let go at t = 0.500 s' % (ns, ns) in m]
                for ns in ('hexleft', 'hexkilled')}
        print('[left] %s' % said)
        self.assertTrue(said['hexleft'] and 'no longer publishes' in said['hexleft'][0])
        self.assertTrue(said['hexkilled'] and 'does not answer the ROS slave API' in said['hexkilled'][0])

        # The timed push runs out as scheduled although its hand left before it started.
        p = parts['hextimed']
        w = (p.at(0.1).wrench[0], p.at(0.102).wrench[0], p.at(1.1).wrench[0], p.at(1.102).wrench[0])
        print('[timed] hextimed: wrench/true x %.6f / %.6f / %.6f / %.6f N at 0.100 / 0.102 / 1.100 / 1.102 s '
              '(1 s from 0.1 s)' % w)
        self.assertEqual(w[0], 0.0)
        self.assertAlmostEqual(w[1], 1.0, delta=1e-9)
        self.assertAlmostEqual(w[2], 1.0, delta=1e-9)
        self.assertEqual(w[3], 0.0)
        self.assertEqual(show('hextimed'), [('/hand_hextimed', 'accepted', 0.1, 1.1)])

        # The hand that stays holds on.
        w_stay = parts['hexstay'].at(1.6).wrench[0]
        print('[stay] hexstay: wrench/true x %.6f N at 1.6 s (held by %s, still running)' % (w_stay, rospy.get_name()))
        self.assertAlmostEqual(w_stay, 1.0, delta=1e-9)
        self.assertEqual([a.event for a in applied['hexstay']], ['accepted'])
        self.assertEqual(timeouts.value, 0)


if __name__ == '__main__':
    rospy.init_node('sim_push_left_test')
    rostest.rosrun('aerial_phri', 'sim_push_left', PushLeftTest)
