"""Motor PWM (the Crazyflie's 16-bit motor ratio, 0..65535) <-> rotor speed and thrust.

The curve is the one the MAVLink bridge uses (include/aerial_phri/bridge/thrust_curve.h, PX4's
THR_MDL_FAC form), with u = PWM / 65535:
    thrust fraction  f(u) = T / T_max = (1 - k) u + k u^2,    k = model_factor in [0, 1],
    rotor speed      Omega = omega_max sqrt(f(u))             (T = kf Omega^2),
    inverse          u = 2 f / (b + sqrt(b^2 + 4 k f)),  b = 1 - k   (no cancellation at k -> 0).
k = 1: speed proportional to PWM (a brushed motor's speed follows its voltage); k = 0: thrust
proportional to PWM. max_thrust (N) is the thrust of all rotors at PWM 65535 (n kf omega_max^2,
0.575 N for the Crazyflie model of docs/conventions.md). Measure omega_max and k on a thrust stand
for a real vehicle (Bitcraze publishes PWM-thrust curves of the Crazyflie 2.x motors).
"""
import math

PWM_MAX = 65535


class ThrustCurve(object):
    def __init__(self, omega_max, model_factor, max_thrust=None, prefix='thrust_curve'):
        def bad(name, rng):
            return ValueError('%s/%s must be in %s (got %r)' % (prefix, name, rng, locals_[name]))
        locals_ = {'omega_max': omega_max, 'model_factor': model_factor, 'max_thrust': max_thrust}
        if not _finite(omega_max) or not 0.0 < omega_max <= 1e5:
            raise bad('omega_max', '(0, 1e5] rad/s')
        if not _finite(model_factor) or not 0.0 <= model_factor <= 1.0:
            raise bad('model_factor', '[0, 1]')
        if max_thrust is not None and (not _finite(max_thrust) or not 0.0 < max_thrust <= 1e5):
            raise bad('max_thrust', '(0, 1e5] N')
        self.omega_max = float(omega_max)
        self.k = float(model_factor)
        self.max_thrust = None if max_thrust is None else float(max_thrust)

    def thrust_fraction(self, u):
        u = min(max(u, 0.0), 1.0)
        return (1.0 - self.k) * u + self.k * u * u

    def u_from_fraction(self, f):
        f = min(max(f, 0.0), 1.0)
        b = 1.0 - self.k
        den = b + math.sqrt(b * b + 4.0 * self.k * f)
        return 0.0 if den <= 0.0 else min(max(2.0 * f / den, 0.0), 1.0)

    def omega_from_pwm(self, pwm):
        return self.omega_max * math.sqrt(self.thrust_fraction(float(pwm) / PWM_MAX))

    def pwm_from_omega(self, omega):
        s = min(max(omega / self.omega_max, 0.0), 1.0)
        return int(round(PWM_MAX * self.u_from_fraction(s * s)))

    def pwm_from_thrust(self, thrust_total):
        """PWM that gives every rotor its share of thrust_total (N, all rotors)."""
        return int(round(PWM_MAX * self.u_from_fraction(max(thrust_total, 0.0) / self.max_thrust)))


def _finite(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
