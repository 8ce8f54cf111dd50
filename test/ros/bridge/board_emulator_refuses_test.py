#!/usr/bin/python3
"""board_emulator_refuses.test: the emulator's attitude level checks its configuration at start-up:
each bad value stops it (exit 1) with a message naming the parameter and the range."""
import os
import subprocess
import tempfile
import unittest

import roslib.packages
import rospy
import rostest


class BoardEmulatorRefuses(unittest.TestCase):
    def run_emulator(self, name, params):
        exe = roslib.packages.find_node('aerial_phri', 'board_emulator')[0]
        args = [exe, '__name:=' + name] + ['_%s:=%s' % kv for kv in params.items()]
        p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                           timeout=30)
        return p.returncode, p.stdout

    def setUp(self):
        rospy.init_node('board_emulator_refuses_test', anonymous=True)
        self.base = {'urdf': rospy.get_param('~urdf'), 'board_config': rospy.get_param('~board_config'),
                     'thrust_curve/omega_max': 754.0, 'thrust_curve/model_factor': 0.6,
                     'thrust_curve/max_thrust': 96.0, 'udp/bind_port': 24590, 'udp/remote_port': 24550}

    def test_out_of_range_gain(self):
        p = dict(self.base)
        p['board/MC_ROLL_P'] = 0.0
        rc, out = self.run_emulator('emu_gain', p)
        print(out)
        self.assertEqual(rc, 1)
        self.assertIn('/emu_gain/board/MC_ROLL_P = 0 must be in (0, 100] 1/s', out)

    def test_unknown_name_in_the_board_file(self):
        fd, path = tempfile.mkstemp(suffix='.yaml')
        with os.fdopen(fd, 'w') as f:
            f.write('board:\n  MC_ROLL_P: 6.0\n  MC_ROLL_GAIN: 1.0\n')
        p = dict(self.base)
        p['board_config'] = path
        rc, out = self.run_emulator('emu_file', p)
        os.remove(path)
        print(out)
        self.assertEqual(rc, 1)
        self.assertIn('board/MC_ROLL_GAIN is not a board parameter', out)
        self.assertIn('/emu_file/board_config', out)

    def test_missing_max_thrust(self):
        p = dict(self.base)
        p['thrust_curve/max_thrust'] = 0.0
        rc, out = self.run_emulator('emu_thrust', p)
        print(out)
        self.assertEqual(rc, 1)
        self.assertIn('/emu_thrust/thrust_curve/max_thrust must be in (0, 1e5] N', out)


if __name__ == '__main__':
    rostest.rosrun('aerial_phri', 'board_emulator_refuses', BoardEmulatorRefuses)
