#!/usr/bin/python3
"""rostests of the flying haptic interface (launch/haptic.launch, scripted hand, lockstep, default
noise). The hand grabs the handle at 5 s, haptic rendering starts at 6 s, the hand moves from 6 to
8 s and holds; steady state is scored over [11, 12] s; the hand lets go at 12 s; the run is
watched to 17 s. ~scenario:

hex_wall (haptic_hexarotor_wall.test): the hand pushes the handle 2.5 cm behind a 200 N/m wall;
  meanwhile (~foreign) this test publishes a foreign 20 N haptic/wrench_desired on the same stamps
  from 9 to 12 s, which the controller must ignore (the scored window is inside it).
hex_spring (haptic_hexarotor_spring.test): the hand pulls and twists against a 6-DoF spring
  (30 N/m, 1 N m/rad).
quad_spring (haptic_quadrotor.test, crazyflie_x): the hand pulls against a 1 N/m spring.

Requirement (issue "flying haptic interface"): steady-state hand/wrench matches
haptic/wrench_desired within 10 % on every component the vehicle renders (the hexarotor all six,
the quadrotor those of haptic/rendered_mask, which must list m_x, m_y as not rendered): a force
component within 10 % of |F_desired|, a couple component within 10 % of max(|M_desired|,
|P| |F_desired|) (the couple the hand would feel if the lever torque were not rendered). The
quadrotor compares in its body frame (where the mask is defined). Physics: the grip and the
virtual spring or wall act in series, so the desired force is k_v k_h / (k_v + k_h) times the
hand's displacement (wall: beyond the plane), within 10 %. Released, the vehicle stays stable:
the controller sees the hand let go (its accelerometer no longer feels the hand's reaction) and
hovers where it was let go: tilt < 0.3 rad throughout, displacement from the release point below
~release_max_displacement, at rest over the last second. No lockstep timeout. Every figure is printed beside its requirement."""
import os
import math
import threading
import time
import unittest

import rospy
import rostest
import yaml
from geometry_msgs.msg import PointStamped, PoseStamped, WrenchStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import String, UInt64

NAMES = ("f_x", "f_y", "f_z", "m_x", "m_y", "m_z")
HOLD = (11.0, 12.0)
RELEASE = 12.0
END = 17.0


def qrot(q, v, inverse=False):
    x, y, z, w = q
    if inverse:
        x, y, z = -x, -y, -z
    # v' = v + 2 w (u x v) + 2 u x (u x v)
    ux = (y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0])
    uux = (y * ux[2] - z * ux[1], z * ux[0] - x * ux[2], x * ux[1] - y * ux[0])
    return tuple(v[i] + 2 * w * ux[i] + 2 * uux[i] for i in range(3))


def tilt(q):
    bz = qrot(q, (0.0, 0.0, 1.0))
    return math.acos(max(-1.0, min(1.0, bz[2])))


def norm(v):
    return math.sqrt(sum(a * a for a in v))


