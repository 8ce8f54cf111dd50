"""Crazyflie <-> topic contract conversions (pure Python, no ROS, no cflib).

Frames. The Crazyflie's estimator works in a right-handed world with z up (its origin and x axis are
those of the positioning system: Lighthouse / Loco / mocap define them) and a body frame x forward,
y left, z up (stateEstimate.q* is the rotation body -> world, as the firmware's
estimator_kalman.c builds it). That is ENU-like world / FLU body, so with the positioning system's
axes taken as `world` every axis maps 1:1 (docs/conventions.md: world ENU, base_link FLU). Units:
stateEstimate.x..z m, .vx..vz m/s in the world frame; gyro.* deg/s body; acc.* g (specific force,
+1 on z at rest) body. The one sign trap is the commander: cflib's send_setpoint(roll, pitch, ...)
takes the standard ZYX pitch (nose down > 0) and negates it on the wire for the firmware's legacy
pitch; the bridge passes the standard pitch.
"""
import math

G = 9.81  # m/s^2 per g


def quat_to_matrix(x, y, z, w):
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
            (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
            (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))


def rpy_from_matrix(R):
    """ZYX Euler (roll, pitch, yaw), rad, with our own atan2 code (docs/conventions.md)."""
    roll = math.atan2(R[2][1], R[2][2])
    pitch = math.atan2(-R[2][0], math.hypot(R[2][1], R[2][2]))
    yaw = math.atan2(R[1][0], R[0][0])
    return roll, pitch, yaw


def wrap_pi(a):
    return math.atan2(math.sin(a), math.cos(a))


class StateLimits(object):
    def __init__(self, max_position=100.0, max_velocity=20.0, max_body_rate_dps=2000.0, max_acc_g=16.0,
                 quaternion_tolerance=0.05):
        self.max_position, self.max_velocity = max_position, max_velocity
        self.max_body_rate_dps, self.max_acc_g, self.quaternion_tolerance = max_body_rate_dps, max_acc_g, quaternion_tolerance


def check_state(v, limits):
    """v: dict of log names -> values. '' if usable, else the reason naming the variable."""
    for k, x in v.items():
        if not (isinstance(x, (int, float)) and math.isfinite(x)):
            return '%s = %r is not finite' % (k, x)
    for k in ('x', 'y', 'z'):
        if abs(v['stateEstimate.' + k]) > limits.max_position:
            return 'stateEstimate.%s = %.3g m beyond limits/max_position %.3g' % (k, v['stateEstimate.' + k], limits.max_position)
    for k in ('vx', 'vy', 'vz'):
        if abs(v['stateEstimate.' + k]) > limits.max_velocity:
            return 'stateEstimate.%s = %.3g m/s beyond limits/max_velocity %.3g' % (k, v['stateEstimate.' + k], limits.max_velocity)
    n = math.sqrt(sum(v['stateEstimate.q' + k] ** 2 for k in 'xyzw'))
    if abs(n - 1.0) > limits.quaternion_tolerance:
        return 'stateEstimate.q* norm %.4f not within %.0f %% of 1' % (n, 100 * limits.quaternion_tolerance)
    for k in 'xyz':
        if abs(v['gyro.' + k]) > limits.max_body_rate_dps:
            return 'gyro.%s = %.4g deg/s beyond limits/max_body_rate %.4g' % (k, v['gyro.' + k], limits.max_body_rate_dps)
        if abs(v['acc.' + k]) > limits.max_acc_g:
            return 'acc.%s = %.4g g beyond limits/max_acceleration %.4g' % (k, v['acc.' + k], limits.max_acc_g)
    return ''


def state_from_log(v):
    """-> (p_W, q_W_B (x, y, z, w) normalised, v_B, omega_B rad/s, specific force_B m/s^2)."""
    q = [v['stateEstimate.q' + k] for k in 'xyzw']
    n = math.sqrt(sum(c * c for c in q))
    q = [c / n for c in q]
    R = quat_to_matrix(*q)
    v_w = [v['stateEstimate.v' + k] for k in 'xyz']
    v_b = [sum(R[r][c] * v_w[r] for r in range(3)) for c in range(3)]  # R^T v_W
    p = [v['stateEstimate.' + k] for k in 'xyz']
    w = [math.radians(v['gyro.' + k]) for k in 'xyz']
    a = [G * v['acc.' + k] for k in 'xyz']
    return p, q, v_b, w, a


class SetpointParams(object):
    def __init__(self, yaw_gain=2.0, max_tilt=0.5, max_yaw_rate=3.0, max_body_rate=20.0, thrust_margin=1.5,
                 max_pwm=60000):
        self.yaw_gain, self.max_tilt, self.max_yaw_rate = yaw_gain, max_tilt, max_yaw_rate
        self.max_body_rate, self.thrust_margin, self.max_pwm = max_body_rate, thrust_margin, max_pwm


def setpoint_from_attitude(q_des, body_rate, thrust_B, yaw_now, curve, sp):
    """Attitude-level command (aerial_phri/AttitudeThrust: R_W_B desired, body rates FLU, thrust N
    body) -> (roll deg, pitch deg (standard sign), yaw rate deg/s, thrust PWM, notes) or a reason
    string (rejected). The stock firmware takes absolute roll and pitch and a yaw *rate* (its RPYT
    default stabModeYaw = rate), so yaw is closed here: rate = feed-forward + yaw_gain * error."""
    vals = list(q_des) + list(body_rate) + list(thrust_B) + [yaw_now]
    if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in vals):
        return 'a value is not finite'
    n = math.sqrt(sum(c * c for c in q_des))
    if abs(n - 1.0) > 0.05:
        return 'orientation norm %.4f not within 5 %% of 1' % n
    if max(abs(c) for c in body_rate) > sp.max_body_rate:
        return 'body_rate %.3g rad/s beyond attitude/max_body_rate %.3g' % (max(abs(c) for c in body_rate), sp.max_body_rate)
    if thrust_B[2] < 0.0 or thrust_B[2] > sp.thrust_margin * curve.max_thrust:
        return 'thrust.z = %.4g N outside [0, %.3g] (1.5 x thrust_curve/max_thrust)' % (thrust_B[2], sp.thrust_margin * curve.max_thrust)
    R = quat_to_matrix(*[c / n for c in q_des])
    roll, pitch, yaw = rpy_from_matrix(R)
    notes = []
    for name, a in (('roll', roll), ('pitch', pitch)):
        if abs(a) > sp.max_tilt:
            notes.append('%s %.3f rad saturated to attitude/max_tilt %.3f' % (name, a, sp.max_tilt))
    roll = min(max(roll, -sp.max_tilt), sp.max_tilt)
    pitch = min(max(pitch, -sp.max_tilt), sp.max_tilt)
    # Body z rate -> yaw rate (ZYX kinematics: yaw_dot = (q sin(roll) + r cos(roll)) / cos(pitch)).
    ff = (body_rate[1] * math.sin(roll) + body_rate[2] * math.cos(roll)) / math.cos(pitch)
    yaw_rate = ff + sp.yaw_gain * wrap_pi(yaw - yaw_now)
    yaw_rate = min(max(yaw_rate, -sp.max_yaw_rate), sp.max_yaw_rate)
    pwm = min(curve.pwm_from_thrust(thrust_B[2]), sp.max_pwm)
    return math.degrees(roll), math.degrees(pitch), math.degrees(yaw_rate), pwm, notes
