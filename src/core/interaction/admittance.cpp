#include "aerial_phri/interaction/admittance.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "aerial_phri/common/so3.h"

namespace aerial_phri {

namespace {

bool finiteField(const Eigen::Vector3d& v, const char* name, std::string* reason) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v(i))) {
      std::ostringstream os;
      os << name << "[" << i << "] is not finite";
      *reason = os.str();
      return false;
    }
  }
  return true;
}

}  // namespace

Admittance::Admittance(const AdmittanceParams& params) : params_(params) {
  const std::string error = params_.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  for (int i = 0; i < 6; ++i)
    axes_[i].setParameters(params_.mass(i), params_.damping(i), params_.stiffness(i));
  shaped_ = nominal_;
}

std::string Admittance::setParams(const AdmittanceParams& params) {
  AdmittanceParams p = params;
  p.shape_roll_pitch = params_.shape_roll_pitch;  // a property of the vehicle, not a setting
  const std::string error = p.validate();
  if (!error.empty()) return error;
  params_ = p;
  for (int i = 0; i < 6; ++i) axes_[i].setParameters(params_.mass(i), params_.damping(i), params_.stiffness(i));
  return "";
}

void Admittance::setWrench(const Eigen::Vector3d& force_B, const Eigen::Vector3d& torque_B,
                           const Eigen::Matrix3d& R_W_B) {
  force_B_ = force_B;
  torque_B_ = torque_B;
  R_W_B_ = R_W_B;
}

void Admittance::clearWrench() {
  force_B_.setZero();
  torque_B_.setZero();
  R_W_B_.setIdentity();
}

void Admittance::reset() {
  for (auto& axis : axes_) axis.setState(0.0, 0.0);
  applied_force_W_.setZero();
  applied_torque_B_.setZero();
  saturated_ = false;
}

bool Admittance::wrenchAboveDeadband() const {
  const Eigen::Vector3d force_W = R_W_B_ * force_B_;
  Eigen::Vector3d torque = torque_B_;
  if (!params_.shape_roll_pitch) torque.head<2>().setZero();
  return force_W.norm() > params_.force_deadband || torque.norm() > params_.torque_deadband;
}

Eigen::Vector3d Admittance::displacement_W() const {
  return Eigen::Vector3d(axes_[0].value(), axes_[1].value(), axes_[2].value());
}

Eigen::Vector3d Admittance::displacementRate_W() const {
  return Eigen::Vector3d(axes_[0].rate(), axes_[1].rate(), axes_[2].rate());
}

Eigen::Vector3d Admittance::rotationDisplacement() const {
  return Eigen::Vector3d(axes_[3].value(), axes_[4].value(), axes_[5].value());
}

Eigen::Matrix3d Admittance::rotationDisplacementMatrix() const {
  return expSO3(rotationDisplacement());
}