class Recorder(object):
    def __init__(self, ns):
        self.lock = threading.Lock()
        self.odom, self.hand, self.desired, self.hand_pose = {}, {}, {}, {}
        self.mask = None
        self.timeouts = 0
        opts = dict(queue_size=100000, buff_size=2 ** 24, tcp_nodelay=True)
        self.ack = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100, tcp_nodelay=True)
        # ~foreign: a second publisher asks for 20 N in +x over [9, 12] s with the environment's stamps;
        # the controller must ignore it (~haptic_source), so the steady state below is unchanged.
        self.foreign = rospy.get_param("~foreign", False)
        self.foreign_pub = rospy.Publisher(ns + "/haptic/wrench_desired", WrenchStamped, queue_size=100,
                                           tcp_nodelay=True)
        rospy.Subscriber(ns + "/hand/wrench", WrenchStamped, self.on_wrench, callback_args=self.hand, **opts)
        rospy.Subscriber(ns + "/haptic/wrench_desired", WrenchStamped, self.on_wrench, callback_args=self.desired,
                         **opts)
        rospy.Subscriber(ns + "/haptic/rendered_mask", String, self.on_mask, queue_size=1)
        rospy.Subscriber(ns + "/hand/pose", PoseStamped, self.on_hand_pose, **opts)
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, self.on_timeouts, queue_size=10)
        rospy.Subscriber(ns + "/odometry", Odometry, self.on_odom, **opts)

    def on_wrench(self, m, store):
        if store is self.desired and m._connection_header.get("callerid") != "/haptic_manager":
            return  # this test's own foreign message (below)
        f, t = m.wrench.force, m.wrench.torque
        with self.lock:
            store[m.header.stamp.to_nsec()] = (m.header.frame_id, (f.x, f.y, f.z, t.x, t.y, t.z))

    def on_hand_pose(self, m):
        if m.header.frame_id == "none":  # the hand's answer while it holds nothing
            return
        p = m.pose.position
        with self.lock:
            self.hand_pose[m.header.stamp.to_nsec()] = (p.x, p.y, p.z)

    def on_mask(self, m):
        self.mask = yaml.safe_load(m.data)

    def on_timeouts(self, m):
        self.timeouts = m.data

    def on_odom(self, m):
        p, q, v = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist.linear
        with self.lock:
            self.odom[m.header.stamp.to_nsec()] = ((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), norm((v.x, v.y, v.z)))
        a = PointStamped()
        a.header.stamp = m.header.stamp
        try:
            if self.foreign and 9.0 <= m.header.stamp.to_sec() <= 12.0:
                w = WrenchStamped()
                w.header.stamp = m.header.stamp
                w.header.frame_id = "world"
                w.wrench.force.x = 20.0
                self.foreign_pub.publish(w)
            self.ack.publish(a)
        except rospy.ROSException:  # shutting down after the test
            pass

    def now(self):
        with self.lock:
            return max(self.odom) * 1e-9 if self.odom else 0.0


