#!/usr/bin/python3
"""Attitude level through the wire (bridge_attitude_*.test): the controller's command/attitude_thrust
-> mavlink_bridge (command_level attitude) -> SET_ATTITUDE_TARGET over UDP -> board_emulator's
PX4-shaped attitude P, rate PID and allocation (include/aerial_phri/board/) -> simulator, in
lockstep (the emulator is the simulator's participant; this test's recorder too, so no state is
lost). Requirement (issue "Real boards"): within 1.5x of the direct simulator run's error bounds.

The direct run is measured here, not quoted: aerial_phri_batch (which reproduces the lockstep ROS
run bit for bit, test/ros/batch/batch_reproduces_ros.test) flies the same vehicle, law, timeline,
model scale (0.9) and noise model directly (controller -> rotor speeds -> simulator). Both runs
are scored by the same code on the odometry as published (noise included):
  position error |p - p_ref| from t_from: RMS and max;
  attitude error (geodesic angle to the timeline's attitude) during holds (from 1.5 s after each
  attitude command to the next, from t_from): RMS and max;
  reorient only: per attitude step, the time to 90 % of the Euler-angle change.
Each wire figure is asserted <= 1.5 x the direct figure (the requirement) and <= the figure
measured at this commit plus a margin (~asserted, so a regression fails first); both printed.
Parameters: ~sim_ns, ~ns, ~vehicle, ~law, ~timeline, ~end_time, ~t_from, ~pkg, ~asserted (dict)."""
import csv
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import roslib.packages
import rospy
import rostest
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import String, UInt64
from trajectory_msgs.msg import MultiDOFJointTrajectory

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'control'))
from flight_test import dist, quat_angle, rms, rpy  # noqa: E402

PERIOD = 0.002  # s, the control period (500 Hz)


def quat_from_rpy(r, p, y):
    """(x, y, z, w) of R = Rz(y) Ry(p) Rx(r) (Z-Y-X, the timelines' rpy)."""
    cr, sr, cp, sp, cy, sy = (math.cos(r / 2), math.sin(r / 2), math.cos(p / 2), math.sin(p / 2),
                              math.cos(y / 2), math.sin(y / 2))
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def attitude_events(timeline_path, end_time):
    """[(t, (roll, pitch, yaw))] of the timeline's attitude commands (with the start at 0)."""
    import yaml
    with open(timeline_path) as f:
        tl = yaml.safe_load(f)
    out = [(0.0, tuple(tl.get('start', {}).get('rpy', [0, 0, 0])))]
    for e in tl.get('events', []):
        if 'rpy' in e and e['t'] < end_time:
            out.append((float(e['t']), tuple(e['rpy'])))
    return out


def score(samples, events, t_from, end_time, reorient):
    """samples: sorted (t, p, q, p_ref); q as (x, y, z, w). Returns the figures (dict)."""
    s = [x for x in samples if t_from <= x[0] <= end_time]
    e = [dist(x[1], x[3]) for x in s]
    cmds = [t for t, _ in events] + [end_time + 1e-9]
    hold = []
    for (t0, a), t1 in zip(events, cmds[1:]):
        q_ref = quat_from_rpy(*a)
        hold += [(quat_angle(x[2], q_ref), x[0]) for x in s if max(t0 + 1.5, t_from) <= x[0] < t1]
    worst = max(hold)
    out = {'e_rms': rms(e), 'e_max': max(e), 'hold_rms': rms([h for h, _ in hold]), 'hold_max': worst[0],
           'hold_max_t': worst[1], 'n': len(s)}
    if reorient:
        for (t_prev, a0), (t_cmd, a1) in zip(events[:-1], events[1:]):
            for axis, name in ((0, 'roll'), (1, 'pitch'), (2, 'yaw')):
                change = a1[axis] - a0[axis]
                if abs(change) < 1e-6:
                    continue
                rise = float('inf')
                for x in samples:
                    if t_cmd <= x[0] <= min(t_cmd + 5.0, end_time) and (rpy(x[2])[axis] - a0[axis]) / change >= 0.9:
                        rise = x[0] - t_cmd
                        break
                out['rise_%s_%.0f' % (name, t_cmd)] = rise
    return out


def direct_run(pkg, vehicle, law, timeline, end_time):
    """The direct simulator run (batch runner), as sorted (t, p, q, p_ref)."""
    exe = roslib.packages.find_node('aerial_phri', 'aerial_phri_batch')
    if not exe:
        raise RuntimeError('aerial_phri_batch not found')
    fd, trace = tempfile.mkstemp(suffix='.csv', prefix='direct_run_')
    os.close(fd)
    cmd = [exe[0], 'run', '--pkg', pkg, '--vehicle', vehicle, '--law', law, '--timeline', timeline,
           '--pushes', 'none', '--observer', 'none', '--admittance', 'false', '--disturbance-feedback', 'false',
           '--envelope-fit', 'false', '--model-scale', '0.9', '--noise', 'true', '--seed', '1',
           '--duration', '%.3f' % end_time, '--trace', trace]
    print('direct run: %s' % ' '.join(cmd))
    out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    print(out.stdout.strip())
    if out.returncode != 0:
        raise RuntimeError('aerial_phri_batch failed (%d)' % out.returncode)
    samples = []
    with open(trace) as f:
        rows = csv.DictReader(line for line in f if not line.startswith('#'))
        for r in rows:
            samples.append((1e-9 * int(r['t_ns']), (float(r['p_x']), float(r['p_y']), float(r['p_z'])),
                            (float(r['q_x']), float(r['q_y']), float(r['q_z']), float(r['q_w'])),
                            (float(r['ref_p_x']), float(r['ref_p_y']), float(r['ref_p_z']))))
    os.remove(trace)
    return samples


