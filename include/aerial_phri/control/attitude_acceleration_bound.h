#pragma once
/**
 * @file attitude_acceleration_bound.h
 * @brief The box on a fully-actuated law's commanded angular acceleration, rad/s^2, body frame.
 *
 * Tight (`attitude/alpha_max`) while the attitude reference moves and for kSettleTime after, so
 * that a reference step cannot take the rotor range the force needs to hold position (a tilted
 * hexarotor's lateral margin is small). Wide (`attitude/alpha_max_hold`) in an attitude hold, so
 * a torque a person applies is rejected with the vehicle's torque authority: with the tight box
 * alone the law could resist no more than I * alpha_max (about 0.3-0.4 N m on the hexarotor),
 * and a 0.45 N m push on an arm tip turned it by 0.55 rad.
 */
#include <limits>

#include <Eigen/Core>

namespace aerial_phri {

class AttitudeAccelerationBound {
 public:
  /// How long after the reference stops moving the tight box still applies, s: covers the
  /// tracking transient after a 0.3 s smoothed step (the laws reach 90 % within about 0.6 s).
  static constexpr double kSettleTime = 1.0;

  AttitudeAccelerationBound(const Eigen::Vector3d& moving, const Eigen::Vector3d& hold)
      : moving_(moving), hold_(hold) {}

  /// The box for this control step; omega_ref_B (rad/s) and omega_dot_ref_B (rad/s^2) are the
  /// reference's body rate and acceleration. dt (s) = 0 (a repeated state) does not advance time.
  const Eigen::Vector3d& update(const Eigen::Vector3d& omega_ref_B,
                                const Eigen::Vector3d& omega_dot_ref_B, double dt) {
    if (omega_ref_B.squaredNorm() > 1e-18 || omega_dot_ref_B.squaredNorm() > 1e-18)
      since_motion_ = 0.0;
    else if (dt > 0.0)
      since_motion_ += dt;
    return since_motion_ < kSettleTime ? moving_ : hold_;
  }

  void reset() { since_motion_ = std::numeric_limits<double>::infinity(); }
  /// Live tuning: new boxes, the time since the reference last moved kept.
  void setBounds(const Eigen::Vector3d& moving, const Eigen::Vector3d& hold) {
    moving_ = moving;
    hold_ = hold;
  }

 private:
  Eigen::Vector3d moving_, hold_;
  double since_motion_ = std::numeric_limits<double>::infinity();  // s
};

}  // namespace aerial_phri
