#!/usr/bin/python3
"""rostest (observer_inputs.test): the wrench_observer node (acceleration mode, crazyflie_x, no
tare) driven state by state by this script as the simulator would: imu and motor_speed/measured,
then odometry, stamped t_k = k * 2 ms; a state left unanswered for 0.5 s wall is republished.
A constant 0.01 N external force along body x is in the accelerometer (specific force
g e_z + f / m) with hover rotor speeds.

 1. k = 1..200: one answer per state; the estimate reaches 0.01 N (within 10 %).
 2. t_200 republished: answered again with the same message.
 3. k = 201..210, imu.linear_acceleration.z NaN: the estimate is zero, a warning names the field.
 4. k = 211..260, motor_speed/measured stops: t_211 is waited for (the stream covered t_210) and
    answered on the republish with the held sample; states up to 50 ms after the last sample are
    answered from it without waiting, later ones are zero with a warning naming the stale stream.
 5. k = 261..420, all good again: the estimator restarts and reaches 0.01 N again (within 10 %).
 6. Invalid parameters stop the node (exit 1) with the full parameter name in the message."""
import math
import os
import subprocess
import sys
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from aerial_phri.msg import RotorSpeeds
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import Imu

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "control"))
from controller_refuses_test import find_binary  # noqa: E402  (helper; not edited here)

PKG = "aerial_phri"
MASS, KF, G = 0.030, 2.3e-8, 9.81  # urdf/crazyflie_x.urdf (mass kg, kf N/(rad/s)^2)
HOVER = math.sqrt(MASS * G / (4 * KF))
F_EXT = 0.01  # N along body x


