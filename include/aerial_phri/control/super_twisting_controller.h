#pragma once
/**
 * @file super_twisting_controller.h
 * @brief Adaptive super-twisting sliding-mode control of a fully-actuated multirotor
 *        (Rajappa's thesis ch. 4 and 6; Rajappa, Masone, Buelthoff, Stegagno, ICRA 2016), on the exact
 *        linearisation of FeedbackLinearizationController (the same J of Rajappa's thesis eq. 6.7).
 *
 * After linearisation every DoF is a double integrator with a lumped perturbation d (model
 * error, external wrench): e_ddot = v + d. Per DoF (3 position axes, world; 3 attitude axes,
 * body) the sliding variable and the control are
 *   s = e_dot + lambda e                         (e_R, e_omega for attitude, e_R_dot = C e_omega)
 *   v = -lambda e_dot - kp s - k1 |s|^1/2 sign(s) + z,   z_dot = -k2 sign(s)
 * (position: s = v - v_sp, v_sp = sat(v_d - lambda e_p, v_max), and v bounded by a_max, as
 * PX4's PositionControl saturates its outer loop)
 * the super-twisting algorithm (Levant) with a linear term kp s, and the gain adaptation of
 * Shtessel, Taleb, Plestan, "A novel adaptive-gain supertwisting sliding mode controller",
 * Automatica 48 (2012) 759-769, eq. 8-9 (see the .cpp for the exact law and its citation).
 */
#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/control/attitude_acceleration_bound.h"
#include "aerial_phri/control/wrench_controller.h"

namespace aerial_phri {

/// One scalar adaptive super-twisting channel (Shtessel et al. 2012).
class AdaptiveSuperTwisting {
 public:
  struct Params {
    double k1_init, k1_min, k1_max, omega, gamma, epsilon, mu;
  };
  explicit AdaptiveSuperTwisting(const Params& p = Params{1, 0.1, 10, 1, 1, 1, 0.01});
  /// Output -k1 |s|^1/2 sign(s) + z for sliding variable s, without advancing anything.
  double output(double s) const;
  /// Advances k1 and z over dt (s) for sliding variable s (nothing if dt <= 0).
  void advance(double s, double dt);
  /// output(s), then advance(s, dt) if advance_gains is true.
  double update(double s, double dt, bool advance_gains);
  void reset();
  double k1() const { return k1_; }
  double k2() const { return 2.0 * p_.epsilon * k1_; }
  double z() const { return z_; }

 private:
  Params p_;
  double k1_;
  double z_ = 0.0;
};

class SuperTwistingController : public WrenchController {
 public:
  SuperTwistingController(const VehicleParams& model, const SuperTwistingGains& gains);

  std::string name() const override { return SuperTwistingGains::kLaw; }
  bool isUnderactuated() const override { return false; }
  const SuperTwistingGains& gains() const { return gains_; }
  /// Live tuning (docs/live_tuning.md): gains from the next update() on; the law's state
  /// (integrators, filters, adaptive gains) is kept. The caller validated them.
  void setGains(const SuperTwistingGains& gains) {
    gains_ = gains;
    alpha_bound_.setBounds(gains.attitude_alpha_max, gains.attitude_alpha_max_hold);
  }

  /// Last sliding variables: position (m/s, world), attitude (rad/s, body).
  const Eigen::Vector3d& slidingPosition() const { return s_p_; }
  const Eigen::Vector3d& slidingAttitude() const { return s_R_; }
  /// Adapted gain k1 of channel i (0-2 position x y z, 3-5 attitude x y z).
  double k1(int i) const { return channel_[i].k1(); }
  /// Integral state z of channel i, m/s^2 (position) or rad/s^2 (attitude).
  double z(int i) const { return channel_[i].z(); }
  /// True if the last update's commanded linear (position/a_max) or angular acceleration
  /// (attitude/alpha_max) was clipped; the channels of that group held their k1 and z.
  bool positionClipped() const { return position_clipped_; }
  bool attitudeClipped() const { return attitude_clipped_; }

 protected:
  bool computeWrench(const ControlState& x, const ControlReference& r, double dt,
                     BodyWrench* wrench) override;
  void resetLaw() override;

 private:
  SuperTwistingGains gains_;
  AttitudeAccelerationBound alpha_bound_;
  double mass_;
  Eigen::Matrix3d inertia_;
  AdaptiveSuperTwisting channel_[6];
  Eigen::Vector3d s_p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d s_R_ = Eigen::Vector3d::Zero();
  bool position_clipped_ = false;
  bool attitude_clipped_ = false;
};

}  // namespace aerial_phri
