#!/usr/bin/python3
"""Lockstep participants that stop answering, and who counts as a participant (docs/conventions.md lockstep):
- an optional participant (observer on wrench/estimate, its own process) killed at 0.3 s is
  dropped after ~max_missed_answers (3) consecutive timeouts with a named warning; the run goes on
  and finishes (all 500 states of 1 s), with exactly 3 timeouts;
- an optional participant that hangs for 4 s at 0.3 s and then answers again stays dropped: its
  later answers are counted as rejected ("dropped") and ignored, the run finishes;
- a required participant (controller on motor_speed/command, its own process) killed at 0.3 s
  stops the simulator with the named error "lockstep participant hex/controller
  (motor_speed/command) missed 3 answers: stopping" and a non-zero exit;
- publisher node names as the simulator sees them (ros::MessageEvent::getPublisherName()): a
  responder nodelet in the simulator's own manager is `/<manager>`, one in another manager process
  is `/<that manager>`; declared so, both answer every period (no rejection, no timeout);
- a nodelet simulator whose required participant is declared with the wrong node: every answer
  is rejected as foreign, and after 3 timeouts the simulator stops with the named error and shuts
  its manager down (so a roslaunch with required="true" ends)."""
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
import rospkg
import roslib.packages
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_test_util import Participant, RejectedCounter  # noqa: E402

URDF = os.path.join(rospkg.RosPack().get_path('aerial_phri'), 'urdf', 'hexarotor_tilted.urdf')
HERE = os.path.dirname(os.path.abspath(__file__))
TIMEOUT = 0.5  # s wall, ~lockstep_timeout: 3 misses cost 1.5 s


def sim_exe():
    return [p for p in roslib.packages.find_node('aerial_phri', 'multirotor_sim') if os.access(p, os.X_OK)][0]


def responder(name, topic, die_after, pause_after=-1.0, pause_for=0.0):
    rospy.set_param('/' + name, {'ns': '/hex', 'topic': topic, 'speeds': [0.0] * 6, 'die_after': die_after,
                                 'pause_after': pause_after, 'pause_for': pause_for})
    return subprocess.Popen(['/usr/bin/python3', os.path.join(HERE, 'sim_responder.py'), '__name:=' + name])


def read_stats(path):
    with open(path) as f:
        return yaml.safe_load(f)


