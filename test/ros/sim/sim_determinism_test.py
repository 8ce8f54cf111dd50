#!/usr/bin/python3
"""Determinism: the same scenario run twice (two simulator processes, started here one after the
other) gives bit-identical odometry. Scenario: hexarotor at 1 m, rotor speeds hover +-2 %
sinusoids, a push at a scripted stamp, seeded sensor noise ON (so the noise repeats too)."""
import math
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
import rospkg
import roslib.packages

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_test_util import Participant  # noqa: E402
from aerial_phri.msg import Push  # noqa: E402  (after sim_test_util: message path)

URDF = os.path.join(rospkg.RosPack().get_path('aerial_phri'), 'urdf', 'hexarotor_tilted.urdf')


def run_once(exe):
    push_pub = rospy.Publisher('/hex/push', Push, queue_size=5)
    hover = {}

    def policy(t, s):
        if t == 0.0 and 'w' not in hover:
            hover['w'] = list(s.rotors)
            deadline = time.time() + 10.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
            while push_pub.get_num_connections() == 0 and time.time() < deadline:
                time.sleep(0.01)
            p = Push()
            p.header.stamp = rospy.Time(0.3)
            p.header.frame_id = 'base_link'
            p.force.y = 3.0
            p.point.x = 0.2
            p.duration = 0.2
            push_pub.publish(p)
            time.sleep(0.3)  # the push is in before the simulator may advance
        return [w * (1.0 + 0.02 * math.sin(2 * math.pi * 2.0 * t + i)) for i, w in enumerate(hover['w'])]

    part = Participant('/hex', policy, record_wrench=False)
    proc = subprocess.Popen([exe, '__name:=multirotor_sim'])
    ok = proc.wait(timeout=120) == 0
    time.sleep(0.5)
    part.unregister()
    push_pub.unregister()
    return ok, [s.key() for s in part.samples]


class DeterminismTest(unittest.TestCase):
    def test_two_runs_identical(self):
        rospy.set_param('/multirotor_sim', {
            'noise': True, 'noise_seed': 7, 'stop_after': 1.0,
            'vehicles': [{'name': 'hex', 'urdf': URDF, 'initial_position': [0, 0, 1],
                          'initial_rotor_speeds': 'hover',
                          'participants': [{'name': 'test', 'topic': 'motor_speed/command'}]}]})
        exe = [p for p in roslib.packages.find_node('aerial_phri', 'multirotor_sim') if os.access(p, os.X_OK)][0]
        ok_a, a = run_once(exe)
        ok_b, b = run_once(exe)
        self.assertTrue(ok_a and ok_b, 'a simulator run failed')
        print('[determinism] run A %d states, run B %d states; final p A %s B %s' %
              (len(a), len(b), a[-1][1] if a else None, b[-1][1] if b else None))
        self.assertEqual(len(a), 500)  # t = 0 .. 0.998 s
        self.assertEqual(len(a), len(b))
        moved = math.sqrt(sum((x - y) ** 2 for x, y in zip(a[-1][1], a[0][1])))
        self.assertGreater(moved, 0.005)  # the scenario does something
        for i, (x, y) in enumerate(zip(a, b)):
            self.assertEqual(x, y, 'state %d differs' % i)


if __name__ == '__main__':
    rospy.init_node('sim_determinism_test')
    rostest.rosrun('aerial_phri', 'sim_determinism', DeterminismTest)
