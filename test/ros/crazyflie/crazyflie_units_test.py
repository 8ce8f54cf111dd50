#!/usr/bin/python3
"""Unit tests of the Crazyflie bridge's pure-Python pieces (no ROS master, no cflib): the BoardClock
port (the cases of test/unit/bridge_board_clock_test.cpp, so the port keeps the C++ rule), the
24-bit log timestamp unwrap, the PWM curve against closed forms, the setpoint conversion (pitch
sign, yaw-rate feed-forward, saturation, named rejections) and the firmware-structured on-board
PID (mixing signs from the rotor geometry). Run by ctest (cmake/crazyflie.cmake)."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'crazyflie', 'python'))
from aerial_phri_crazyflie.board_clock import BoardClock, TimestampUnwrapper  # noqa: E402
from aerial_phri_crazyflie.conversions import SetpointParams, setpoint_from_attitude  # noqa: E402
from aerial_phri_crazyflie.onboard_pid import OnboardController  # noqa: E402
from aerial_phri_crazyflie.thrust_curve import ThrustCurve  # noqa: E402


class BoardClockPort(unittest.TestCase):
    def test_tracks_the_least_delayed_message(self):
        c = BoardClock(0.1)
        lat = (0.003, 0.001, 0.002, 0.0015, 0.004)
        for k in range(5):
            c.to_host(int(1e6 * (0.002 * k)), 100.0 + 0.002 * k + lat[k])
        self.assertAlmostEqual(c.offset, 100.001, delta=1e-9)
        self.assertAlmostEqual(c.to_host(20000, 100.0 + 0.020 + 0.004), 100.021, delta=1e-9)
        self.assertEqual(c.to_host(30000, 100.033), c.to_host(30000, 100.037))
        self.assertLessEqual(c.to_host(40000, 100.0 + 0.040 + 0.0002), 100.0 + 0.040 + 0.0002)
        self.assertAlmostEqual(c.offset, 100.0002, delta=1e-9)
        self.assertEqual(c.resyncs, 0)

    def test_resynchronises_on_a_board_reboot(self):
        c = BoardClock(0.1)
        c.to_host(5000000, 50.0)
        c.to_host(5002000, 50.002)
        self.assertAlmostEqual(c.to_host(1000, 50.004), 50.004, delta=1e-9)
        self.assertEqual(c.resyncs, 1)

    def test_refuses_a_bad_threshold(self):
        for bad in (0.0, -1.0, float('nan')):
            with self.assertRaisesRegex(ValueError, 'clock/resync_threshold'):
                BoardClock(bad)


class Unwrap(unittest.TestCase):
    def test_wraps_and_reorders(self):
        u = TimestampUnwrapper()
        w = 1 << 24
        self.assertEqual(u.unwrap(w - 20), w - 20)
        self.assertEqual(u.unwrap(w - 10), w - 10)
        self.assertEqual(u.unwrap(0), w)            # wrapped
        self.assertEqual(u.unwrap(w - 5), w - 5)    # a late packet from before the wrap
        self.assertEqual(u.unwrap(10), w + 10)


class Curve(unittest.TestCase):
    def test_closed_forms(self):
        c = ThrustCurve(2500.0, 0.5, 0.575)
        for pwm in (0, 1000, 30000, 65535):
            u = pwm / 65535.0
            self.assertAlmostEqual(c.omega_from_pwm(pwm), 2500.0 * math.sqrt(0.5 * u + 0.5 * u * u), delta=1e-9)
            self.assertLessEqual(abs(c.pwm_from_omega(c.omega_from_pwm(pwm)) - pwm), 1)
        # Thrust: all rotors at the PWM give kf Omega^2 each, n kf Omega_max^2 = max_thrust.
        pwm = c.pwm_from_thrust(0.3)
        self.assertAlmostEqual(0.575 * (c.omega_from_pwm(pwm) / 2500.0) ** 2, 0.3, delta=2e-5)
        # k -> 0 without cancellation: u = f.
        self.assertAlmostEqual(ThrustCurve(2500.0, 0.0, 1.0).u_from_fraction(1e-12), 1e-12, delta=1e-20)

    def test_named_refusals(self):
        with self.assertRaisesRegex(ValueError, '~thrust_curve/omega_max'):
            ThrustCurve(-1.0, 0.5, 1.0, '~thrust_curve')
        with self.assertRaisesRegex(ValueError, 'model_factor'):
            ThrustCurve(2500.0, 1.5, 1.0)


def quat(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2),
                              math.cos(yaw / 2), math.sin(yaw / 2))
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


class Setpoint(unittest.TestCase):
    def setUp(self):
        self.c = ThrustCurve(2500.0, 1.0, 0.575)
        self.sp = SetpointParams()

    def test_angles_rate_and_thrust(self):
        r = setpoint_from_attitude(quat(0.2, -0.1, 1.0), (0.0, 0.0, 0.5), (0.0, 0.0, 0.2943), 0.9, self.c, self.sp)
        roll, pitch, yaw_rate, pwm, notes = r
        self.assertAlmostEqual(roll, math.degrees(0.2), delta=1e-9)
        self.assertAlmostEqual(pitch, math.degrees(-0.1), delta=1e-9)  # standard sign: cflib negates it
        self.assertAlmostEqual(yaw_rate, math.degrees(0.5 * math.cos(0.2) / math.cos(-0.1) + 2.0 * 0.1), delta=1e-9)
        self.assertEqual(pwm, round(65535 * math.sqrt(0.2943 / 0.575)))  # hover: 0.2943 N = m g
        self.assertEqual(notes, [])

    def test_saturation_and_rejections(self):
        r = setpoint_from_attitude(quat(0.8, 0.0, 0.0), (0, 0, 0), (0, 0, 0.3), 0.0, self.c, self.sp)
        self.assertAlmostEqual(r[0], math.degrees(0.5), delta=1e-9)
        self.assertIn('roll 0.800 rad saturated to attitude/max_tilt 0.500', r[4][0])
        self.assertIn('not finite', setpoint_from_attitude((0, 0, 0, float('nan')), (0, 0, 0), (0, 0, 0.3), 0.0, self.c, self.sp))
        self.assertIn('norm', setpoint_from_attitude((0, 0, 0, 0.5), (0, 0, 0), (0, 0, 0.3), 0.0, self.c, self.sp))
        self.assertIn('thrust.z', setpoint_from_attitude((0, 0, 0, 1), (0, 0, 0), (0, 0, -0.1), 0.0, self.c, self.sp))
        self.assertIn('attitude/max_body_rate', setpoint_from_attitude((0, 0, 0, 1), (30, 0, 0), (0, 0, 0.3), 0.0, self.c, self.sp))


class Onboard(unittest.TestCase):
    def test_mixing_signs_from_the_geometry(self):
        a = 0.0325
        ctl = OnboardController([(a, -a), (-a, -a), (-a, a), (a, a)], [1, -1, 1, -1])
        # Roll right-side-down error (desired roll > actual): more thrust on the left (+y) motors M3, M4.
        m = ctl.update((5.0, 0.0, 0.0, 30000), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.002)
        self.assertGreater(m[2] + m[3], m[0] + m[1])
        # Nose-down pitch (standard pitch > 0) wanted: more thrust behind (-x): M2, M3.
        ctl.reset((0.0, 0.0, 0.0))
        m = ctl.update((0.0, 5.0, 0.0, 30000), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.002)
        self.assertGreater(m[1] + m[2], m[0] + m[3])
        # Yaw left (+z) wanted: the clockwise motors (spin -1: M2, M4) push the body counter-clockwise.
        ctl.reset((0.0, 0.0, 0.0))
        m = ctl.update((0.0, 0.0, 30.0, 30000), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.002)
        self.assertGreater(m[1] + m[3], m[0] + m[2])
        # Thrust 0: motors off (controller_pid.c).
        self.assertEqual(ctl.update((5.0, 5.0, 5.0, 0), (0, 0, 0), (0, 0, 0), 0.002), [0, 0, 0, 0])


if __name__ == '__main__':
    unittest.main()
