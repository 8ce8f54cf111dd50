#pragma once
// Private to the fully-actuated laws: the exact feedback linearisation and decoupling of Rajappa's thesis
// eq. 6.6-6.7, written once. Given the commanded linear acceleration a_c (m/s^2, world) and angular
// acceleration alpha_c (rad/s^2, body), the body wrench that produces them on the controller's
// model: wrench = blkdiag(m R^T, I) ((a_c; alpha_c) - f), f = (-g e_z; -I^-1 (omega x I omega)),
// plus the reference's wrench feedforward, minus the disturbance-feedback compensation
// (WrenchController::setWrenchCompensation: an estimated external wrench the law cancels).
#include <Eigen/Core>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/control_types.h"
#include "aerial_phri/dynamics/multirotor_state.h"

namespace aerial_phri {
namespace detail {

inline BodyWrench exactLinearization(double mass, const Eigen::Matrix3d& inertia,
                                     const ControlState& x, const ControlReference& r,
                                     const Eigen::Vector3d& a_c_W, const Eigen::Vector3d& alpha_c_B,
                                     const Eigen::Vector3d& compensation_force_W,
                                     const Eigen::Vector3d& compensation_torque_B) {
  BodyWrench w;
  const Eigen::Vector3d force_W = mass * (a_c_W + kGravity * Eigen::Vector3d::UnitZ()) +
                                  r.force_ff_W - compensation_force_W;
  w.force_B = x.R_W_B.transpose() * force_W;
  w.torque_B = inertia * alpha_c_B + x.omega_B.cross(inertia * x.omega_B) + r.torque_ff_B -
               compensation_torque_B;
  return w;
}

}  // namespace detail
}  // namespace aerial_phri
