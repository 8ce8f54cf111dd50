#!/usr/bin/python3
"""Foreign and invalid messages never answer or command (docs/conventions.md lockstep: only a declared
participant's own, valid messages stamped t_k answer). The same lockstep scenario as
sim_determinism (hexarotor at 1 m, hover +-2 % sinusoids, a push at 0.3 s, seeded noise ON) runs
twice: clean, and with a foreign node (sim_intruder.py) sending 500 messages during the run on the
participants' topics (NaN, wrong length, negative, 1e9 rad/s with zero stamp, zero stamp, correct
t_k stamp; WrenchStamped answers stamped t_k and zero on the observer's topic). Requirement: the
odometry trajectory is bit-identical to the clean run, all 500 are counted as rejected (foreign),
and no lockstep timeout fires. Participants declare `node` (this test node)."""
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rosgraph
import rospy
import rostest
import rospkg
import roslib.packages
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_test_util import Participant  # noqa: E402
from aerial_phri.msg import Push  # noqa: E402  (after sim_test_util: message path)
from std_msgs.msg import UInt64  # noqa: E402

URDF = os.path.join(rospkg.RosPack().get_path('aerial_phri'), 'urdf', 'hexarotor_tilted.urdf')
HERE = os.path.dirname(os.path.abspath(__file__))
N_FOREIGN = 500


def sim_exe():
    return [p for p in roslib.packages.find_node('aerial_phri', 'multirotor_sim') if os.access(p, os.X_OK)][0]


def wait_for_publisher(node, topic, timeout=20.0):
    master = rosgraph.Master(rospy.get_name())
    deadline = time.time() + timeout
    while time.time() < deadline:
        pubs = dict(master.getSystemState()[0])
        if node in pubs.get(topic, []):
            return True
        time.sleep(0.05)
    return False


def run_once(stats_file, intruder):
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

    part = Participant('/hex', policy, record_wrench=False, observer_topic='wrench/estimate')
    intr = None
    sent = {}
    if intruder:
        rospy.set_param('/intruder', {'ns': '/hex', 'count': N_FOREIGN, 'per_period': 2})
        sub = rospy.Subscriber('/intruder/sent', UInt64, lambda m: sent.setdefault('n', m.data))
        intr = subprocess.Popen(['/usr/bin/python3', os.path.join(HERE, 'sim_intruder.py'), '__name:=intruder'])
        assert wait_for_publisher('/intruder', '/hex/motor_speed/command'), 'intruder did not start'
        assert wait_for_publisher('/intruder', '/hex/wrench/estimate'), 'intruder did not start'
    proc = subprocess.Popen([sim_exe(), '__name:=multirotor_sim', '_stats_file:=' + stats_file])
    ok = proc.wait(timeout=120) == 0
    time.sleep(0.5)
    if intr is not None:
        intr.terminate()
        intr.wait(timeout=10)
        sub.unregister()
    part.unregister()
    push_pub.unregister()
    with open(stats_file) as f:
        stats = yaml.safe_load(f)
    return ok, [s.key() for s in part.samples], stats, sent.get('n')


class ForeignTest(unittest.TestCase):
    def test_foreign_messages_change_nothing(self):
        me = rospy.get_name()
        rospy.set_param('/multirotor_sim', {
            'noise': True, 'noise_seed': 7, 'stop_after': 1.0,
            'vehicles': [{'name': 'hex', 'urdf': URDF, 'initial_position': [0, 0, 1],
                          'initial_rotor_speeds': 'hover',
                          'participants': [
                              {'name': 'controller', 'topic': 'motor_speed/command', 'node': me, 'required': True},
                              {'name': 'observer', 'topic': 'wrench/estimate', 'node': me, 'required': False}]}]})
        with tempfile.TemporaryDirectory() as tmp:
            ok_a, a, stats_a, _ = run_once(os.path.join(tmp, 'clean.yaml'), intruder=False)
            ok_b, b, stats_b, sent = run_once(os.path.join(tmp, 'attacked.yaml'), intruder=True)
        self.assertTrue(ok_a and ok_b, 'a simulator run failed')
        by_topic = stats_b['rejected_by_topic']
        print('[foreign] clean run %d states, attacked run %d states; intruder sent %s messages; rejected: %d '
              '(requirement: all %d), by topic %s; lockstep timeouts %d / %d; final p clean %s attacked %s' %
              (len(a), len(b), sent, stats_b['rejected_messages'], N_FOREIGN, by_topic, stats_a['lockstep_timeouts'],
               stats_b['lockstep_timeouts'], a[-1][1] if a else None, b[-1][1] if b else None))
        self.assertEqual(sent, N_FOREIGN)
        self.assertEqual(stats_a['rejected_messages'], 0)
        self.assertEqual(stats_b['rejected_messages'], N_FOREIGN)
        # Kinds 0-5 of 8 are commands, 6-7 observer answers; all rejected as foreign (checked first).
        n_commands = sum(1 for i in range(N_FOREIGN) if i % 8 < 6)
        self.assertEqual(by_topic['hex/motor_speed/command']['foreign'], n_commands)
        self.assertEqual(by_topic['hex/wrench/estimate']['foreign'], N_FOREIGN - n_commands)
        self.assertEqual(stats_a['lockstep_timeouts'], 0)
        self.assertEqual(stats_b['lockstep_timeouts'], 0)
        self.assertEqual(len(a), 500)  # t = 0 .. 0.998 s
        self.assertEqual(len(a), len(b))
        moved = math.sqrt(sum((x - y) ** 2 for x, y in zip(a[-1][1], a[0][1])))
        self.assertGreater(moved, 0.005)  # the scenario does something
        for i, (x, y) in enumerate(zip(a, b)):
            self.assertEqual(x, y, 'state %d differs' % i)


if __name__ == '__main__':
    rospy.init_node('sim_foreign_test')
    rostest.rosrun('aerial_phri', 'sim_foreign', ForeignTest)
