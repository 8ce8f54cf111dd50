// SET_ATTITUDE_TARGET fields -> board setpoint, see attitude_target.h.
#include "aerial_phri/board/attitude_target.h"

#include <cmath>
#include <cstdio>

#include "aerial_phri/bridge/frame_conversions.h"

namespace aerial_phri {
namespace board {

namespace {
std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}
}  // namespace

bool decodeAttitudeTarget(const bridge::AttitudeTargetNed& t, uint8_t type_mask,
                          const bridge::ThrustCurve& curve, const AttitudeTargetLimits& limits,
                          AttitudeSetpoint* out, std::string* why) {
  AttitudeSetpoint s;
  static const char* kRateNames[3] = {"body_roll_rate", "body_pitch_rate", "body_yaw_rate"};
  s.attitude_valid = !(type_mask & kTypeMaskAttitudeIgnore);
  if (s.attitude_valid) {
    const Eigen::Quaterniond q(t.q[0], t.q[1], t.q[2], t.q[3]);
    if (!q.coeffs().allFinite()) {
      *why = "SET_ATTITUDE_TARGET.q is not finite";
      return false;
    }
    if (std::abs(q.norm() - 1.0) > limits.quaternion_tolerance) {
      *why = "SET_ATTITUDE_TARGET.q is not a unit quaternion (norm " + num(q.norm()) + ")";
      return false;
    }
    s.q_W_Bd = bridge::attitudeToEnuFlu(q.normalized());
  }
  Eigen::Vector3d rate_FRD;
  for (int i = 0; i < 3; ++i) {
    s.rate_valid(i) = !(type_mask & (1u << i));
    const double r = s.rate_valid(i) ? t.body_rate[i] : 0.0;
    if (!std::isfinite(r) || std::abs(r) > limits.max_body_rate) {
      *why = std::string("SET_ATTITUDE_TARGET.") + kRateNames[i] + " = " + num(r) + " rad/s must be finite and within " +
             num(limits.max_body_rate) + " rad/s";
      return false;
    }
    rate_FRD(i) = r;
  }
  s.omega_Bd = bridge::frdToFlu(rate_FRD);
  const double max_thrust = curve.params().max_thrust;
  if (type_mask & kTypeMaskThrustBodySet) {
    Eigen::Vector3d f_FRD;
    for (int i = 0; i < 3; ++i) {
      const double u = t.thrust_body[i];
      if (!std::isfinite(u) || std::abs(u) > 1.0) {
        *why = "SET_ATTITUDE_TARGET.thrust_body[" + std::to_string(i) + "] = " + num(u) + " must be in [-1, 1]";
        return false;
      }
      f_FRD(i) = std::copysign(max_thrust * curve.thrustFraction(std::abs(u)), u);
    }
    s.thrust_B = bridge::frdToFlu(f_FRD);
  } else if (type_mask & kTypeMaskThrottleIgnore) {
    *why = "SET_ATTITUDE_TARGET.type_mask has THROTTLE_IGNORE without THRUST_BODY_SET: no thrust given";
    return false;
  } else {
    const double u = t.thrust;
    if (!std::isfinite(u) || u < 0.0 || u > 1.0) {
      *why = "SET_ATTITUDE_TARGET.thrust = " + num(u) + " must be in [0, 1]";
      return false;
    }
    s.thrust_B = Eigen::Vector3d(0.0, 0.0, max_thrust * curve.thrustFraction(u));
  }
  *out = s;
  return true;
}

}  // namespace board
}  // namespace aerial_phri
