#include "aerial_phri/interaction/haptic_renderer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace aerial_phri {

constexpr const char* HapticRenderer::kComponentNames[6];

std::string HapticRendererParams::validate() const {
  std::ostringstream os;
  if (!handle_point_B.allFinite() || handle_point_B.norm() > 2.0)
    os << "`haptic_handle_point` must be finite with norm <= 2 m, got [" << handle_point_B.transpose() << "]";
  else if (!(std::isfinite(max_force) && max_force > 0.0))
    os << "`haptic_max_force` must be > 0, got " << max_force;
  else if (!(std::isfinite(max_torque) && max_torque > 0.0))
    os << "`haptic_max_torque` must be > 0, got " << max_torque;
  return os.str();
}

bool HapticRendererParams::setQuadLateral(const std::string& name) {
  if (name == "force") quad_lateral = QuadLateral::kForce;
  else if (name == "moment") quad_lateral = QuadLateral::kMoment;
  else return false;
  return true;
}

HapticRenderer::HapticRenderer(const HapticRendererParams& params) : params_(params) {
  const std::string e = params_.validate();
  if (!e.empty()) throw std::invalid_argument(e);
  if (params_.fully_actuated) {
    mask_.fill(true);
  } else {
    const bool force = params_.quad_lateral == HapticRendererParams::QuadLateral::kForce;
    mask_ = {force, force, true, !force, !force, true};
  }
}

void HapticRenderer::setDesiredWrench(const Eigen::Vector3d& force_on_hand_B,
                                      const Eigen::Vector3d& couple_on_hand_B) {
  desired_force_B_ = force_on_hand_B;
  desired_couple_B_ = couple_on_hand_B;
}

std::string HapticRenderer::unrenderedNames() const {
  std::string s;
  for (int i = 0; i < 6; ++i)
    if (!mask_[i]) s += (s.empty() ? "" : ", ") + std::string(kComponentNames[i]);
  return s;
}

bool HapticRenderer::update() {
  std::string why;
  if (!desired_force_B_.allFinite()) why = "haptic.force is not finite";
  else if (!desired_couple_B_.allFinite()) why = "haptic.torque is not finite";
  else if (desired_force_B_.norm() > params_.max_force)
    why = "|haptic.force| = " + std::to_string(desired_force_B_.norm()) + " N is above haptic_max_force " +
          std::to_string(params_.max_force) + " N";
  else if (desired_couple_B_.norm() > params_.max_torque)
    why = "|haptic.torque| = " + std::to_string(desired_couple_B_.norm()) + " N m is above haptic_max_torque " +
          std::to_string(params_.max_torque) + " N m";
  if (!why.empty()) {
    reject_reason_ = why;
    rotor_force_B_.setZero();
    rotor_torque_B_.setZero();
    rendered_force_B_.setZero();
    rendered_couple_B_.setZero();
    dropped_ = false;
    return false;
  }
  reject_reason_.clear();
  dropped_ = false;
  for (int i = 0; i < 3; ++i) {
    rendered_force_B_(i) = mask_[i] ? desired_force_B_(i) : 0.0;
    rendered_couple_B_(i) = mask_[3 + i] ? desired_couple_B_(i) : 0.0;
    if ((!mask_[i] && std::abs(desired_force_B_(i)) > 1e-9) ||
        (!mask_[3 + i] && std::abs(desired_couple_B_(i)) > 1e-9))
      dropped_ = true;
  }
  // Pseudostatics (the haptic-interface paper, corrected: docs/conventions.md): the hand feels the rotors' extra
  // force F and the couple M = tau - P x F, so tau = M + P x F.
  rotor_force_B_ = rendered_force_B_;
  rotor_torque_B_ = rendered_couple_B_ + params_.handle_point_B.cross(rendered_force_B_);
  return true;
}

}  // namespace aerial_phri
