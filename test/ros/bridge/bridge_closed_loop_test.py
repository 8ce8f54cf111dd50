#!/usr/bin/python3
"""Closed loop through the wire (bridge_closed_loop.test): the hexarotor hover flown through
controller -> mavlink_bridge -> MAVLink 2 over UDP -> board emulator -> simulator and back, in real
lockstep (the emulator is the simulator's participant). Requirement (issue "Flight-board bridge over MAVLink 2"): within 1.5x of the direct run's
error bounds (test/ros/control/flight_test.py nodelet_hover: position error from 6 s < 1 cm RMS,
< 2 cm max, attitude error < 0.02 rad RMS), i.e. 1.5 cm, 3 cm, 0.03 rad."""
import os
import sys
import time
import unittest

import rospy
import rostest
from std_msgs.msg import String

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'control'))
from flight_test import Recorder, dist, quat_angle, rms  # noqa: E402

END_TIME = 20.0
DIRECT = {'rms': 0.01, 'max': 0.02, 'att_rms': 0.02}  # the direct run's bounds (nodelet_hover)


class BridgeClosedLoop(unittest.TestCase):
    def test_hover_through_the_wire(self):
        rospy.init_node('bridge_closed_loop_test')
        status = {}

        def on_status(m):
            status.update(kv.split('=', 1) for kv in m.data.split())
        rospy.Subscriber('/hex/mavlink_bridge/status', String, on_status, queue_size=10)
        rec = Recorder('/hex')
        wall0 = time.time()
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < END_TIME and time.time() - wall0 < 75 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.05)
        time.sleep(0.6)
        s = [x for x in rec.samples() if 6.0 <= x[0] <= END_TIME]
        e = [dist(x[1], x[4]) for x in s]
        a = [quat_angle(x[2], x[5]) for x in s]
        print('through the wire: %d states from 6 s to %.0f s (%.1f s wall); position error RMS %.2f mm '
              '(limit %.1f mm = 1.5 x %.0f mm), max %.2f mm (limit %.1f mm); attitude error RMS %.4f rad '
              '(limit %.3f rad)' % (len(s), END_TIME, time.time() - wall0, 1e3 * rms(e), 1.5e3 * DIRECT['rms'],
                                    1e3 * DIRECT['rms'], 1e3 * max(e) if e else float('nan'),
                                    1.5e3 * DIRECT['max'], rms(a), 1.5 * DIRECT['att_rms']))
        print('bridge status: %s; lockstep timeouts %d' % (' '.join('%s=%s' % kv for kv in sorted(status.items())),
                                                           rec.timeouts))
        # A Python recorder may drop some 500 Hz states when lockstep runs fast (as flight_test.py's
        # ~min_record_fraction says); the errors use every state recorded with its reference.
        self.assertGreater(len(s), 0.4 * (END_TIME - 6.0) * 500)
        self.assertLess(rms(e), 1.5 * DIRECT['rms'])
        self.assertLess(max(e), 1.5 * DIRECT['max'])
        self.assertLess(rms(a), 1.5 * DIRECT['att_rms'])
        # The controller behind the wire is no declared participant of the simulator, which so
        # cannot await it at start-up: its first state may go unanswered once (one republish).
        self.assertLessEqual(rec.timeouts, 1)
        self.assertEqual(status.get('link'), 'healthy')
        self.assertEqual(int(status.get('rx_rejected', -1)), 0)
        self.assertEqual(int(status.get('tx_rejected', -1)), 0)
        self.assertGreater(int(status.get('tx_commands', 0)), 0.8 * END_TIME * 500)


if __name__ == '__main__':
    rostest.rosrun('aerial_phri', 'bridge_closed_loop', BridgeClosedLoop)
