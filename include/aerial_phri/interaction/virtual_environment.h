#pragma once
/**
 * @file virtual_environment.h
 * @brief The virtual world of the flying haptic interface (the haptic-interface paper, "flying robots used as
 *        haptic interfaces"): turns the hand's pose and velocity into the wrench the vehicle
 *        shall exert ON THE HAND, at the handle point, in the world frame (the sign of
 *        `haptic/wrench_desired`, docs/conventions.md).
 *
 * Effects (VirtualEnvironmentParams), summed, then saturated to max_force / max_torque:
 *  - wall i (one-sided, Colgate-style penalty): depth d = (point - p)·n; in contact (d > 0)
 *    f = max(0, k d - b v·n) n, so it pushes the hand out and never pulls;
 *  - spring: f = K (p_a - p) - D v, torque = K_r log(R_a R^T) - D_r omega (log on SO(3), world);
 *  - viscous field: f = -b v, torque = -b_r omega.
 * Units: m, m/s, rad/s, N, N m; all vectors in world.
 *
 * API (wrench_controller.h shape): setHandPose -> [setHandVelocity] -> update(dt) -> getters.
 * Without setHandVelocity the velocity is the finite difference of the poses over dt (zero on
 * the first update). Non-finite input, a non-unit quaternion or dt < 0 makes update return false,
 * keeps the last output and names the field in rejectReason().
 */
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aerial_phri/interaction/virtual_environment_params.h"

namespace aerial_phri {

class VirtualEnvironment {
 public:
  /// Throws std::invalid_argument with validate()'s message for invalid parameters.
  explicit VirtualEnvironment(const VirtualEnvironmentParams& params);

  // --- setters ---
  void setHandPose(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W);
  /// Hand velocity (m/s) and angular velocity (rad/s), world. Valid for the next update only.
  void setHandVelocity(const Eigen::Vector3d& v_W, const Eigen::Vector3d& omega_W);

  // --- update ---
  bool update(double dt);
  /// Forgets the previous pose (finite differences restart) and zeroes the output.
  void reset();

  // --- getters ---
  /// N, on the hand, world, at the handle point (after saturation).
  const Eigen::Vector3d& force_W() const { return force_W_; }
  /// N m, couple on the hand, world (after saturation).
  const Eigen::Vector3d& torque_W() const { return torque_W_; }
  /// Per wall: in contact at the last update.
  const std::vector<bool>& wallContact() const { return contact_; }
  /// Per wall: penetration depth at the last update, m (<= 0: free).
  const std::vector<double>& wallDepth() const { return depth_; }
  bool saturated() const { return saturated_; }
  const std::string& rejectReason() const { return reject_reason_; }
  const VirtualEnvironmentParams& params() const { return params_; }

 private:
  VirtualEnvironmentParams params_;
  Eigen::Vector3d p_W_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_W_ = Eigen::Quaterniond::Identity();
  bool have_velocity_ = false;
  Eigen::Vector3d v_W_ = Eigen::Vector3d::Zero(), omega_W_ = Eigen::Vector3d::Zero();
  bool have_prev_ = false;
  Eigen::Vector3d p_prev_W_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_prev_W_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d force_W_ = Eigen::Vector3d::Zero(), torque_W_ = Eigen::Vector3d::Zero();
  std::vector<bool> contact_;
  std::vector<double> depth_;
  bool saturated_ = false;
  std::string reject_reason_;
};

}  // namespace aerial_phri
