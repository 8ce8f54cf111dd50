"""The Crazyflie firmware's stock attitude controller (`controller_pid`), for the fake Crazyflie.

Structure as in bitcraze/crazyflie-firmware src/modules/src/controller/controller_pid.c,
attitude_pid_controller.c, pid.c and power_distribution_quadrotor.c (legacy RPYT mode):
  1. yaw setpoint integrated from the commanded yaw rate (mode.yaw = velocity),
  2. attitude PID per Euler angle (deg -> deg/s desired rate; yaw error wrapped to +-180 deg),
  3. rate PID per axis (deg/s -> PWM units), each output saturated to +-INT16_MAX,
  4. power distribution: m_i = thrust +- roll/2 +- pitch/2 +- yaw, clamped to [0, 65535],
  5. thrust == 0: all motors off and every PID reset (controller_pid.c: controllerPidReinitialize).
pid.c: out = kp e + ki clamp(integral e dt, +-i_limit) + kd (e - e_prev) / dt.
The firmware runs 2-4 at ATTITUDE_RATE (500 Hz); here at every state of the simulator (500 Hz).
The firmware computes pitch in its legacy sign (state pitch and gyro.y negated, yaw output
negated); this code works in the standard frame (body FLU, ZYX Euler: pitch > 0 = nose down) and
the mixing signs come from the rotor geometry, which is the same law. Gains: the firmware defaults
(platform_defaults_cf2.h), parameters `~onboard/*` of the fake; units deg, deg/s, PWM.
"""
import math

INT16_MAX = 32767.0
PWM_MAX = 65535.0

# Firmware defaults (platform_defaults_cf2.h): kp, ki, kd, integration limit.
DEFAULT_GAINS = {
    'roll':       (6.0, 3.0, 0.0, 20.0),
    'pitch':      (6.0, 3.0, 0.0, 20.0),
    'yaw':        (6.0, 1.0, 0.35, 360.0),
    'roll_rate':  (250.0, 500.0, 2.5, 33.3),
    'pitch_rate': (250.0, 500.0, 2.5, 33.3),
    'yaw_rate':   (120.0, 16.7, 0.0, 166.7),
}


class Pid(object):
    """pid.c's PidObject: P + clamped I + D on the error difference."""

    def __init__(self, kp, ki, kd, i_limit, wrap_180=False):
        self.kp, self.ki, self.kd, self.i_limit, self.wrap = kp, ki, kd, i_limit, wrap_180
        self.reset()

    def reset(self):
        self.integ = 0.0
        self.prev_error = 0.0

    def update(self, desired, measured, dt):
        e = desired - measured
        if self.wrap:
            if e > 180.0:
                e -= 360.0
            elif e < -180.0:
                e += 360.0
        out = self.kp * e
        out += self.kd * (e - self.prev_error) / dt
        self.integ += e * dt
        if self.i_limit != 0.0:
            self.integ = min(max(self.integ, -self.i_limit), self.i_limit)
        out += self.ki * self.integ
        self.prev_error = e
        return out


def cap_angle(a):
    while a > 180.0:
        a -= 360.0
    while a < -180.0:
        a += 360.0
    return a


def sat16(x):
    return min(max(x, -INT16_MAX), INT16_MAX)


class OnboardController(object):
    def __init__(self, rotor_xy, rotor_spin, gains=None):
        """rotor_xy: body (x, y) of each motor M1..Mn (m); rotor_spin: +1 ccw seen from above."""
        g = dict(DEFAULT_GAINS)
        g.update(gains or {})
        self.att = [Pid(*g['roll']), Pid(*g['pitch']), Pid(*g['yaw'], wrap_180=True)]
        self.rate = [Pid(*g['roll_rate']), Pid(*g['pitch_rate']), Pid(*g['yaw_rate'])]
        # Mixing of power_distribution_quadrotor.c, from the geometry: roll torque needs the +y
        # motors, pitch (nose down) the -x motors, yaw (+z) the motors spinning clockwise.
        self.mix = [(math.copysign(0.5, y), -math.copysign(0.5, x), -float(s))
                    for (x, y), s in zip(rotor_xy, rotor_spin)]
        self.yaw_desired = 0.0
        self.reset_needed = True

    def reset(self, rpy_deg):
        for p in self.att + self.rate:
            p.reset()
        self.yaw_desired = rpy_deg[2]

    def update(self, setpoint, rpy_deg, gyro_dps, dt):
        """setpoint: (roll deg, pitch deg (standard sign), yaw rate deg/s, thrust PWM) or None (off).
        rpy_deg: ZYX Euler of the estimate; gyro_dps: body rates FLU, deg/s. Returns motor PWMs."""
        if setpoint is None or setpoint[3] <= 0.0:
            self.reset(rpy_deg)
            return [0] * len(self.mix)
        roll_sp, pitch_sp, yawrate_sp, thrust = setpoint
        self.yaw_desired = cap_angle(self.yaw_desired + yawrate_sp * dt)
        desired = (roll_sp, pitch_sp, self.yaw_desired)
        rate_sp = [self.att[i].update(desired[i], rpy_deg[i], dt) for i in range(3)]
        u = [sat16(self.rate[i].update(rate_sp[i], gyro_dps[i], dt)) for i in range(3)]
        out = []
        for mr, mp, my in self.mix:
            m = thrust + mr * u[0] + mp * u[1] + my * u[2]
            out.append(int(min(max(m, 0.0), PWM_MAX)))
        return out
