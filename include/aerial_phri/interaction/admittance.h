#pragma once
/**
 * @file admittance.h
 * @brief Admittance reference shaper (docs/conventions.md "Estimation and interaction conventions"): the
 *        vehicle yields to an estimated external wrench like a chosen mass-spring-damper, by
 *        displacing the reference it is asked to fly from the nominal one.
 *
 * Translation (world): M_t e'' + D_t e' + K_t e = force_W = R_W_B force_B, e = p_shaped - p_nominal.
 * Rotation (shaped body axes): the displacement is a rotation R_e applied to the nominal attitude,
 * R_shaped = R_nominal R_e, with R_e = Exp(xi), and M_r xi'' + D_r xi' + K_r xi = torque_B per axis.
 * xi are the exponential coordinates of SO(3) at the nominal attitude, so the spring torque is
 * K_r Log(R_e) (a geodesic spring: steady state rotates by |tau|/K about the torque axis) and the
 * shaped attitude is always a composition of rotations, never a sum of Euler angles. For a fixed
 * axis (every test push) this is the exact rotation dynamics and every steady state is exact;
 * when the torque axis turns, the rate of xi is taken as the body rate of R_e, neglecting the
 * Jacobian of Exp (J_r^-1 = I + hat(xi)/2 + ...: an error of |xi|/2 on the rate component off
 * the displacement axis, 5 % at 0.1 rad).
 *
 * Integration: each axis by its exact zero-order-hold discretisation (AdmittanceAxis), the
 * wrench held over the step as it is between two lockstep states. Saturation: displacement and
 * velocity are clamped after each step and the velocity into a reached limit is zeroed, so
 * holding a limit stores nothing (no windup). Deadband: |force_W| <= force_deadband and
 * |torque| <= torque_deadband count as no wrench (released: the spring brings the reference
 * back to the nominal one). Stiff mode (setCompliant(false)): the input is zero, so the
 * displacement decays along the same critically damped dynamics to the nominal reference, with
 * no jump.
 *
 * API (as WrenchController): setters -> update(dt) -> const getters. Units SI, rad.
 */
#include <string>

#include <Eigen/Dense>

#include "aerial_phri/interaction/admittance_axis.h"
#include "aerial_phri/interaction/admittance_params.h"
#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {

class Admittance {
 public:
  /// Throws std::invalid_argument with validate()'s message if params are invalid.
  explicit Admittance(const AdmittanceParams& params);

  // --- setters --------------------------------------------------------------------------------
  /// The nominal reference (everything in world).
  void setNominal(const TrajectoryPoint& nominal) { nominal_ = nominal; }
  /// The estimated external wrench acting on the vehicle at the CoM, body frame (force_B N,
  /// torque_B N m), and the attitude R_W_B it was estimated at (rotates the force into world).
  void setWrench(const Eigen::Vector3d& force_B, const Eigen::Vector3d& torque_B,
                 const Eigen::Matrix3d& R_W_B);
  /// No estimate (missing, stale, rejected): zero wrench.
  void clearWrench();
  /// true: comply (default); false: stiff, the displacement decays to zero.
  void setCompliant(bool compliant) { compliant_ = compliant; }
  /// Live tuning (docs/live_tuning.md): new M, D, K, deadbands and limits from the next update()
  /// on; the displacement state is kept (then clamped to the new limits). Invalid params:
  /// returns validate()'s message and keeps the old ones. shape_roll_pitch is kept.
  std::string setParams(const AdmittanceParams& params);

  // --- update ---------------------------------------------------------------------------------
  /**
   * Advances the displacement by dt (s) with the wrench set above held, then forms shaped().
   * dt == 0 recomputes shaped() from the current state without advancing it.
   * Returns false and changes nothing if dt < 0 or non-finite, if the nominal reference or the
   * wrench is non-finite or R_W_B not a rotation, or if |force| > max_force or |torque| >
   * max_torque; rejectReason() then names the field, e.g. "wrench.force_B[1] is not finite".
   */
  bool update(double dt);

  /// Displacement and its rate to zero (shaped() = nominal at the next update).
  void reset();

  // --- getters --------------------------------------------------------------------------------
  /// The reference to fly: nominal + displacement (pose, twist, acceleration in world).
  const TrajectoryPoint& shaped() const { return shaped_; }
  /// e = p_shaped - p_nominal, m, world.
  Eigen::Vector3d displacement_W() const;
  /// e', m/s, world.
  Eigen::Vector3d displacementRate_W() const;
  /// xi = Log(R_e), rad, shaped body axes (R_shaped = R_nominal Exp(xi)).
  Eigen::Vector3d rotationDisplacement() const;
  /// R_e = R_nominal^T R_shaped.
  Eigen::Matrix3d rotationDisplacementMatrix() const;
  /// The wrench the last update used after deadband and masking: force_W (N), torque (N m).
  const Eigen::Vector3d& appliedForce_W() const { return applied_force_W_; }
  const Eigen::Vector3d& appliedTorque_B() const { return applied_torque_B_; }
  /// True if the last update's torque had roll/pitch components above the deadband that an
  /// underactuated configuration (shape_roll_pitch = false) ignored; the node warns once.
  bool rollPitchTorqueIgnored() const { return roll_pitch_ignored_; }
  /// True if the wrench set last is above the deadband (|force_W| > force_deadband or |torque|
  /// > torque_deadband, roll/pitch masked when underactuated): what update() would shape when
  /// compliant. False for a non-finite wrench (update() rejects it). AdmittanceEngagement
  /// engages only when this is false.
  bool wrenchAboveDeadband() const;
  /// True if any axis sat at its displacement or velocity limit after the last update.
  bool saturated() const { return saturated_; }
  bool compliant() const { return compliant_; }
  const std::string& rejectReason() const { return reject_reason_; }
  const AdmittanceParams& params() const { return params_; }

 private:
  AdmittanceParams params_;
  AdmittanceAxis axes_[6];
  TrajectoryPoint nominal_, shaped_;
  Eigen::Vector3d force_B_ = Eigen::Vector3d::Zero(), torque_B_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_W_B_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d applied_force_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d applied_torque_B_ = Eigen::Vector3d::Zero();
  bool compliant_ = true;
  bool roll_pitch_ignored_ = false;
  bool saturated_ = false;
  std::string reject_reason_;
};

}  // namespace aerial_phri
