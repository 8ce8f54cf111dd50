#pragma once
/**
 * @file cascaded_pid_controller.h
 * @brief Cascaded PID for a quadrotor in the manner of the Crazyflie firmware
 *        (position_controller_pid.c + controller_pid.c / attitude_pid_controller.c):
 *        position P -> velocity PID -> (thrust vector, tilt limited) -> attitude P -> body-rate PID.
 *
 * Our gains, acceleration-level (multiplied by the model's m and I): the firmware's
 * PWM-scaled gains do not carry over. The attitude stage uses the SO(3) error e_R of
 * attitude_error.h instead of the firmware's Euler differences. An underactuated law: tracks
 * position and yaw, ignores (and reports) a roll/pitch reference.
 *   v_sp    = sat(v_d + Kp_p (p_d - p), v_max)
 *   a_c     = a_d + Kp_v e + Ki_v int e - Kd_v LPF(d(v)/dt),  e = v_sp - v   (D on measurement)
 *   T_W     = m (a_c + g e_z) + force_ff - compensation_force -> b3_c (tilt <= max_tilt), R_c with
 *             the reference yaw
 *   f       = T_W . R e_z
 *   rate_sp = sat(-Kp_att e_R(R_c, R) + R^T R_c Omega_c, rate_max)
 *   M       = I (Kp_r e_w + Ki_r int e_w - Kd_r LPF(d omega/dt)) + omega x I omega,  e_w = rate_sp - omega
 */
#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/control/wrench_controller.h"

namespace aerial_phri {

class CascadedPidController : public WrenchController {
 public:
  CascadedPidController(const VehicleParams& model, const CascadedPidGains& gains);

  std::string name() const override { return CascadedPidGains::kLaw; }
  bool isUnderactuated() const override { return true; }
  const CascadedPidGains& gains() const { return gains_; }
  /// Live tuning (docs/live_tuning.md): gains from the next update() on; the law's state
  /// (integrators, filters, adaptive gains) is kept. The caller validated them.
  void setGains(const CascadedPidGains& gains) {
    gains_ = gains;
  }
  /// Last body-rate setpoint, rad/s, body.
  const Eigen::Vector3d& rateSetpoint() const { return rate_sp_; }

 protected:
  bool computeWrench(const ControlState& x, const ControlReference& r, double dt,
                     BodyWrench* wrench) override;
  void resetLaw() override;

 private:
  CascadedPidGains gains_;
  double mass_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d int_v_ = Eigen::Vector3d::Zero();      // m/s * s
  Eigen::Vector3d int_w_ = Eigen::Vector3d::Zero();      // rad/s * s
  Eigen::Vector3d v_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_dot_filt_ = Eigen::Vector3d::Zero();  // m/s^2, low-passed d(v)/dt
  Eigen::Vector3d omega_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_dot_filt_ = Eigen::Vector3d::Zero();
  bool have_prev_ = false;
  Eigen::Vector3d rate_sp_ = Eigen::Vector3d::Zero();
};

}  // namespace aerial_phri