class WireRecorder(object):
    """The simulator's odometry (as published, noise included; this recorder is its optional
    lockstep participant, so every state is kept) and the reference the controller behind the wire
    flies (stamped with the board time = sim time)."""

    def __init__(self, sim_ns, ns):
        self.odom, self.ref, self.timeouts = {}, {}, 0
        self.ack = rospy.Publisher(sim_ns + '/recorder/ack', PointStamped, queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber(sim_ns + '/odometry', Odometry, self.on_odom, queue_size=100000, buff_size=2 ** 24,
                         tcp_nodelay=True)
        rospy.Subscriber(ns + '/reference/nominal', MultiDOFJointTrajectory, self.on_ref, queue_size=100000,
                         buff_size=2 ** 24)
        rospy.Subscriber('/sim/lockstep_timeouts', UInt64, self.on_timeouts, queue_size=10)

    def on_odom(self, m):
        p, q = m.pose.pose.position, m.pose.pose.orientation
        self.odom[m.header.stamp.to_nsec()] = ((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        a = PointStamped()
        a.header.stamp = m.header.stamp
        self.ack.publish(a)

    def on_ref(self, m):
        if m.points and m.points[0].transforms:
            t = m.points[0].transforms[0].translation
            self.ref[m.header.stamp.to_nsec()] = (t.x, t.y, t.z)

    def on_timeouts(self, m):
        self.timeouts = m.data

    def samples(self):
        return [(1e-9 * k, self.odom[k][0], self.odom[k][1], self.ref[k]) for k in sorted(self.odom) if k in self.ref]


class AttitudeClosedLoop(unittest.TestCase):
    def test_attitude_level_through_the_wire(self):
        rospy.init_node('bridge_attitude_closed_loop_test')
        g = lambda k: rospy.get_param('~' + k)  # noqa: E731
        sim_ns, ns, end_time, t_from = g('sim_ns'), g('ns'), float(g('end_time')), float(g('t_from'))
        timeline, asserted = g('timeline'), rospy.get_param('~asserted', {})
        reorient = len(attitude_events(timeline, end_time)) > 1
        status = {}

        def on_status(m):
            status.update(kv.split('=', 1) for kv in m.data.split())
        rospy.Subscriber(ns + '/mavlink_bridge/status', String, on_status, queue_size=10)
        rec = WireRecorder(sim_ns, ns)
        # The direct run while the wire run starts (it is a separate process, a few seconds).
        direct = direct_run(g('pkg'), g('vehicle'), g('law'), timeline, end_time)
        wall0 = time.time()
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < end_time + 0.1:
            time.sleep(0.05)
        time.sleep(0.6)
        wire = rec.samples()
        events = attitude_events(timeline, end_time)
        d = score(direct, events, t_from, end_time, reorient)
        w = score(wire, events, t_from, end_time, reorient)
        print('through the wire (attitude level): %d states from %.0f s to %.0f s, %.1f s wall after the '
              'direct run; direct run: %d states' % (w['n'], t_from, end_time, time.time() - wall0, d['n']))
        print('bridge status: %s; lockstep timeouts %d' % (
            ' '.join('%s=%s' % kv for kv in sorted(status.items())), rec.timeouts))
        units = {'e_rms': (1e3, 'mm'), 'e_max': (1e3, 'mm'), 'hold_rms': (1.0, 'rad'), 'hold_max': (1.0, 'rad')}
        # The requirement's bounds (as flight_test.py's hover_and_reorient / nodelet_hover): position
        # RMS and max, attitude RMS in holds, step rise times. The attitude maximum in holds is
        # printed (with its time) but not a bound there.
        keys = ['e_rms', 'e_max', 'hold_rms'] + sorted(k for k in d if k.startswith('rise_'))
        print('  hold_max         wire %9.4f rad at %.3f s   direct %9.4f rad at %.3f s (printed only)' % (
            w['hold_max'], w['hold_max_t'], d['hold_max'], d['hold_max_t']))
        for k in keys:
            f, u = units.get(k, (1.0, 's'))
            print('  %-16s wire %9.4f %s   direct %9.4f %s   limit 1.5 x direct %9.4f %s   asserted %s' % (
                k, f * w[k], u, f * d[k], u, 1.5 * f * d[k], u,
                ('%.4f %s' % (f * asserted[k], u)) if k in asserted else '-'))
        # Every state of the wire run recorded (the recorder is a lockstep participant).
        self.assertGreater(w['n'], 0.99 * (end_time - t_from) / PERIOD)
        for k in keys:
            self.assertLessEqual(w[k], 1.5 * d[k], '%s: wire %.5f > 1.5 x direct %.5f' % (k, w[k], d[k]))
            if k in asserted:
                self.assertLess(w[k], asserted[k], '%s: wire %.5f >= asserted %.5f' % (k, w[k], asserted[k]))
        # The controller behind the wire is no declared participant of the simulator, which so
        # cannot await it at start-up: its first state may go unanswered once (one republish).
        self.assertLessEqual(rec.timeouts, 1)
        self.assertEqual(status.get('link'), 'healthy')
        self.assertEqual(int(status.get('rx_rejected', -1)), 0)
        self.assertEqual(int(status.get('tx_rejected', -1)), 0)
        self.assertGreater(int(status.get('tx_commands', 0)), 0.9 * end_time / PERIOD)


if __name__ == '__main__':
    rostest.rosrun('aerial_phri', 'bridge_attitude_closed_loop', AttitudeClosedLoop)