class HapticTest(unittest.TestCase):
    def test_haptic(self):
        scenario = rospy.get_param("~scenario")
        ns = "/" + rospy.get_param("~ns").strip("/")
        P = [float(x) for x in rospy.get_param("~handle_point")]
        rec = Recorder(ns)
        deadline = time.time() + 240.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while rec.now() < END and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.05)
        with rec.lock:
            odom, hand, desired, hand_pose = dict(rec.odom), dict(rec.hand), dict(rec.desired), dict(rec.hand_pose)
        timeouts = rec.timeouts
        self.assertGreaterEqual(max(odom) * 1e-9, END, "the run did not reach %.1f s of sim time" % END)
        quad = scenario.startswith("quad")
        print("\n=== haptic %s: %d states, %d hand/wrench, %d haptic/wrench_desired ===" %
              (scenario, len(odom), len(hand), len(desired)))

        # --- rendered components --------------------------------------------------------------
        mask = rec.mask
        self.assertIsNotNone(mask, "no haptic/rendered_mask received (latched)")
        print("haptic/rendered_mask: %s" % mask)
        want_mask = {n: True for n in NAMES}
        if quad:
            want_mask.update(m_x=False, m_y=False)
        self.assertEqual(mask, want_mask)
        rendered = [mask[n] for n in NAMES]

        # --- steady state -------------------------------------------------------------------
        def in_frame(store, k):
            frame, w = store[k]
            self.assertEqual(frame, "world")
            if not quad:
                return w
            q = odom[k][1]  # body frame of the state the wrench belongs to
            return qrot(q, w[:3], inverse=True) + qrot(q, w[3:], inverse=True)

        keys = [k for k in sorted(desired) if k in hand and k in odom and HOLD[0] <= k * 1e-9 <= HOLD[1]]
        self.assertGreater(len(keys), 400, "too few stamps with both wrenches in the hold window")
        mean = lambda store: [sum(in_frame(store, k)[i] for k in keys) / len(keys) for i in range(6)]
        meas, des = mean(hand), mean(desired)
        F_des, M_des = norm(des[:3]), norm(des[3:])
        tol_f = 0.10 * F_des
        tol_m = 0.10 * max(M_des, norm(P) * F_des)
        frame = "body" if quad else "world"
        print("steady state [%.0f, %.0f] s, %s frame (requirement: within 10 %% on every rendered component: "
              "forces +-%.4f N = 10 %% of |F_d| %.4f N, couples +-%.5f N m = 10 %% of max(|M_d|, |P||F_d|))" %
              (HOLD[0], HOLD[1], frame, tol_f, F_des, tol_m))
        for i, n in enumerate(NAMES):
            err = meas[i] - des[i]
            tol = tol_f if i < 3 else tol_m
            print("  %s: hand/wrench %+.4f, desired %+.4f, error %+.4f (%.1f %% of the 10 %% budget)%s" %
                  (n, meas[i], des[i], err, 100 * abs(err) / tol if tol > 0 else 0.0,
                   "" if rendered[i] else "  [not rendered: not scored]"))
            if rendered[i]:
                self.assertLessEqual(abs(err), tol, "%s: hand/wrench %.4f vs haptic/wrench_desired %.4f: error "
                                     "%.4f above 10 %% (%.4f)" % (n, meas[i], des[i], err, tol))

        # --- physics: the grip and the virtual environment in series ------------------------
        env = rospy.get_param("~expect")
        kh = float(rospy.get_param("~hand_stiffness"))
        kv = float(env["stiffness"])
        keff = kv * kh / (kv + kh)
        hk = [k for k in keys if k in hand_pose]
        self.assertGreater(len(hk), 400, "too few hand/pose samples in the hold window")
        p_hand = [sum(hand_pose[k][i] for k in hk) / len(hk) for i in range(3)]
        if "anchor" in env:  # spring: F = -k_eff (p_hand - p_anchor)
            want_f = [-keff * (a - b) for a, b in zip(p_hand, [float(x) for x in env["anchor"]])]
        else:  # wall: F = k_eff (depth of the hand) n
            n = [float(x) for x in env["normal"]]
            depth = sum((float(a) - b) * c for a, b, c in zip(env["point"], p_hand, n))
            want_f = [keff * depth * c for c in n]
        f_world = [sum(desired[k][1][i] for k in keys) / len(keys) for i in range(3)]
        print("series springs: k_v %.1f N/m, grip %.1f N/m -> %.3f N/m; hand at [%.4f %.4f %.4f] m; desired force "
              "(world) [%+.4f %+.4f %+.4f] N, expected [%+.4f %+.4f %+.4f] N (requirement: within 10 %% of its norm)" %
              tuple([kv, kh, keff] + p_hand + f_world + want_f))
        self.assertLessEqual(norm([a - b for a, b in zip(f_world, want_f)]), 0.10 * norm(want_f))

        # --- release ------------------------------------------------------------------------
        rel = min(k for k in odom if k * 1e-9 >= RELEASE)
        p0 = odom[rel][0]
        after = [odom[k] for k in sorted(odom) if RELEASE <= k * 1e-9 <= END]
        max_disp = max(norm([a - b for a, b in zip(o[0], p0)]) for o in after)
        max_tilt = max(tilt(o[1]) for o in after)
        max_speed = max(o[2] for o in after)
        last = [odom[k][2] for k in odom if END - 1.0 <= k * 1e-9 <= END]
        end_speed = sum(last) / len(last)  # mean: the odometry carries 0.01 m/s of noise per axis
        limit_disp = float(rospy.get_param("~release_max_displacement"))
        print("released at %.1f s, watched to %.1f s: max displacement %.4f m (requirement < %.2f m), max tilt "
              "%.4f rad (< 0.3), max speed %.4f m/s, mean speed over the last 1 s %.4f m/s (< 0.05: at rest)" %
              (RELEASE, END, max_disp, limit_disp, max_tilt, max_speed, end_speed))
        self.assertLess(max_disp, limit_disp)
        self.assertLess(max_tilt, 0.3)
        self.assertLess(end_speed, 0.05)
        print("lockstep timeouts: %d (requirement 0)" % timeouts)
        self.assertEqual(timeouts, 0)


if __name__ == "__main__":
    rospy.init_node("haptic_test")
    rostest.rosrun("aerial_phri", "haptic_test", HapticTest)
