#pragma once
/**
 * @file wrench_controller.h
 * @brief The one interface behind which every flight-control law sits (cascaded_pid, geometric,
 *        feedback_linearization, super_twisting), so the node can hold any of them.
 *
 * PX4-style: setters -> update(dt) -> const getters. The output is the desired wrench acting on
 * the vehicle at the CoM, in the body frame: force_B (N), torque_B (N m). Turn it into rotor
 * speeds with Allocator (allocator.h). The model the law uses (mass, inertia, rotors) is the one
 * it is constructed with; scale it to test model mismatch.
 */
#include <memory>
#include <string>

#include "aerial_phri/control/control_types.h"
#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {

class WrenchController {
 public:
  virtual ~WrenchController() = default;

  /// The law's name as used in config files and the factory ("cascaded_pid", "geometric",
  /// "feedback_linearization", "super_twisting").
  virtual std::string name() const = 0;

  // --- setters --------------------------------------------------------------------------------
  void setState(const ControlState& state) { state_ = state; }
  void setReference(const ControlReference& reference) { reference_ = reference; }
  /// false: integrators and adaptive gains hold their values (on the ground, disarmed, during a
  /// failsafe), the law still produces an output. Default true.
  void setIntegrationEnabled(bool enabled) { integration_enabled_ = enabled; }
  /// Anti-windup: pass Allocator::saturated() of the previous allocation. While true, the
  /// integrators and adaptive gains hold (the demand they would grow is not being produced).
  void setAllocationSaturated(bool saturated) { allocation_saturated_ = saturated; }
  /**
   * Disturbance feedback (the haptic-interface paper: the acceleration-based estimate fed back to the controller):
   * an estimated external wrench acting on the vehicle that the law cancels. force_W (N, world,
   * at the CoM) is subtracted from the force the law demands *before* it derives thrust direction
   * and attitude from it (so an underactuated law tilts against it); torque_B (N m, body) is
   * subtracted from its torque demand. Zero (the default) disables it; non-finite values make
   * update() return false.
   */
  void setWrenchCompensation(const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_B) {
    compensation_force_W_ = force_W;
    compensation_torque_B_ = torque_B;
  }

  // --- update ---------------------------------------------------------------------------------
  /**
   * Computes the wrench for the state and reference set above, dt (s) after the previous update.
   * dt == 0 (a repeated state) recomputes without advancing integrators or adaptive gains.
   * Returns false and keeps the previous output (and the internal memory) untouched if any input
   * is non-finite, if dt < 0 or non-finite, or if R_W_B is not a rotation (|R^T R - I| > 1e-3);
   * rejectReason() then names the field, e.g. "reference.p_W[1] is not finite".
   */
  bool update(double dt);
  /// Shorthand: setState(state); setReference(reference); update(dt).
  bool update(const ControlState& state, const ControlReference& reference, double dt) {
    setState(state);
    setReference(reference);
    return update(dt);
  }

  /// Clears integrators, adaptive gains, filters and the output (zero wrench).
  void reset();

  // --- getters --------------------------------------------------------------------------------
  /// Desired wrench on the vehicle at the CoM, body frame (force N; torque N m).
  const BodyWrench& wrench() const { return wrench_; }
  const Eigen::Vector3d& force_B() const { return wrench_.force_B; }
  const Eigen::Vector3d& torque_B() const { return wrench_.torque_B; }
  Vector6d wrenchVector() const { return toVector(wrench_); }

  /// Last update's position error p - p_ref, m, world.
  const Eigen::Vector3d& positionError_W() const { return e_p_W_; }
  /// Last update's attitude error e_R = 1/2 vee(R_c^T R - R^T R_c) (Lee et al. 2010 eq. 10),
  /// body frame, dimensionless (|e_R| = sin(angle)); R_c is the attitude the law commanded
  /// (for a quadrotor: the one its thrust direction needs, not the reference's roll/pitch).
  const Eigen::Vector3d& attitudeError() const { return e_R_; }
  /// Geodesic angle ||log(R_c^T R)|| between commanded and measured attitude, rad.
  double attitudeErrorAngle() const { return attitude_error_angle_; }

  /// The attitude the last update commanded, R_c (body -> world): for a fully-actuated law the
  /// reference attitude, for a quadrotor the one its thrust direction needs (attitude-level
  /// output for a flight board, `command/attitude_thrust`).
  const Eigen::Matrix3d& commandedAttitude() const { return R_c_; }
  /// The body rate the last update commanded, Omega_c (rad/s, body; the law's feed-forward).
  const Eigen::Vector3d& commandedBodyRate() const { return omega_c_; }

  /// True for a law that tracks only position and yaw (the quadrotor laws).
  virtual bool isUnderactuated() const = 0;
  /// True if the last accepted reference asked for roll or pitch (|tilt of R_ref| > 1e-3 rad)
  /// that an underactuated law ignored; the node throttles a warning on it.
  bool rollPitchReferenceIgnored() const { return roll_pitch_ignored_; }
  /// Why the last update returned false (empty after a successful update).
  const std::string& rejectReason() const { return reject_reason_; }

  const ControlState& state() const { return state_; }
  const ControlReference& reference() const { return reference_; }
  const VehicleParams& model() const { return model_; }

 protected:
  explicit WrenchController(const VehicleParams& model) : model_(model) {}

  /// The law proper. Inputs are finite and dt >= 0 (dt == 0: do not advance memory). Writes the
  /// wrench and sets the diagnostic members e_p_W_, e_R_, attitude_error_angle_,
  /// roll_pitch_ignored_. May return false (with reject_reason_ set) to keep the last output.
  virtual bool computeWrench(const ControlState& x, const ControlReference& r, double dt,
                             BodyWrench* wrench) = 0;
  /// Law-specific part of reset().
  virtual void resetLaw() = 0;

  /// Integrators and adaptive gains may advance: enabled and the allocation not saturated.
  bool integrationEnabled() const { return integration_enabled_ && !allocation_saturated_; }

  VehicleParams model_;
  Eigen::Vector3d e_p_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_R_ = Eigen::Vector3d::Zero();
  double attitude_error_angle_ = 0.0;
  Eigen::Matrix3d R_c_ = Eigen::Matrix3d::Identity();  // set by computeWrench()
  Eigen::Vector3d omega_c_ = Eigen::Vector3d::Zero();  // set by computeWrench()
  // Disturbance feedback (setWrenchCompensation): applied by each law in computeWrench().
  Eigen::Vector3d compensation_force_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d compensation_torque_B_ = Eigen::Vector3d::Zero();
  bool roll_pitch_ignored_ = false;
  std::string reject_reason_;

 private:
  ControlState state_;
  ControlReference reference_;
  BodyWrench wrench_;
  bool integration_enabled_ = true;
  bool allocation_saturated_ = false;
};

}  // namespace aerial_phri
