// Reduced-attitude quaternion P law (Brescianini, Hehn, D'Andrea 2013), see attitude_control.h.
#include "aerial_phri/board/attitude_control.h"

#include <algorithm>
#include <cmath>

namespace aerial_phri {
namespace board {

namespace {
bool unitQuaternion(const Eigen::Quaterniond& q) {
  return q.coeffs().allFinite() && std::abs(q.norm() - 1.0) <= 1e-3;
}
Eigen::Quaterniond canonical(const Eigen::Quaterniond& q) {
  return q.w() < 0.0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}
}  // namespace

bool AttitudeControl::update(const Eigen::Quaterniond& q_W_B_in, const Eigen::Quaterniond& q_W_Bd_in,
                             const Eigen::Vector3d& omega_Bd, double dt) {
  if (!unitQuaternion(q_W_B_in)) {
    reject_reason_ = "attitude q_W_B is not a finite unit quaternion";
    return false;
  }
  if (!unitQuaternion(q_W_Bd_in)) {
    reject_reason_ = "setpoint q_W_Bd is not a finite unit quaternion";
    return false;
  }
  if (!omega_Bd.allFinite()) {
    reject_reason_ = "setpoint body rate is not finite";
    return false;
  }
  if (!std::isfinite(dt) || dt < 0.0) {
    reject_reason_ = "dt must be finite and >= 0";
    return false;
  }
  reject_reason_.clear();
  const Eigen::Quaterniond q = q_W_B_in.normalized(), q_sp = q_W_Bd_in.normalized();
  const double w_yaw = std::clamp(params_.yaw_weight, 0.0, 1.0);
  const Eigen::Vector3d omega_cmd_Bd = params_.setpoint_rate_ff * omega_Bd;

  // Reference model (see the header): q_ref follows q_sp critically damped at w_n.
  Eigen::Vector3d ff_ref;  // feed-forward, rad/s, in the frame of the attitude tracked below
  Eigen::Quaterniond qd;
  const double w_n = params_.ref_w_n;
  if (w_n <= 0.0) {
    qd = q_sp;
    ff_ref = omega_cmd_Bd;
    ref_initialized_ = false;
  } else {
    if (!ref_initialized_) {
      q_ref_ = q_sp;
      omega_corr_.setZero();
      ref_initialized_ = true;
    } else if (dt > 0.0) {
      const Eigen::Vector3d omega_cmd_ref = (q_ref_.inverse() * q_sp) * omega_cmd_Bd;
      const Eigen::Vector3d e = 2.0 * canonical(q_ref_.inverse() * q_sp).vec();
      const double x = w_n * dt, em = std::exp(-x);
      const double a = (1.0 + x) * em, b = dt * em, c = w_n * w_n * dt * em, d = (1.0 - x) * em;
      // Over the step: integral of w_corr = e(0) - e(dt), with e(dt) = a e(0) - b w_corr(0).
      const Eigen::Vector3d dphi = omega_cmd_ref * dt + (1.0 - a) * e + b * omega_corr_;
      omega_corr_ = c * e + d * omega_corr_;
      const double angle = dphi.norm();
      if (angle > 0.0) q_ref_ = (q_ref_ * Eigen::Quaterniond(Eigen::AngleAxisd(angle, dphi / angle))).normalized();
    }
    qd = q_ref_;
    Eigen::Vector3d corr = params_.ref_ff * omega_corr_;
    if (params_.ref_ff_max > 0.0)
      corr = corr.cwiseMax(-params_.ref_ff_max).cwiseMin(params_.ref_ff_max);
    ff_ref = (q_ref_.inverse() * q_sp) * omega_cmd_Bd + corr;
  }

  // 1. Tilt: the shortest world rotation taking the body z axis to the desired one, applied to
  //    the current attitude (keeps the current yaw).
  const Eigen::Vector3d e_z = q * Eigen::Vector3d::UnitZ(), e_z_d = qd * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond q_red = Eigen::Quaterniond::FromTwoVectors(e_z, e_z_d);
  if (std::abs(q_red.x()) > 1.0 - 1e-5 || std::abs(q_red.y()) > 1.0 - 1e-5) {
    q_red = qd;  // thrust axes opposite: the tilt rotation is undefined, use the full setpoint
  } else {
    q_red = q_red * q;
  }
  // 2. Yaw: what is left between q_red and qd is a rotation about the body z axis; scale it.
  Eigen::Quaterniond q_dyaw = canonical(q_red.inverse() * qd);
  const double cw = std::clamp(q_dyaw.w(), -1.0, 1.0), sz = std::clamp(q_dyaw.z(), -1.0, 1.0);
  const Eigen::Quaterniond q_yaw(std::cos(w_yaw * std::acos(cw)), 0.0, 0.0, std::sin(w_yaw * std::asin(sz)));
  const Eigen::Quaterniond q_target = q_red * q_yaw;

  // 3. Error vector 2 sign(w) vec(q^-1 q_target), body frame.
  const Eigen::Quaterniond q_e = canonical(q.inverse() * q_target);
  error_B_ = 2.0 * q_e.vec();

  // 4. P law (the yaw gain divided by its weight, so small yaw errors see MC_YAW_P) plus the
  //    feed-forward rotated from the tracked frame into B.
  Eigen::Vector3d gain = params_.attitude_p;
  if (w_yaw > 1e-4) gain.z() /= w_yaw;
  Eigen::Vector3d rate = gain.cwiseProduct(error_B_) + (q.inverse() * qd) * ff_ref;
  // 5. Rate limits.
  rate_sp_B_ = rate.cwiseMax(-params_.rate_max).cwiseMin(params_.rate_max);
  return true;
}

}  // namespace board
}  // namespace aerial_phri
