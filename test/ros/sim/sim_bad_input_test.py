#!/usr/bin/python3
"""Bad input never crashes the simulator and never moves the vehicle: NaN, wrong-count and
negative rotor commands from the participant itself, stamped t_k just before its real answer, are
rejected and counted and do not take the answer's slot (the hover answer acts, no lockstep
timeout); an over-limit one is clamped; pushes with NaN, an unknown frame, absurd magnitudes, negative duration or a far point
and bad hand poses are rejected. The hovering vehicle stays within 1 cm and wrench/true stays 0.
An invalid configuration fails at start-up with a message naming the parameter."""
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
import rospkg
import roslib.packages
from geometry_msgs.msg import PoseStamped

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_test_util import Participant, RejectedCounter, TimeoutCounter, norm  # noqa: E402
from aerial_phri.msg import Push, RotorSpeeds  # noqa: E402  (after sim_test_util: message path)

NAN = float('nan')
URDF = os.path.join(rospkg.RosPack().get_path('aerial_phri'), 'urdf', 'hexarotor_tilted.urdf')


def push(frame='world', f=(0, 0, 0), tq=(0, 0, 0), pt=(0, 0, 0), d=0.0):
    p = Push()
    p.header.frame_id = frame
    p.force.x, p.force.y, p.force.z = f
    p.torque.x, p.torque.y, p.torque.z = tq
    p.point.x, p.point.y, p.point.z = pt
    p.duration = d
    return p


