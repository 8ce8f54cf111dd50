#!/usr/bin/python3
"""launch/mavlink_bridge.launch parameter precedence (no master, no board: roslaunch --dump-params).

  - a config file given with config:= wins over the defaults (a held-out board's file with
    bind_port 14550, command_level attitude and udp/remote_port 0 came out as 14540, motor, 14580);
  - an argument given on the command line wins over the file;
  - remote_port:=0 is accepted (the docs offer it: learn the board's address), a negative or
    non-integer port is refused at parse time naming the argument;
  - with no arguments the shipped config/mavlink_bridge.yaml is what the node gets.
Run by ctest (cmake/bridge.cmake) with the catkin environment.
"""
import os
import subprocess
import sys
import tempfile
import unittest

import yaml

NODE = '/hex/mavlink_bridge/'


def launch_file():
    """launch/mavlink_bridge.launch by its full path: under ctest the package is found twice
    (install space and source tree), which `roslaunch PKG FILE` refuses."""
    pkg = subprocess.check_output(['rospack', 'find', 'aerial_phri'], universal_newlines=True).strip()
    return os.path.join(pkg, 'launch', 'mavlink_bridge.launch')


def dump(*args):
    r = subprocess.run(['roslaunch', '--dump-params', launch_file(), 'controller:=false']
                       + list(args), capture_output=True, text=True, timeout=60)
    ok = r.returncode == 0 and 'Unable to load' not in r.stdout  # --dump-params exits 0 on a load error
    return (0 if ok else 1), (yaml.safe_load(r.stdout) if ok else None), r.stdout + r.stderr


def parse(*args):  # roslaunch --nodes: exit 1 on a refused argument
    r = subprocess.run(['roslaunch', '--nodes', launch_file()] + list(args),
                       capture_output=True, text=True, timeout=60)
    return r.returncode, r.stdout + r.stderr


class LaunchPrecedence(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp()
        cls.cfg = os.path.join(cls.dir, 'my_board.yaml')
        with open(cls.cfg, 'w') as f:
            f.write('transport: udp\nudp: {bind_address: 127.0.0.1, bind_port: 14550, remote_port: 0}\n'
                    'command_level: attitude\nrotor_count: 4\nserial: {baud: 57600}\n')

    def test_file_wins_over_defaults(self):
        rc, p, out = dump('config:=' + self.cfg)
        self.assertEqual(rc, 0, out)
        self.assertEqual(p[NODE + 'udp/bind_port'], 14550)
        self.assertEqual(p[NODE + 'udp/remote_port'], 0)
        self.assertEqual(p[NODE + 'command_level'], 'attitude')
        self.assertEqual(p[NODE + 'serial/baud'], 57600)
        self.assertEqual(p[NODE + 'rotor_count'], 4)
        # Keys the file does not set are not invented by the launch file: the node's defaults apply.
        self.assertNotIn(NODE + 'udp/remote_address', p)
        self.assertNotIn(NODE + 'serial/device', p)
        print('config:= file: bind_port 14550, remote_port 0, command_level attitude kept')

    def test_argument_wins_over_file(self):
        rc, p, out = dump('config:=' + self.cfg, 'bind_port:=14999', 'command_level:=motor', 'baud:=115200',
                          'remote_address:=10.0.0.2', 'transport:=serial', 'device:=/dev/ttyUSB3')
        self.assertEqual(rc, 0, out)
        self.assertEqual(p[NODE + 'udp/bind_port'], 14999)
        self.assertEqual(p[NODE + 'command_level'], 'motor')
        self.assertEqual(p[NODE + 'serial/baud'], 115200)
        self.assertEqual(p[NODE + 'udp/remote_address'], '10.0.0.2')
        self.assertEqual(p[NODE + 'transport'], 'serial')
        self.assertEqual(p[NODE + 'serial/device'], '/dev/ttyUSB3')
        self.assertEqual(p[NODE + 'udp/remote_port'], 0)  # not given: the file's
        print('arguments override the file key by key')

    def test_remote_port_zero_accepted(self):
        rc, p, out = dump('remote_port:=0')
        self.assertEqual(rc, 0, out)
        self.assertEqual(p[NODE + 'udp/remote_port'], 0)
        for bad in ('-3', '70000', 'abc'):
            rc, out = parse('remote_port:=' + bad)
            self.assertNotEqual(rc, 0, bad)
            self.assertIn('remote_port:=%s is not valid; valid: an integer in [0, 65535]' % bad, out)
        print('remote_port:=0 accepted; -3, 70000, abc refused naming the argument')

    def test_defaults_are_the_shipped_file(self):
        rc, p, out = dump()
        self.assertEqual(rc, 0, out)
        src = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'config', 'mavlink_bridge.yaml')
        with open(src) as f:
            shipped = yaml.safe_load(f)
        self.assertEqual(p[NODE + 'udp/bind_port'], shipped['udp']['bind_port'])
        self.assertEqual(p[NODE + 'udp/remote_port'], shipped['udp']['remote_port'])
        self.assertEqual(p[NODE + 'command_level'], shipped['command_level'])
        self.assertEqual(p[NODE + 'transport'], shipped['transport'])


if __name__ == '__main__':
    r = unittest.main(argv=[sys.argv[0], '-v'], exit=False)
    sys.exit(0 if r.result.wasSuccessful() else 1)
