#!/usr/bin/python3
"""Paced lockstep (issue 16): interaction.launch with its defaults runs paced at real-time factor 1.

Requirements (issue 16, "Paced lockstep, the default for interactive runs"):
- it never runs faster than the target: the simulator's own wall time over the run is at least
  its sim time / 1.0, less the pacer's slack (5 control periods = 10 ms). A lower bound on wall
  time only: load makes the run slower, never faster, so this holds on any machine;
- it loses nothing: 0 lockstep timeouts, 0 rejected messages, no dropped participant, no
  future-stamped / old / stale state reported by any node, and the controller never leaves
  `armed` once it took off;
- it says how fast it went: at least one "real-time factor ... (target 1.00)" line per 5 s of wall.
"""
import os
import time
import unittest

import rospy
import rostest
import yaml
from rosgraph_msgs.msg import Log

from aerial_phri.msg import ControllerStatus

SLACK_S = 5 * 0.002  # the pacer catches up at most 5 periods before it re-anchors (RealTimePacer)
LOST = ('future state', 'old state', 'stale', 'failsafe', 'lockstep timeout', 'rejected', 'dropped')


class PacedTest(unittest.TestCase):
    def test_paced_interaction(self):
        stats_file = rospy.get_param('~stats_file')
        stop_after = float(rospy.get_param('~stop_after'))
        ns = rospy.get_param('~ns', 'hex')
        modes, logs = [], []
        rospy.Subscriber('/%s/controller/state' % ns, ControllerStatus,
                         lambda m: modes.append((m.header.stamp.to_sec(), m.mode, m.reason)))
        rospy.Subscriber('/rosout', Log, lambda m: logs.append((m.level, m.name, m.msg)), queue_size=10000)
        stats = None
        deadline = time.time() + 360.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while time.time() < deadline and not rospy.is_shutdown():
            try:
                with open(stats_file) as f:
                    stats = yaml.safe_load(f)
                break
            except (IOError, OSError):
                time.sleep(0.5)
        self.assertIsNotNone(stats, 'the simulator wrote no statistics to %s (it did not reach %.1f s sim)'
                             % (stats_file, stop_after))
        time.sleep(1.0)  # the last log lines
        sim_s, wall_s = stats['sim_time'], stats['wall_time']
        print('paced run: %.3f s sim in %.3f s wall: achieved factor %.4f (target %.2f; requirement: never faster '
              'than the target, wall >= sim / 1.0 - %.3f s); lowest 5 s window %.3f, %d re-anchors, pace wait %.0f '
              'us/period' % (sim_s, wall_s, stats['realtime_factor'], stats['target_real_time_factor'], SLACK_S,
                             stats['min_window_real_time_factor'], stats['pace_reanchors'],
                             stats['pace_wait_us_per_period']))
        self.assertEqual(stats['target_real_time_factor'], 1.0)
        self.assertGreaterEqual(sim_s, stop_after - 1e-6)
        self.assertGreaterEqual(wall_s, sim_s / 1.0 - SLACK_S)
        print('lost: %d lockstep timeouts, %d rejected messages, dropped participants %s (requirement: 0, 0, [])'
              % (stats['lockstep_timeouts'], stats['rejected_messages'], stats['dropped_participants']))
        self.assertEqual(stats['lockstep_timeouts'], 0)
        self.assertEqual(stats['rejected_messages'], 0)
        self.assertEqual(stats['dropped_participants'], [])
        self.assertEqual(stats['executor'], 'inline')  # paced is lockstep: the default executor
        bad = [l for l in logs if l[0] >= Log.WARN and any(k in l[2] for k in LOST)]
        for l in bad[:10]:
            print('lost-state log: [%s] %s' % (l[1], l[2]))
        self.assertEqual(bad, [])
        rtf_lines = [l for l in logs if 'real-time factor' in l[2] and '(target 1.00' in l[2]]
        print('%d factor lines, e.g. %s' % (len(rtf_lines), rtf_lines[0][2] if rtf_lines else '-'))
        self.assertGreaterEqual(len(rtf_lines), int(wall_s // 5.0) - 1)
        print('controller modes: %s' % [(round(t, 3), m) for t, m, _ in modes])
        names = [m for _, m, _ in modes]
        self.assertIn('armed', names)
        self.assertEqual(names[names.index('armed'):], ['armed'], 'the controller left armed: %s' % modes)


if __name__ == '__main__':
    rospy.init_node('sim_paced_test')
    rostest.rosrun('aerial_phri', 'sim_paced', PacedTest)
