#pragma once
/**
 * @file acceleration_estimator.h
 * @brief Acceleration-based disturbance estimator of the haptic-interface paper ("We added a disturbance estimator
 *        ... observes the quadrotor acceleration and calculates the inertial forces via inverse
 *        dynamics ... the difference between the estimated forces and the controller input
 *        forces ... is then filtered"), with the seed's Newton-Euler equations and docs/conventions.md's
 *        errata (rotor inertia I_P in the gyroscopic term, torques from the cross product).
 *
 * Inverse dynamics in the body frame at the CoM:
 *   force:  w_f = m a_B - F(Omega),  a_B = accelerometer specific force (dv_W/dt + g e_z in body),
 *           so gravity needs no attitude;
 *   torque: w_t = I alpha_B + d/dt h_r + omega x (I omega + h_r) - H(Omega),
 *           alpha_B and d/dt h_r (the rotor reaction torque) from a filtered derivative of the gyro
 *           and of the measured rotor speeds.
 * Each component is low-pass filtered (first order, cut-off f_c per axis in Hz, exact
 * discretisation y_k = a y_{k-1} + (1 - a) x_k, a = exp(-2 pi f_c dt)). The derivatives are the
 * backward differences passed through the same filter, i.e. the filtered derivative
 * s w_c / (s + w_c) of the gyro, so every term of the torque residual has the same delay.
 * After a step wrench the estimate rises as 1 - e^{-2 pi f_c t}.
 * Force frame (wrench_estimator.h): with ForceFrame::kWorld the force residual R (m a_B - F) is
 * filtered per world axis and rotated back, R^T y_W.
 */
#include "aerial_phri/estimation/wrench_estimator.h"

namespace aerial_phri {

class AccelerationEstimator : public WrenchEstimator {
 public:
  /// cutoff_hz: f_c per axis (fx, fy, fz, tx, ty, tz), Hz, each > 0.
  AccelerationEstimator(const VehicleParams& model, const Vector6d& cutoff_hz, double gravity = kGravity,
                        ForceFrame force_frame = ForceFrame::kBody);

  std::string name() const override { return "acceleration"; }
  const Vector6d& cutoffHz() const { return cutoff_hz_; }
  /// Live tuning: f_c from the next step on (the filter state is kept), Hz, each > 0.
  void setCutoffHz(const Vector6d& cutoff_hz) { cutoff_hz_ = cutoff_hz; }

 protected:
  void initialize(const ObserverMeasurement& m, bool keep_residual) override;
  void step(const ObserverMeasurement& m, double dt, BodyWrench* wrench) override;
  BodyWrench residual_B(const Eigen::Matrix3d& R_W_B) const override;

 private:
  Vector6d cutoff_hz_;
  Eigen::Vector3d L_prev_ = Eigen::Vector3d::Zero();  // I omega + h_r at the previous sample
  Vector6d y_ = Vector6d::Zero();  // filtered residual: force in the force frame, torque in body
};

}  // namespace aerial_phri