class ObserverInputs(unittest.TestCase):
    def setUp(self):
        self.answers = []  # (stamp_ns, fx)
        self.logs = []
        self.cv = threading.Condition()
        rospy.Subscriber("/v/wrench/estimate", WrenchStamped, self.on_answer, queue_size=1000)
        rospy.Subscriber("/rosout", Log, lambda m: self.logs.append(m.msg), queue_size=1000)
        self.imu = rospy.Publisher("/v/imu", Imu, queue_size=10)
        self.rotors = rospy.Publisher("/v/motor_speed/measured", RotorSpeeds, queue_size=10)
        self.odom = rospy.Publisher("/v/odometry", Odometry, queue_size=10)
        deadline = time.time() + 30 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while time.time() < deadline and (self.odom.get_num_connections() == 0 or
                                          self.imu.get_num_connections() == 0 or
                                          self.rotors.get_num_connections() == 0):
            time.sleep(0.05)
        time.sleep(0.3)

    def on_answer(self, m):
        with self.cv:
            self.answers.append((m.header.stamp.to_nsec(), m.wrench.force.x, m.wrench.force.z))
            self.cv.notify_all()

    def count(self, stamp):
        return sum(1 for a in self.answers if a[0] == stamp.to_nsec())

    def state(self, k, nan_imu=False, rotors=True):
        t = rospy.Time.from_sec(k * 0.002)
        imu = Imu()
        imu.header.stamp = t
        imu.orientation.w = 1.0
        imu.linear_acceleration.x = F_EXT / MASS
        imu.linear_acceleration.z = float("nan") if nan_imu else G
        self.imu.publish(imu)
        if rotors:
            r = RotorSpeeds()
            r.header.stamp = t
            r.angular_velocities = [HOVER] * 4
            self.rotors.publish(r)
        o = Odometry()
        o.header.stamp = t
        o.header.frame_id = "world"
        o.child_frame_id = "v/base_link"
        o.pose.pose.position.z = 1.0
        o.pose.pose.orientation.w = 1.0
        self.odom.publish(o)
        with self.cv:
            if not self.cv.wait_for(lambda: self.count(t) > 0, timeout=0.5):
                self.odom.publish(o)  # the simulator's timeout: republish t_k
                self.cv.wait_for(lambda: self.count(t) > 0, timeout=2.0)
                return t, True
        return t, False

    def last(self, stamp):
        return [a for a in self.answers if a[0] == stamp.to_nsec()][-1]

    def test_inputs(self):
        waited = []
        for k in range(1, 201):
            t, w = self.state(k)
            waited += [k] if w else []
        est_200 = self.last(t)[1]
        # 2. republish t_200
        o = Odometry()
        o.header.stamp = t
        o.pose.pose.orientation.w = 1.0
        self.odom.publish(o)
        with self.cv:
            self.cv.wait_for(lambda: self.count(t) >= 2, timeout=2.0)
        again = [a for a in self.answers if a[0] == t.to_nsec()]
        # 3. NaN imu
        nan_answers = []
        for k in range(201, 211):
            t, w = self.state(k, nan_imu=True)
            nan_answers.append(self.last(t)[1])
            waited += [k] if w else []
        # 4. rotor speeds stop
        stale = {}
        for k in range(211, 261):
            t, w = self.state(k, rotors=False)
            stale[k] = (self.last(t)[1], w)
        # 5. recovery
        for k in range(261, 421):
            t, w = self.state(k)
            waited += [k] if w else []
        est_end = self.last(t)[1]
        time.sleep(0.5)
        per_stamp = {}
        for a in self.answers:
            per_stamp[a[0]] = per_stamp.get(a[0], 0) + 1
        multi = {k: n for k, n in per_stamp.items() if n != 1}
        nan_warn = [m for m in self.logs if "imu.linear_acceleration.z is not finite" in m]
        stale_warn = [m for m in self.logs if "motor_speed/measured stale" in m]
        restart = [m for m in self.logs if "input good again" in m]
        held = [k for k in range(212, 261) if abs(stale[k][0]) > 0.5 * F_EXT]
        zero = [k for k in range(212, 261) if stale[k][0] == 0.0]
        print("\n  1. after 200 states: f_x %.5f N (applied %.3f N, requirement within 10 %%); states "
              "that needed a republish: %s" % (est_200, F_EXT, waited))
        print("  2. t_200 republished: %d answers, identical: %s" %
              (len(again), len(set(again)) == 1))
        print("  3. NaN imu: answers %s; warnings naming the field: %d (%r)" %
              (sorted(set(nan_answers)), len(nan_warn), nan_warn[0] if nan_warn else ""))
        print("  4. rotor speeds stopped after t_210: t_211 republished: %s, answered %.5f N; held "
              "for k = %s..%s (last sample <= 50 ms old), zero for k = %s..%s; stale warnings: %d (%r)"
              % (stale[211][1], stale[211][0], held[0] if held else None, held[-1] if held else None,
                 zero[0] if zero else None, zero[-1] if zero else None, len(stale_warn),
                 stale_warn[0] if stale_warn else ""))
        print("  5. recovery: %d restart message(s); f_x after 160 good states %.5f N" %
              (len(restart), est_end))
        print("  answers per state: %d states, those not answered exactly once: %s" %
              (len(per_stamp), multi))
        self.assertLess(abs(est_200 - F_EXT), 0.1 * F_EXT)
        self.assertEqual(len(again), 2)
        self.assertEqual(len(set(again)), 1)
        self.assertEqual(set(nan_answers), {0.0})
        self.assertGreater(len(nan_warn), 0)
        self.assertTrue(stale[211][1])
        self.assertGreater(abs(stale[211][0]), 0.5 * F_EXT)
        self.assertEqual(held, list(range(212, 236)))   # t_k - t_210 <= 50 ms
        self.assertEqual(zero, list(range(236, 261)))
        self.assertFalse(any(stale[k][1] for k in range(212, 261)))  # no waiting once stale
        self.assertGreater(len(stale_warn), 0)
        self.assertEqual(len(restart), 1)
        self.assertLess(abs(est_end - F_EXT), 0.1 * F_EXT)
        self.assertEqual(multi, {rospy.Time.from_sec(200 * 0.002).to_nsec(): 2})  # only the republish
        self.assertEqual(waited, [])

    def run_case(self, ns, params):
        urdf = os.path.join(rospkg.RosPack().get_path(PKG), "urdf", "crazyflie_x.urdf")
        base = {"mode": "momentum", "urdf": urdf}
        base.update(params)
        rospy.set_param(ns + "/observer", base)
        p = subprocess.run([find_binary("wrench_observer"), "__ns:=" + ns, "__name:=observer"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=30)
        out = p.stdout.decode(errors="replace")
        lines = [l for l in out.splitlines() if "refuses" in l]
        print("  [%s] exit %d: %s" % (ns, p.returncode, lines[-1] if lines else out[-200:]))
        return p.returncode, out

    def test_invalid_parameters_are_named(self):
        for ns, params, name in (
                ("/bad_gain", {"momentum": {"gain": [5.0, 5.0, -1.0, 10.0, 10.0, 10.0]}}, "`momentum/gain[2]`"),
                ("/bad_length", {"momentum": {"gain": [5.0, 5.0]}}, "/bad_length/observer: `momentum/gain` must be a list of 6 numbers"),
                ("/bad_mode", {"mode": "kalman"}, "`mode`"),
                ("/bad_frame", {"tare": {"force_frame": "map"}}, "`tare/force_frame`"),
                ("/bad_share", {"tare": {"min_thrust_share": 2.0}}, "`tare/min_thrust_share`"),
                ("/bad_change", {"tare": {"max_change_force": 0.0}}, "`tare/max_change_force`"),
                ("/bad_scale", {"model_mass_scale": 0.0}, "`model_mass_scale` must be in (0, 10], got 0 (parameters under /bad_scale/observer)"),
                ("/bad_stale", {"stale_timeout": -1.0}, "`stale_timeout` must be in (0, 10] s, got -1 (parameters under /bad_stale/observer)")):
            code, out = self.run_case(ns, params)
            self.assertEqual(code, 1, ns)
            self.assertIn(name, out, ns)


if __name__ == "__main__":
    rospy.init_node("observer_inputs_test")
    rostest.rosrun(PKG, "observer_inputs", ObserverInputs, sys.argv)
