#include "aerial_phri/interaction/virtual_environment.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "aerial_phri/common/so3.h"

namespace aerial_phri {

VirtualEnvironment::VirtualEnvironment(const VirtualEnvironmentParams& params) : params_(params) {
  const std::string e = params_.validate();
  if (!e.empty()) throw std::invalid_argument(e);
  for (VirtualWallParams& w : params_.walls) w.normal_W.normalize();
  params_.spring.anchor_orientation_W.normalize();
  contact_.assign(params_.walls.size(), false);
  depth_.assign(params_.walls.size(), 0.0);
}

void VirtualEnvironment::setHandPose(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W) {
  p_W_ = p_W;
  q_W_ = q_W;
}

void VirtualEnvironment::setHandVelocity(const Eigen::Vector3d& v_W, const Eigen::Vector3d& omega_W) {
  v_W_ = v_W;
  omega_W_ = omega_W;
  have_velocity_ = true;
}

void VirtualEnvironment::reset() {
  have_prev_ = have_velocity_ = false;
  force_W_.setZero();
  torque_W_.setZero();
  contact_.assign(params_.walls.size(), false);
  depth_.assign(params_.walls.size(), 0.0);
  saturated_ = false;
  reject_reason_.clear();
}

bool VirtualEnvironment::update(double dt) {
  const bool given = have_velocity_;
  have_velocity_ = false;  // a given velocity is valid for this update only
  std::string why;
  if (!p_W_.allFinite()) why = "hand.p_W is not finite";
  else if (!q_W_.coeffs().allFinite() || std::abs(q_W_.norm() - 1.0) > 0.1)
    why = "hand.q_W is not a unit quaternion";
  else if (given && !v_W_.allFinite()) why = "hand.v_W is not finite";
  else if (given && !omega_W_.allFinite()) why = "hand.omega_W is not finite";
  else if (!std::isfinite(dt) || dt < 0.0) why = "dt = " + std::to_string(dt) + " s must be finite and >= 0";
  if (!why.empty()) {
    reject_reason_ = why;
    return false;
  }
  reject_reason_.clear();
  const Eigen::Quaterniond q = q_W_.normalized();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), omega = Eigen::Vector3d::Zero();
  if (given) {
    v = v_W_;
    omega = omega_W_;
  } else if (have_prev_ && dt > 0.0) {
    // Finite differences: v = dp/dt; omega (world) from R = exp(omega dt) R_prev.
    v = (p_W_ - p_prev_W_) / dt;
    omega = logSO3(R * q_prev_W_.toRotationMatrix().transpose()) / dt;
  } else if (have_prev_) {
    v = v_W_;  // dt == 0 (a repeated sample): keep the last estimate
    omega = omega_W_;
  }
  if (!given) {
    v_W_ = v;
    omega_W_ = omega;
  }
  p_prev_W_ = p_W_;
  q_prev_W_ = q;
  have_prev_ = true;

  Eigen::Vector3d f = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < params_.walls.size(); ++i) {
    const VirtualWallParams& w = params_.walls[i];
    // Penalty wall: depth behind the plane; the force pushes the hand out along n, never pulls.
    const double d = (w.point_W - p_W_).dot(w.normal_W);
    depth_[i] = d;
    contact_[i] = d > 0.0;
    if (d > 0.0) f += std::max(0.0, w.stiffness * d - w.damping * v.dot(w.normal_W)) * w.normal_W;
  }
  if (params_.spring_enabled) {
    const VirtualSpringParams& s = params_.spring;
    f += s.stiffness * (s.anchor_position_W - p_W_) - s.damping * v;
    // Rotational spring towards the anchor attitude, on SO(3): log(R_a R^T) is the world-frame
    // rotation vector that takes the hand to the anchor.
    c += s.rotational_stiffness * logSO3(s.anchor_orientation_W.toRotationMatrix() * R.transpose()) -
         s.rotational_damping * omega;
  }
  f -= params_.viscous_damping * v;
  c -= params_.viscous_rotational_damping * omega;
  saturated_ = false;
  if (f.norm() > params_.max_force) {
    f *= params_.max_force / f.norm();
    saturated_ = true;
  }
  if (c.norm() > params_.max_torque) {
    c *= params_.max_torque / c.norm();
    saturated_ = true;
  }
  force_W_ = f;
  torque_W_ = c;
  return true;
}

}  // namespace aerial_phri
