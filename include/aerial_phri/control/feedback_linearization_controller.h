#pragma once
/**
 * @file feedback_linearization_controller.h
 * @brief Exact feedback linearisation and decoupling for a fully-actuated multirotor
 *        (Rajappa's thesis §5.3, with J of eq. 6.7), PID-type outer loops on position and attitude error.
 *
 * Rajappa's thesis eq. 6.6: (p_ddot_W; omega_dot_B) = f + J u, J = blkdiag(R/m, I^-1) [F; H]. With the
 * commanded accelerations (a_c, alpha_c), u = J^-1 ((a_c; alpha_c) - f) linearises and decouples
 * the six DoF. J^-1 = [F; H]^-1 blkdiag(m R^T, I), so this law outputs the wrench
 *   force_B  = m R^T (a_c + g e_z)                    (drift f: gravity)
 *   torque_B = I alpha_c + omega x I omega             (drift f: gyroscopic term of eq. 6.4)
 * and Allocator applies [F; H]^-1 (its pseudo-inverse equals the inverse for n = 6): the same u.
 *   a_c     = a_d - Kd e_v - Kp e_p - Ki int e_p        (Rajappa's thesis Table 5.2: K_p1, K_p2, K_p3)
 *             computed as PX4's PositionControl does, so that it can be saturated:
 *             v_sp = sat(v_d - Kp/Kd e_p, v_max), a_c = sat(a_d - Kd (v - v_sp) - Ki int e_p, a_max)
 *   alpha_c = omega_dot_ff - Kd e_omega - Kp e_R - Ki int e_R   (K_R1, K_R2, K_R3)
 * with e_R, e_omega of attitude_error.h (SO(3) errors instead of the seed's Euler differences).
 */
#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/control/attitude_acceleration_bound.h"
#include "aerial_phri/control/wrench_controller.h"

namespace aerial_phri {

class FeedbackLinearizationController : public WrenchController {
 public:
  /// model: the controller's model (mass kg, inertia kg m^2); gains must validate().
  FeedbackLinearizationController(const VehicleParams& model, const FeedbackLinearizationGains& gains);

  std::string name() const override { return FeedbackLinearizationGains::kLaw; }
  bool isUnderactuated() const override { return false; }
  const FeedbackLinearizationGains& gains() const { return gains_; }
  /// Live tuning (docs/live_tuning.md): gains from the next update() on; the law's state
  /// (integrators, filters, adaptive gains) is kept. The caller validated them.
  void setGains(const FeedbackLinearizationGains& gains) {
    gains_ = gains;
    alpha_bound_.setBounds(gains.attitude_alpha_max, gains.attitude_alpha_max_hold);
  }

  /// Integral of the position error, m s, world; of e_R, s, body.
  const Eigen::Vector3d& positionIntegral() const { return int_e_p_; }
  const Eigen::Vector3d& attitudeIntegral() const { return int_e_R_; }
  /// True if the last update's velocity setpoint or acceleration hit position/v_max, a_max.
  bool outerLoopSaturated() const { return outer_loop_saturated_; }

 protected:
  bool computeWrench(const ControlState& x, const ControlReference& r, double dt,
                     BodyWrench* wrench) override;
  void resetLaw() override;

 private:
  FeedbackLinearizationGains gains_;
  AttitudeAccelerationBound alpha_bound_;
  double mass_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d int_e_p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d int_e_R_ = Eigen::Vector3d::Zero();
  bool outer_loop_saturated_ = false;
};

}  // namespace aerial_phri
