#!/usr/bin/env python3
"""mavlink_bridge with MAVLink 2 signing (mavlink.io/en/guide/message_signing.html) against a
pymavlink fake board that signs its frames and checks the bridge's.

  1. A key file readable by group or others, or of the wrong size, stops the node naming
     ~signing/key_file.
  2. With the key: every frame the bridge sends (HEARTBEAT, COMMAND_LONG, commands) carries a
     signature pymavlink accepts (SHA-256 of key + frame, timestamps monotonic); the board's
     signed states come through and a stand-in controller's commands reach the board.
  3. Unsigned, forged (another key), replayed (captured signed frames sent again) and too old (a
     new stream one and a half minutes behind) frames are counted (rx_unsigned, rx_forged,
     rx_replayed) and dropped: none of their states is published; the loop keeps running.
  4. The closed loop flies signed: bridge_closed_loop.test's hexarotor hover with the bridge
     signing and requiring signatures, a pymavlink relay signing the board emulator's frames
     (signed_closed_loop.launch), within the same bounds (1.5 x the direct run's).
Run by `mavlink_python` (the pinned pymavlink venv, which also sees Debian's rospy).
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from aerial_phri.msg import RotorSpeeds
from nav_msgs.msg import Odometry
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fake_board import FakeBoard, setup_signing, signing_timestamp_now  # noqa: E402
import aerial_phri_mavlink as mav  # noqa: E402

NAN = float('nan')
KEY = bytes(range(1, 33))
BOARD_PORT, BRIDGE_PORT = 24690, 24650
N_BAD = 60


def status_dict(text):
    return dict(kv.split('=', 1) for kv in text.split())


def bridge_executable():
    # roslaunch's lookup (catkin workspaces, then the package): rosrun skips anything below
    # <package>/build/, which is where a colcon build's devel space lives.
    import roslib.packages
    return roslib.packages.find_node('aerial_phri', 'mavlink_bridge')[0]


def wait_for(pred, timeout, what):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        r = pred()
        if r:
            return r
        time.sleep(0.01)
    raise AssertionError('timed out waiting for ' + what)


def odometry(link, usec, north):
    return link.odometry_encode(usec, 1, 12, north, 0, -1, [1, 0, 0, 0], 0, 0, 0, 0, 0, 0,
                                [NAN] + [0.0] * 20, [NAN] + [0.0] * 20)


def bridge_params(name, key_file):
    rospy.set_param(name, {
        'udp': {'bind_address': '127.0.0.1', 'bind_port': BRIDGE_PORT, 'remote_address': '127.0.0.1',
                'remote_port': BOARD_PORT},
        'command_level': 'motor', 'rotor_count': 6,
        'thrust_curve': {'omega_max': 754.0, 'model_factor': 0.5},
        'command_max_age': 2.0,
        'signing': {'key_file': key_file},
        'streams': {'rates': {'ODOMETRY': 200.0}},
    })


class SigningTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('bridge_wire_signing_test')
        cls.dir = tempfile.mkdtemp()
        cls.key_file = os.path.join(cls.dir, 'mavlink.key')
        with open(cls.key_file, 'w') as f:  # hex form
            f.write(KEY.hex() + '\n')
        os.chmod(cls.key_file, 0o600)
        cls.odom, cls.status = [], None
        cls.lock = threading.Lock()
        rospy.Subscriber('/sig/odometry', Odometry, cls._odom, queue_size=1000)
        rospy.Subscriber('/sig/mavlink_bridge/status', String, cls._status, queue_size=10)
        cls.cmd_pub = rospy.Publisher('/sig/motor_speed/command', RotorSpeeds, queue_size=100)
        cls.bridge = None

    @classmethod
    def tearDownClass(cls):
        if cls.bridge is not None:
            cls.bridge.terminate()
            cls.bridge.wait(10)
        shutil.rmtree(cls.dir, ignore_errors=True)

    @classmethod
    def _odom(cls, msg):
        with cls.lock:
            cls.odom.append(msg)
        cmd = RotorSpeeds()  # a stand-in controller: answers every state
        cmd.header.stamp = msg.header.stamp
        cmd.angular_velocities = [300.0] * 6
        cls.cmd_pub.publish(cmd)

    @classmethod
    def _status(cls, msg):
        with cls.lock:
            cls.status = (time.monotonic(), status_dict(msg.data))

    def fresh_status(self):
        t0 = time.monotonic()

        def fresh():
            with self.lock:
                return self.status[1] if self.status and self.status[0] > t0 else None
        return wait_for(fresh, 3.0, 'a fresh status')

    def test_1_bad_key_files_stop_the_node(self):
        cases = []
        loose = os.path.join(self.dir, 'loose.key')
        with open(loose, 'w') as f:
            f.write(KEY.hex())
        os.chmod(loose, 0o644)
        cases.append((loose, "is accessible by group or others (mode 0644): a signing key must be private"))
        short = os.path.join(self.dir, 'short.key')
        with open(short, 'w') as f:
            f.write('abcd')
        os.chmod(short, 0o600)
        cases.append((short, 'must hold the 32-byte key as 32 raw bytes or 64 hex digits; it holds 4 bytes'))
        cases.append((os.path.join(self.dir, 'missing.key'), 'cannot be read'))
        for i, (path, expected) in enumerate(cases):
            name = '/bad_signing_%d' % i
            bridge_params(name, path)
            rospy.set_param(name + '/udp/bind_port', 24659)
            r = subprocess.run([bridge_executable(), '__name:=' + name[1:]],
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("%s/signing/key_file = '%s' %s" % (name, path, expected), r.stderr)
        print('key files: mode 0644, 4 bytes, missing -> refused at start-up naming ~signing/key_file')

    def test_2_signed_loop_and_bad_frames_dropped(self):
        bridge_params('/sig/mavlink_bridge', self.key_file)
        board = FakeBoard(BOARD_PORT, BRIDGE_PORT)
        try:
            board.setup_signing(KEY)
            board.command_ack = mav.MAV_RESULT_ACCEPTED
            type(self).bridge = subprocess.Popen([bridge_executable(), '__ns:=/sig',
                                                  '__name:=mavlink_bridge'])
            state = [0]

            def good(usec):
                state[0] += 1
                return odometry(board.tx, usec, 1.0)
            board.odometry = good
            wait_for(lambda: len(board.messages('SET_ACTUATOR_CONTROL_TARGET')) >= 50, 20.0, 'signed commands')
            s0 = self.fresh_status()
            self.assertEqual(s0['signing'], '1')
            self.assertEqual(s0['link'], 'healthy')
            # The bridge's frames: all signed with the key (pymavlink checked each).
            sig = board.rx.signing
            self.assertEqual(board.rx_errors, 0)
            self.assertGreater(sig.goodsig_count, 50)
            self.assertEqual(sig.badsig_count, 0)
            self.assertEqual(len(board.messages('COMMAND_LONG')), 1)
            self.assertEqual(int(s0['streams_accepted']), 1)

            # Bad frames, each with a state the bridge must not publish (north 7, 8, 9, 10 m).
            unsigned = mav.MAVLink(None, srcSystem=1, srcComponent=1)
            forger = mav.MAVLink(None, srcSystem=1, srcComponent=1)
            setup_signing(forger, bytes(32 - i for i in range(32)))
            old = mav.MAVLink(None, srcSystem=1, srcComponent=1)
            setup_signing(old, KEY, link_id=7, initial_timestamp=signing_timestamp_now() - 90 * 100000)
            replay = [board.send(odometry(board.tx, board.usec(), 10.0)) for _ in range(N_BAD)]
            time.sleep(0.1)
            for i in range(N_BAD):
                board.send_raw(odometry(unsigned, board.usec(), 7.0).pack(unsigned))
                board.send_raw(odometry(forger, board.usec(), 8.0).pack(forger))
                board.send_raw(odometry(old, board.usec(), 9.0).pack(old))
                board.send_raw(replay[i])
                if i % 10 == 0:
                    time.sleep(0.005)
            time.sleep(0.5)
            s1 = self.fresh_status()
            d = {k: int(s1[k]) - int(s0[k]) for k in ('rx_unsigned', 'rx_forged', 'rx_replayed')}
            print('signing: %d unsigned, %d forged, %d too old + %d replayed sent -> rx_unsigned %d, '
                  'rx_forged %d, rx_replayed %d; bridge frames checked by pymavlink: %d good, %d bad'
                  % (N_BAD, N_BAD, N_BAD, N_BAD, d['rx_unsigned'], d['rx_forged'], d['rx_replayed'],
                     sig.goodsig_count, sig.badsig_count))
            self.assertEqual(d['rx_unsigned'], N_BAD)
            self.assertEqual(d['rx_forged'], N_BAD)
            self.assertEqual(d['rx_replayed'], 2 * N_BAD)  # replayed + too old
            with self.lock:
                norths = set(round(o.pose.pose.position.y, 3) for o in self.odom)
            self.assertIn(10.0, norths)  # the first sending of the replayed frames was valid
            for bad in (7.0, 8.0, 9.0):
                self.assertNotIn(bad, norths)
            # The loop still runs: signed states in, commands out, link healthy.
            t = time.monotonic()
            wait_for(lambda: len(board.messages('SET_ACTUATOR_CONTROL_TARGET', t)) >= 50, 10.0, 'commands after')
            self.assertEqual(self.fresh_status()['link'], 'healthy')
            self.assertEqual(sig.badsig_count, 0)
        finally:
            board.close()

    def test_3_signed_closed_loop_flies(self):
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'control'))
        from flight_test import Recorder, dist, quat_angle, rms  # noqa: E402
        from rosgraph_msgs.msg import Clock
        end_time, direct = 20.0, {'rms': 0.01, 'max': 0.02, 'att_rms': 0.02}  # as bridge_closed_loop_test.py
        clock = [0.0]
        rospy.Subscriber('/clock', Clock, lambda m: clock.__setitem__(0, m.clock.to_sec()), queue_size=10)
        status, relay = {}, {}
        rospy.Subscriber('/hex/mavlink_bridge/status', String,
                         lambda m: status.update(kv.split('=', 1) for kv in m.data.split()), queue_size=10)
        rospy.Subscriber('/signing_relay/status', String,
                         lambda m: relay.update(kv.split('=', 1) for kv in m.data.split()), queue_size=10)
        rec = Recorder('/hex')
        here = os.path.dirname(os.path.abspath(__file__))
        launch = subprocess.Popen(['roslaunch', os.path.join(here, 'signed_closed_loop.launch'),
                                   'key_file:=' + self.key_file], start_new_session=True)
        try:
            wall0 = time.time()
            while clock[0] < end_time + 0.5 and time.time() - wall0 < 150 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")) and launch.poll() is None:
                time.sleep(0.05)
            self.assertIsNone(launch.poll(), 'the signed closed loop launch ended early')
            time.sleep(0.6)
        finally:
            os.killpg(launch.pid, signal.SIGINT)
            try:
                launch.wait(20)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
        s = [x for x in rec.samples() if 6.0 <= x[0] <= end_time]
        e = [dist(x[1], x[4]) for x in s]
        a = [quat_angle(x[2], x[5]) for x in s]
        print('signed closed loop: %d states from 6 s to %.0f s (%.1f s wall); position error RMS %.2f mm '
              '(limit %.1f mm), max %.2f mm (limit %.1f mm); attitude error RMS %.4f rad (limit %.3f rad); '
              'lockstep republishes %d (start-up); relay: %s; bridge: rx_unsigned %s rx_forged %s rx_replayed %s '
              'tx_commands %s' % (len(s), end_time, time.time() - wall0, 1e3 * rms(e), 1.5e3 * direct['rms'],
                 1e3 * max(e) if e else float('nan'), 1.5e3 * direct['max'], rms(a), 1.5 * direct['att_rms'],
                 rec.timeouts, ' '.join('%s=%s' % kv for kv in sorted(relay.items())), status.get('rx_unsigned'),
                 status.get('rx_forged'), status.get('rx_replayed'), status.get('tx_commands')))
        self.assertGreater(len(s), 0.4 * (end_time - 6.0) * 500)
        self.assertLess(rms(e), 1.5 * direct['rms'])
        self.assertLess(max(e), 1.5 * direct['max'])
        self.assertLess(rms(a), 1.5 * direct['att_rms'])
        self.assertEqual(status.get('signing'), '1')
        self.assertEqual(int(status.get('rx_unsigned', -1)) + int(status.get('rx_forged', -1)) +
                         int(status.get('rx_replayed', -1)), 0)
        self.assertGreater(int(status.get('tx_commands', 0)), 0.8 * end_time * 500)
        self.assertEqual(int(relay.get('bridge_bad', -1)), 0)
        self.assertGreater(int(relay.get('bridge_good', 0)), 0.8 * end_time * 500)


if __name__ == '__main__':
    rostest.rosrun('aerial_phri', 'bridge_wire_signing', SigningTest)