class BadInputTest(unittest.TestCase):
    def test_bad_input_is_rejected(self):
        timeouts = TimeoutCounter()
        rejected = RejectedCounter()
        sent_bad = {'n': 0}
        push_pub = rospy.Publisher('/hex/push', Push, queue_size=20)
        hand_pub = rospy.Publisher('/hex/hand/pose', PoseStamped, queue_size=20)
        hover = {}

        def policy(t, s):
            if t == 0.0 and 'w' not in hover:
                hover['w'] = list(s.rotors)
                deadline = time.time() + 10.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
                while (push_pub.get_num_connections() == 0 or hand_pub.get_num_connections() == 0) and time.time() < deadline:
                    time.sleep(0.01)
                for p in (push(f=(NAN, 0, 0), d=1.0), push(frame='map', f=(1, 0, 0), d=1.0),
                          push(f=(1e6, 0, 0), d=1.0), push(tq=(0, 0, 1e5), d=1.0),
                          push(f=(1, 0, 0), d=-1.0), push(f=(1, 0, 0), pt=(100, 0, 0), d=1.0),
                          push(f=(1, 0, 0), pt=(0, NAN, 0), d=1.0), push(f=(1, 0, 0), d=float('inf'))):
                    push_pub.publish(p)
                h = PoseStamped()
                h.header.frame_id = 'map'
                h.pose.orientation.w = 1.0
                hand_pub.publish(h)
                h2 = PoseStamped()
                h2.header.frame_id = 'world'  # zero quaternion
                hand_pub.publish(h2)
                time.sleep(0.3)
            w = list(hover['w'])
            bad = list(hover['w'])
            if 0.1 <= t < 0.2:
                bad[2] = NAN
            elif 0.2 <= t < 0.3:
                bad = bad[:5]
            elif 0.3 <= t < 0.4:
                bad[0] = -100.0
            elif 0.4 <= t < 0.402:
                w[1] = 1e4  # over omega_max: valid, the answer, clamped for one period
            if 0.1 <= t < 0.4 and s.t not in seen:  # once per stamp (not again on a republish)
                seen.add(s.t)
                cmd = RotorSpeeds()
                cmd.header.stamp = rospy.Time(0, s.t)
                cmd.angular_velocities = bad
                part.pub.publish(cmd)  # invalid, stamped t_k, before the real answer
                sent_bad['n'] += 1
            return w

        seen = set()
        part = Participant('/hex', policy)
        self.assertTrue(part.wait_until(1.0), 'sim did not reach 1 s: it stalled or crashed')
        time.sleep(0.5)  # the latched count of the last period arrives
        # Up to the clamped command every bad input was rejected: exact hover, no wrench at all.
        worst = max(norm([a - b for a, b in zip(s.p, (0, 0, 1))]) for s in part.samples if s.t <= 0.4e9)
        worst_wrench = max(norm(s.wrench) for s in part.samples if s.t <= 1e9 and s.wrench is not None)
        clamped = part.at(0.406).rotors[1]
        worst_late = max(norm([a - b for a, b in zip(s.p, (0, 0, 1))]) for s in part.samples if s.t <= 1e9)
        print('[bad input] worst deviation to 0.4 s %.3g m (to 1 s, after one clamped command: %.3g m), '
              'worst |wrench/true| %.3g, rotor 1 after the 1e4 rad/s command %.1f rad/s' %
              (worst, worst_late, worst_wrench, clamped))
        self.assertLess(worst, 1e-6)
        self.assertEqual(worst_wrench, 0.0)
        self.assertEqual(part.at(0.398).rotors, hover['w'])  # rejected commands changed nothing
        self.assertGreater(clamped, hover['w'][1] + 1.0)  # the over-limit one acted, clamped:
        self.assertLess(clamped, 754.0)                     # below omega_max (754 rad/s)
        self.assertLess(worst_late, 0.05)
        self.assertEqual(timeouts.value, 0)
        # Every bad command (about 150: one per period from 0.1 to 0.4 s), push (8) and hand pose (2)
        # was counted on /sim/rejected_messages.
        print('[bad input] sent %d bad commands + 8 pushes + 2 hand poses; /sim/rejected_messages %s\n%s' %
              (sent_bad['n'], rejected.value, rejected.by_topic))
        self.assertGreaterEqual(sent_bad['n'], 149)
        self.assertEqual(rejected.value, sent_bad['n'] + 10)

    def test_invalid_config_fails_at_startup(self):
        exe = [p for p in roslib.packages.find_node('aerial_phri', 'multirotor_sim') if os.access(p, os.X_OK)][0]
        cases = [({'physics_rate': 750.0}, 'physics_rate'),
                 ({'vehicles': [{'name': 'x', 'urdf': '/nonexistent.urdf'}]}, 'urdf'),
                 ({'vehicles': [{'name': 'x', 'urdf': URDF, 'initial_rotor_speeds': [1, 2]}]}, 'initial_rotor_speeds'),
                 ({'gravity': -1.0}, 'gravity'),
                 ({'max_missed_answers': 0}, 'max_missed_answers'),
                 ({'max_missed_answers': 'three'}, 'max_missed_answers must be an integer'),
                 ({'command_timeout': -0.1}, 'command_timeout'),
                 ({'command_timeout_speed': float('nan')}, 'command_timeout_speed'),
                 ({'command_delay': 0.5, 'max_queued_commands': 100}, 'max_queued_commands'),
                 ({'vehicles': [{'name': 'x', 'urdf': URDF, 'participants': [
                     {'name': 'c', 'topic': 'motor_speed/command', 'node': 'flight_manager'}]}]}, 'participants[0]/node'),
                 ({'vehicles': [{'name': 'x', 'urdf': URDF, 'participants': [
                     {'name': 'c', 'topic': 'motor_speed/command', 'required': 'yes'}]}]}, 'participants[0]/required'),
                 ({'vehicles': [{'name': 'x', 'urdf': URDF, 'participants': [
                     {'name': 'c', 'topic': 'motor_speed/command'},
                     {'name': 'd', 'topic': 'motor_speed/command'}]}]}, 'participants[1]/topic'),
                 # Paced lockstep and the push rules (issue 16).
                 ({'real_time_factor': -1.0}, 'real_time_factor must be in [0, 1000]'),
                 ({'lockstep': False, 'real_time_factor': 2.0}, 'real_time_factor = 2.000000 needs ~lockstep true'),
                 ({'push': {'max_force': 500.0}}, 'push/max_force is per vehicle'),
                 ({'push': {'max_force_per_weight': 0.0}}, 'push/max_force_per_weight must be > 0'),
                 ({'push': {'contact_stroke': -0.5}}, 'push/contact_stroke must be >= 0'),
                 ({'vehicles': [{'name': 'x', 'urdf': URDF, 'push': {'max_forc': 1.0}}]},
                  '(x)/push/max_forc is not a push setting'),
                 ({'vehicles': [{'name': 'x', 'urdf': URDF, 'push': {'max_force': -1.0}}]},
                  '(x)/push/max_force must be > 0')]
        for i, (params, word) in enumerate(cases):
            name = 'bad_sim_%d' % i
            full = {'vehicles': [{'name': 'x', 'urdf': URDF}]}
            full.update(params)
            rospy.set_param('/' + name, full)
            out = subprocess.run([exe, '__name:=' + name], capture_output=True, text=True, timeout=30)
            print('[invalid config %d] exit %d: %s' % (i, out.returncode, (out.stdout + out.stderr).strip()[-200:]))
            self.assertNotEqual(out.returncode, 0, params)
            self.assertIn(word, out.stdout + out.stderr)


if __name__ == '__main__':
    rospy.init_node('sim_bad_input_test')
    rostest.rosrun('aerial_phri', 'sim_bad_input', BadInputTest)