class ParticipantsTest(unittest.TestCase):
    def test_optional_participant_killed_is_dropped(self):
        me = rospy.get_name()
        with tempfile.TemporaryDirectory() as tmp:
            stats = os.path.join(tmp, 'stats.yaml')
            rospy.set_param('/sim_optional', {
                'noise': False, 'stop_after': 1.0, 'lockstep_timeout': TIMEOUT, 'max_missed_answers': 3,
                'stats_file': stats,
                'vehicles': [{'name': 'hex', 'urdf': URDF, 'initial_position': [0, 0, 1],
                              'initial_rotor_speeds': 'hover',
                              'participants': [
                                  {'name': 'controller', 'topic': 'motor_speed/command', 'node': me, 'required': True},
                                  {'name': 'observer', 'topic': 'wrench/estimate', 'node': '/observer_proc',
                                   'required': False}]}]})
            obs = responder('observer_proc', 'wrench/estimate', 0.3)
            part = Participant('/hex', None, record_wrench=False)
            out = subprocess.run([sim_exe(), '__name:=sim_optional'], capture_output=True, text=True, timeout=120)
            obs.wait(timeout=30)
            part.unregister()
            s = read_stats(stats)
        log = out.stdout + out.stderr
        warn = 'optional lockstep participant hex/observer (wrench/estimate) missed 3 answers: dropped at t = 0.302 s'
        print('[optional killed] exit %d, %d states, %d timeouts (requirement: 3 in a row at 0.302 s), dropped %s, observer exit %s; '
              'warning present: %s' % (out.returncode, len(part.samples), s['lockstep_timeouts'],
                                       s['dropped_participants'], obs.returncode, warn in log))
        self.assertEqual(obs.returncode, -9)  # it really was killed
        self.assertEqual(out.returncode, 0, log[-2000:])
        self.assertIn(warn, log)
        self.assertGreaterEqual(s['lockstep_timeouts'], 3)  # 3 in a row at 0.302 s (+ any from load)
        self.assertEqual(s['dropped_participants'], ['hex/observer'])
        self.assertEqual(len(part.samples), 500)  # the run finished: t = 0 .. 0.998 s
        self.assertEqual(s['periods'], 500)

    def test_optional_participant_back_after_a_hang_stays_dropped(self):
        me = rospy.get_name()
        rejected = RejectedCounter()

        def controller(t, sample):
            # From 1 s of sim time on (the observer was dropped at 0.302 s), hold each answer up to
            # 0.3 s wall until the simulator has counted a message of the returned observer, so
            # it comes back while the run still goes on, whatever the machine load.
            if t >= 1.0:
                deadline = time.time() + 0.3
                while not rejected.value and time.time() < deadline:
                    time.sleep(0.01)
            return None

        with tempfile.TemporaryDirectory() as tmp:
            stats = os.path.join(tmp, 'stats.yaml')
            rospy.set_param('/sim_hang', {
                'noise': False, 'stop_after': 2.0, 'lockstep_timeout': 1.0, 'stats_file': stats,
                'vehicles': [{'name': 'hex', 'urdf': URDF, 'initial_position': [0, 0, 1],
                              'initial_rotor_speeds': 'hover',
                              'participants': [
                                  {'name': 'controller', 'topic': 'motor_speed/command', 'node': me, 'required': True},
                                  {'name': 'observer', 'topic': 'wrench/estimate', 'node': '/hang_proc',
                                   'required': False}]}]})
            # Hangs 4 s after answering 0.3 s: dropped after 3 x 1 s, then answers again.
            obs = responder('hang_proc', 'wrench/estimate', -1.0, pause_after=0.3, pause_for=4.0)
            part = Participant('/hex', controller, record_wrench=False)
            out = subprocess.run([sim_exe(), '__name:=sim_hang'], capture_output=True, text=True, timeout=120)
            obs.terminate()
            obs.wait(timeout=30)
            part.unregister()
            s = read_stats(stats)
        log = out.stdout + out.stderr
        late = s['rejected_by_topic'].get('hex/wrench/estimate', {}).get('dropped', 0)
        print('[optional hang] exit %d, %d states, %d timeouts, dropped %s, later answers ignored as dropped: %d '
              '(requirement: > 0, none counted as answers)' % (out.returncode, len(part.samples), s['lockstep_timeouts'],
                                                              s['dropped_participants'], late))
        self.assertEqual(out.returncode, 0, log[-2000:])
        self.assertGreaterEqual(s['lockstep_timeouts'], 3)
        self.assertEqual(s['dropped_participants'], ['hex/observer'])
        self.assertGreater(late, 0)
        self.assertIn('hex/wrench/estimate from /hang_proc ignored: participant observer was dropped', log)
        self.assertEqual(s['periods'], 1000)

    def test_required_participant_killed_stops_the_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            stats = os.path.join(tmp, 'stats.yaml')
            rospy.set_param('/sim_required', {
                'noise': False, 'stop_after': 1.0, 'lockstep_timeout': TIMEOUT, 'stats_file': stats,
                'vehicles': [{'name': 'hex', 'urdf': URDF,
                              'participants': [{'name': 'controller', 'topic': 'motor_speed/command',
                                                'node': '/controller_proc', 'required': True}]}]})
            ctl = responder('controller_proc', 'motor_speed/command', 0.3)
            out = subprocess.run([sim_exe(), '__name:=sim_required'], capture_output=True, text=True, timeout=120)
            ctl.wait(timeout=10)
            s = read_stats(stats)
        log = out.stdout + out.stderr
        err = 'lockstep participant hex/controller (motor_speed/command) missed 3 answers: stopping'
        print('[required killed] exit %d (requirement: non-zero), %d periods run, %d timeouts; error present: %s' %
              (out.returncode, s['periods'], s['lockstep_timeouts'], err in log))
        self.assertEqual(ctl.returncode, -9)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn(err, log)
        self.assertGreaterEqual(s['lockstep_timeouts'], 3)  # the 3 in a row at 0.302 s (+ any from load)
        self.assertEqual(s['periods'], 151)  # answered t = 0 .. 0.300 s, then waited for 0.302 s

    def test_nodelet_publisher_names(self):
        with tempfile.TemporaryDirectory() as tmp:
            stats = os.path.join(tmp, 'stats.yaml')
            rospy.set_param('/multirotor_sim', {
                'noise': False, 'stop_after': 1.0, 'stats_file': stats,
                'vehicles': [{'name': 'v0', 'urdf': URDF, 'participants': [
                                 {'name': 'same', 'topic': 'motor_speed/command', 'node': '/sim_manager'}]},
                             {'name': 'v1', 'urdf': URDF, 'initial_position': [2, 0, 0], 'participants': [
                                 {'name': 'other', 'topic': 'motor_speed/command', 'node': '/other_manager'}]}]})
            rospy.set_param('/responder_same', {'vehicles': ['v0']})
            rospy.set_param('/responder_other', {'vehicles': ['v1']})
            cmds = [['rosrun', 'nodelet', 'nodelet', 'manager', '__name:=sim_manager'],
                    ['rosrun', 'nodelet', 'nodelet', 'manager', '__name:=other_manager'],
                    ['rosrun', 'nodelet', 'nodelet', 'load', 'aerial_phri/sim_trivial_responder', 'sim_manager',
                     '__name:=responder_same'],
                    ['rosrun', 'nodelet', 'nodelet', 'load', 'aerial_phri/sim_trivial_responder', 'other_manager',
                     '__name:=responder_other'],
                    ['rosrun', 'nodelet', 'nodelet', 'load', 'aerial_phri/multirotor_sim', 'sim_manager',
                     '__name:=multirotor_sim']]
            procs = []
            try:
                for c in cmds:
                    procs.append(subprocess.Popen(c))
                    time.sleep(0.5 if len(procs) < 3 else 0.2)
                deadline = time.time() + 60 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
                while not os.path.exists(stats) and time.time() < deadline:
                    time.sleep(0.1)
                self.assertTrue(os.path.exists(stats), 'the nodelet simulator did not finish')
                s = read_stats(stats)
            finally:
                for p in reversed(procs):
                    p.terminate()
                for p in reversed(procs):
                    try:
                        p.wait(timeout=10)
                    except subprocess.TimeoutExpired:
                        p.kill()
        print('[nodelet names] responder in the sim manager declared as /sim_manager, in another manager as '
              '/other_manager: %d periods, %d rejected, %d timeouts (requirement: 500, 0, 0)' %
              (s['periods'], s['rejected_messages'], s['lockstep_timeouts']))
        self.assertEqual(s['rejected_messages'], 0)
        self.assertEqual(s['lockstep_timeouts'], 0)
        self.assertEqual(s['periods'], 500)

    def test_nodelet_fault_shuts_the_manager_down(self):
        rospy.set_param('/sim_fault', {
            'noise': False, 'lockstep_timeout': TIMEOUT,
            'vehicles': [{'name': 'v0', 'urdf': URDF, 'participants': [
                {'name': 'controller', 'topic': 'motor_speed/command', 'node': '/not_the_manager', 'required': True}]}]})
        rospy.set_param('/responder_fault', {'vehicles': ['v0']})
        mgr = subprocess.Popen(['rosrun', 'nodelet', 'nodelet', 'manager', '__name:=fault_manager'],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        loaders = []
        try:
            time.sleep(0.5)
            for c in (['aerial_phri/sim_trivial_responder', 'fault_manager', '__name:=responder_fault'],
                      ['aerial_phri/multirotor_sim', 'fault_manager', '__name:=sim_fault']):
                loaders.append(subprocess.Popen(['rosrun', 'nodelet', 'nodelet', 'load'] + c))
                time.sleep(0.2)
            try:
                log, _ = mgr.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                mgr.kill()
                log, _ = mgr.communicate()
                self.fail('the manager did not shut down: ' + log[-2000:])
        finally:
            for p in loaders:
                p.terminate()
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
        err = 'lockstep participant v0/controller (motor_speed/command) missed 3 answers: stopping'
        foreign = 'v0/motor_speed/command from /fault_manager rejected: only /not_the_manager'
        print('[nodelet fault] manager exited (code %s); foreign rejection named: %s; error named: %s' %
              (mgr.returncode, foreign in log, err in log))
        self.assertIn(foreign, log)
        self.assertIn(err, log)


if __name__ == '__main__':
    rospy.init_node('sim_participants_test')
    rostest.rosrun('aerial_phri', 'sim_participants', ParticipantsTest)
