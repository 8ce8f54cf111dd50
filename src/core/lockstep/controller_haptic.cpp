// ControllerHaptic: the controller's haptic mode (controller_haptic.h, docs/haptics.md).
#include "aerial_phri/lockstep/controller_haptic.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "aerial_phri/common/format.h"
#include "aerial_phri/common/so3.h"
#include "aerial_phri/lockstep/input_limits.h"
#include "aerial_phri/lockstep/stamp.h"

namespace aerial_phri {
namespace lockstep {

ControllerHaptic::ControllerHaptic(const ControllerHapticSettings& settings, const VehicleParams& model,
                                   bool fully_actuated, int64_t jump_tolerance_ns)
    : settings_(settings),
      mass_(model.mass),
      renderer_([&] {
        HapticRendererParams p = settings.renderer;
        p.fully_actuated = fully_actuated;
        return p;
      }()),
      hold_(settings.hold),
      wrenches_(kControllerInputDepth, jump_tolerance_ns) {
  settings_.renderer.fully_actuated = fully_actuated;
  // The rotors deliver the law's force through the motors' first-order lag: the slowest motor.
  for (const Rotor& r : model.rotors) motor_tau_ = std::max(motor_tau_, r.time_constant);
}

StampedBuffer<HapticWrench>::Insertion ControllerHaptic::wrench(int64_t stamp_ns, const HapticWrench& w,
                                                                const std::function<bool(int64_t)>& went_back) {
  return wrenches_.insert(stamp_ns, w, went_back);
}

void ControllerHaptic::imu(int64_t stamp_ns, const Eigen::Vector3d& f_B) {
  if (!f_B.allFinite()) return;  // the IMU's own check names it
  if (!imu_.empty() && stamp_ns <= imu_.back().first) {
    if (stamp_ns < imu_.back().first) imu_.clear();  // time went back
    else imu_.pop_back();
  }
  imu_.emplace_back(stamp_ns, f_B);
  while (imu_.size() > kControllerInputDepth) imu_.pop_front();
}

void ControllerHaptic::apply(int64_t stamp, bool armed, const ControlState& x, WrenchController* law,
                             TrajectoryPoint* point, ParticipantEvents* events) {
  const double t = durationSec(stamp);
  const bool active = armed && t >= settings_.start;
  if (!active) {
    if (engaged_) events->info("haptic_off", format("haptic rendering off at t = %.3f s", t));
    engaged_ = false;
    hold_.reset(t);
    have_hand_force_ = false;
    last_rendered_B_.setZero();
    law->setWrenchCompensation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    return;
  }
  if (!engaged_) {
    events->info("haptic_on", format("haptic rendering on at t = %.3f s: holding the pose loosely at (%.3f, %.3f, "
                                     "%.3f) m", t, x.p_W.x(), x.p_W.y(), x.p_W.z()));
    hold_.reset(t);  // the hand's reaction builds up first: no release check yet
  }
  engaged_ = true;

  // --- does the hand hold the vehicle? The accelerometer (IMU t_{k-1}) feels the rotors' force
  // plus the hand's: F_hand = m f_imu - F_rotors (the law's last demand), low-passed.
  const double f_min = settings_.release_force > 0.0 ? settings_.release_force : 0.02 * mass_ * kGravity;
  for (auto it = imu_.rbegin(); it != imu_.rend(); ++it) {
    if (it->first >= stamp) continue;
    if (have_hand_force_ && it->first <= imu_stamp_) break;  // already used
    const double dt = have_hand_force_ ? durationSec(it->first - imu_stamp_) : 0.0;
    // Thrust ~ Omega^2 lags like Omega for small changes: compare the accelerometer with that.
    if (!have_hand_force_) rotor_force_lag_B_ = law->force_B();
    else rotor_force_lag_B_ += (1.0 - std::exp(-dt / std::max(motor_tau_, 1e-3))) * (law->force_B() - rotor_force_lag_B_);
    const Eigen::Vector3d meas = mass_ * it->second - rotor_force_lag_B_;
    const double alpha = have_hand_force_ ? 1.0 - std::exp(-dt / settings_.release_filter) : 1.0;
    hand_force_B_ += alpha * (meas - hand_force_B_);
    have_hand_force_ = true;
    imu_stamp_ = it->first;
    break;
  }
  // Share of the reaction to `force_B` (what the rotors push the hand with) the hand returns.
  auto heldShare = [this](const Eigen::Vector3d& force_B) { return -hand_force_B_.dot(force_B) / force_B.squaredNorm(); };
  if (hold_.held()) {
    const bool significant = have_hand_force_ && last_rendered_B_.norm() > f_min;
    const double share = significant ? heldShare(last_rendered_B_) : 0.0;
    if (hold_.update(t, significant, share) == HandHoldDetector::Event::kLetGo) {
      hold_p_W_ = x.p_W;
      hold_yaw_ = rollPitchYaw(x.R_W_B)(2);
      events->warn("haptic_let_go",
                   format("haptic: the hand let go at t = %.3f s (the accelerometer felt below %.0f %% of the reaction "
                          "to the rendered force for %.3f s, now %.0f %% of %.3f N): rendering nothing, hovering level "
                          "at (%.3f, %.3f, %.3f) m until a hand pushes against it",
                          t, 100.0 * hold_.params().release_share, hold_.params().dwell, 100.0 * share,
                          last_rendered_B_.norm(), x.p_W.x(), x.p_W.y(), x.p_W.z()),
                   false);
    }
  }

  // --- the desired wrench on the hand, stamped t_{k-1} ---
  const auto* w = wrenches_.newestBefore(stamp);
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero(), torque_B = Eigen::Vector3d::Zero();
  if (w && durationSec(stamp - w->stamp_ns) <= settings_.timeout) {
    if (stale_) events->info("haptic_fresh", format("haptic/wrench_desired fresh again at t = %.3f s", t));
    stale_ = false;
    const Eigen::Matrix3d R_B_W = x.R_W_B.transpose();
    const HapticWrench& h = w->value;
    renderer_.setDesiredWrench(h.world ? Eigen::Vector3d(R_B_W * h.force) : h.force,
                               h.world ? Eigen::Vector3d(R_B_W * h.torque) : h.torque);
    if (renderer_.update()) {
      force_B = renderer_.rotorForce_B();
      torque_B = renderer_.rotorTorque_B();
      if (renderer_.droppedComponents())
        events->warn("haptic_dropped", format("haptic/wrench_desired asks for %s, which %s cannot render: not rendered",
                                              renderer_.unrenderedNames().c_str(), law->name().c_str()));
    } else {
      events->warn("haptic_rejected", "haptic/wrench_desired rejected: " + renderer_.rejectReason() + "; rendering zero");
    }
  } else {
    if (!stale_)
      events->warn("haptic_stale_once",
                   format("haptic/wrench_desired stale at t = %.3f s (none newer than ~haptic_timeout %.3f s): "
                          "rendering zero", t, settings_.timeout),
                   false);
    stale_ = true;
    events->warn("haptic_stale", "haptic/wrench_desired stale: rendering zero");
  }

  // Released: take hold again once nothing needs the hand or the hand pushes against the hover
  // the way the environment resists (its reaction is >= the hold share of what would be rendered).
  if (!hold_.held()) {
    const bool idle = force_B.norm() <= f_min;
    const bool significant = have_hand_force_ && !idle;
    if (hold_.update(t, significant, significant ? heldShare(force_B) : 0.0, idle) == HandHoldDetector::Event::kHeld)
      events->info("haptic_held", format("haptic: held again at t = %.3f s: rendering", t));
  }
  if (!hold_.held()) {
    point->p_W = hold_p_W_;
    point->R_W_B = rotationFromRollPitchYaw(0.0, 0.0, hold_yaw_);
    force_B.setZero();
    torque_B.setZero();
  } else {
    point->p_W = x.p_W;  // loose hold: the hand positions the vehicle; the law only damps
    point->R_W_B = settings_.renderer.fully_actuated ? x.R_W_B
                                                     : rotationFromRollPitchYaw(0.0, 0.0, rollPitchYaw(x.R_W_B)(2));
  }
  point->v_W.setZero();
  point->a_W.setZero();
  point->jerk_W.setZero();
  point->snap_W.setZero();
  point->omega_W.setZero();
  point->omega_dot_W.setZero();
  last_rendered_B_ = force_B;
  // The compensation is a wrench acting on the vehicle that the law cancels: minus what the
  // rotors must add (force in world, torque in body).
  law->setWrenchCompensation(-(x.R_W_B * force_B), -torque_B);
}

}  // namespace lockstep
}  // namespace aerial_phri