bool Admittance::update(double dt) {
  // --- validate every input before touching the state ----------------------------------------
  std::string reason;
  if (!std::isfinite(dt) || dt < 0.0) {
    reject_reason_ = "dt must be finite and >= 0, got " + std::to_string(dt);
    return false;
  }
  if (!finiteField(force_B_, "wrench.force_B", &reason) ||
      !finiteField(torque_B_, "wrench.torque_B", &reason) ||
      !finiteField(nominal_.p_W, "nominal.p_W", &reason) ||
      !finiteField(nominal_.v_W, "nominal.v_W", &reason) ||
      !finiteField(nominal_.a_W, "nominal.a_W", &reason) ||
      !finiteField(nominal_.omega_W, "nominal.omega_W", &reason) ||
      !finiteField(nominal_.omega_dot_W, "nominal.omega_dot_W", &reason)) {
    reject_reason_ = reason;
    return false;
  }
  if (!R_W_B_.allFinite() || (R_W_B_.transpose() * R_W_B_ - Eigen::Matrix3d::Identity()).norm() > 1e-3) {
    reject_reason_ = "wrench.R_W_B is not a rotation";
    return false;
  }
  if (!nominal_.R_W_B.allFinite() ||
      (nominal_.R_W_B.transpose() * nominal_.R_W_B - Eigen::Matrix3d::Identity()).norm() > 1e-3) {
    reject_reason_ = "nominal.R_W_B is not a rotation";
    return false;
  }
  if (force_B_.norm() > params_.max_force) {
    reject_reason_ = "wrench.force_B has norm " + std::to_string(force_B_.norm()) +
                     " N > admittance/max_force " + std::to_string(params_.max_force);
    return false;
  }
  if (torque_B_.norm() > params_.max_torque) {
    reject_reason_ = "wrench.torque_B has norm " + std::to_string(torque_B_.norm()) +
                     " N m > admittance/max_torque " + std::to_string(params_.max_torque);
    return false;
  }
  reject_reason_.clear();

  // --- input: deadband, masking, stiff mode ---------------------------------------------------
  Eigen::Vector3d force_W = R_W_B_ * force_B_;
  Eigen::Vector3d torque = torque_B_;
  roll_pitch_ignored_ = false;
  if (!params_.shape_roll_pitch) {
    roll_pitch_ignored_ = torque.head<2>().norm() > params_.torque_deadband;
    torque.head<2>().setZero();
  }
  if (force_W.norm() <= params_.force_deadband) force_W.setZero();
  if (torque.norm() <= params_.torque_deadband) torque.setZero();
  if (!compliant_) {
    force_W.setZero();
    torque.setZero();
  }
  applied_force_W_ = force_W;
  applied_torque_B_ = torque;
  Eigen::Matrix<double, 6, 1> w;
  w << force_W, torque;

  // --- exact ZOH step per axis, then saturation without windup --------------------------------
  saturated_ = false;
  Eigen::Matrix<double, 6, 1> accel;
  for (int i = 0; i < 6; ++i) {
    AdmittanceAxis& axis = axes_[i];
    if (!params_.shape_roll_pitch && (i == 3 || i == 4)) {
      axis.setState(0.0, 0.0);
      accel(i) = 0.0;
      continue;
    }
    axis.step(dt, w(i));
    double e = axis.value(), de = axis.rate();
    bool clamped = false;
    const double e_max = params_.max_displacement(i), v_max = params_.max_velocity(i);
    if (std::abs(de) > v_max) {
      de = std::copysign(v_max, de);
      clamped = true;
    }
    if (std::abs(e) >= e_max) {
      e = std::copysign(e_max, e);
      if (de * e > 0.0) de = 0.0;  // no motion (and no stored momentum) into the limit
      clamped = true;
    }
    if (clamped) {
      axis.setState(e, de);
      saturated_ = true;
    }
    accel(i) = axis.acceleration(w(i));
    // At a displacement limit the reference does not accelerate further into it.
    if (std::abs(e) >= e_max && accel(i) * e > 0.0) accel(i) = 0.0;
  }

  // --- shaped reference ----------------------------------------------------------------------
  shaped_ = nominal_;
  shaped_.p_W = nominal_.p_W + displacement_W();
  shaped_.v_W = nominal_.v_W + displacementRate_W();
  shaped_.a_W = nominal_.a_W + accel.head<3>();
  // R_shaped = R_nominal Exp(xi): a rotation applied to the nominal attitude (never Euler sums).
  const Eigen::Vector3d xi = rotationDisplacement();
  const Eigen::Vector3d xi_dot(axes_[3].rate(), axes_[4].rate(), axes_[5].rate());
  const Eigen::Vector3d xi_ddot = accel.tail<3>();
  const Eigen::Matrix3d R = orthonormalize(nominal_.R_W_B * expSO3(xi));
  shaped_.R_W_B = R;
  // omega_B = R_e^T omega_nominal_B + xi_dot, so in world omega_W = omega_nominal_W + R xi_dot
  // and omega_dot_W = omega_dot_nominal_W + R (omega_B x xi_dot + xi_ddot).
  shaped_.omega_W = nominal_.omega_W + R * xi_dot;
  const Eigen::Vector3d omega_B = R.transpose() * shaped_.omega_W;
  shaped_.omega_dot_W = nominal_.omega_dot_W + R * (omega_B.cross(xi_dot) + xi_ddot);
  return true;
}

}  // namespace aerial_phri
