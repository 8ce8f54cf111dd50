#pragma once
/**
 * @file wrench_envelope.h
 * @brief The set of body wrenches the rotors can produce within their speed limits,
 *        {[F; H] u : u_min <= u <= u_max} (allocation of Rajappa et al., ICRA 2015, eq. (4)-(6);
 *        Rajappa's thesis eq. 6.2-6.7), and how much of it a reference motion demands.
 *
 * A reference (p, R, omega, alpha, a) needs the body wrench (Newton-Euler, body frame FLU)
 *   force_B  = R^T m (a + g e_z)                         (e_z up: gravity is -g e_z)
 *   torque_B = J alpha_B + omega_B x J omega_B,           omega_B = R^T omega_W, alpha_B = R^T alpha_W
 * split into the static part w_s = (R^T m g e_z; 0), what holding R at rest costs, and the dynamic
 * rest w_d. The *demand* is rho = 1 / lambda*, lambda* = max{lambda : w_s + lambda w_d is
 * producible}: rho <= 1 is feasible, rho = 0.8 leaves 20 % of the margin the rotors have in that
 * direction (beyond holding the attitude) to the feedback. For a time-scaled motion (t -> t k) w_d
 * scales with 1 / k^2 (a, alpha and omega x J omega all do) while w_s does not, so rho(k) =
 * rho(1) / k^2: stretching a segment by k = sqrt(rho / share) brings its peak exactly to `share`.
 *
 * Pure core (Eigen + std). Full rank with n = 6: closed form (u = [F; H]^-1 w, a ratio test per
 * rotor). n > 6: bisection on lambda, each a bounded least-squares feasibility test
 * (control/bounded_least_squares.h). Rank < 6 (a quadrotor) is not handled: fullyActuated() is
 * false and the callers skip the check (the law tilts the vehicle; it does not follow R).
 */
#include <string>

#include <Eigen/Dense>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/model/allocation_matrix.h"
#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {

/// What one reference sample demands of the rotors.
struct WrenchDemand {
  bool static_feasible = false;  ///< holding the attitude at rest is within the rotor limits
  /// rho = 1 / lambda* (see the file comment), >= 0; +inf if the static hold is at or beyond the
  /// boundary in the direction of w_d (or not feasible at all).
  double demand = 0.0;
  Vector6d static_B = Vector6d::Zero();   ///< w_s: (force N; torque N m), body frame
  Vector6d dynamic_B = Vector6d::Zero();  ///< w_d: (force N; torque N m), body frame
};

class WrenchEnvelope {
 public:
  /// params must be valid (VehicleParams::validate()); gravity in m/s^2.
  explicit WrenchEnvelope(const VehicleParams& params, double gravity = kGravity);

  /// rank([F; H]) == 6: the check applies.
  bool fullyActuated() const { return fully_actuated_; }
  const VehicleParams& params() const { return params_; }

  /// Is w_B (force N; torque N m, body frame at the CoM) producible within the rotor limits?
  /// (Relative residual tolerance 1e-7.)
  bool contains(const Vector6d& w_B) const;

  /// rho for the wrench w_s + w_d (body frame): 0 if w_d = 0; +inf if w_s is not producible.
  double demand(const Vector6d& static_B, const Vector6d& dynamic_B) const;

  /// The demand of a reference sample: attitude R_W_B, linear acceleration a_W (m/s^2, world),
  /// angular velocity omega_W (rad/s) and acceleration alpha_W (rad/s^2), both world.
  WrenchDemand demandOf(const Eigen::Matrix3d& R_W_B, const Eigen::Vector3d& a_W,
                        const Eigen::Vector3d& omega_W, const Eigen::Vector3d& alpha_W) const;

  /// Largest acceleration (m/s^2) along the unit direction dir_W (world) that the rotors can add,
  /// at rest, to holding attitude R_W_B (0 if the hold is infeasible). aerial_phri_info prints it.
  double maxAcceleration(const Eigen::Matrix3d& R_W_B, const Eigen::Vector3d& dir_W) const;

  /// Largest angle (rad, in [0, pi/2]) of a rotation from level about the unit axis axis_W (world)
  /// that the vehicle can hold at rest (bisection to 1e-6 rad on the static feasibility, which is
  /// lost at the first boundary crossing). 0 if even level hover is infeasible.
  double maxHoldAngle(const Eigen::Vector3d& axis_W) const;

 private:
  /// Full-rank n = 6: rho by the ratio test on u = A^-1 w.
  double demandSquare(const Vector6d& static_B, const Vector6d& dynamic_B) const;

  VehicleParams params_;
  double gravity_;
  Matrix6Xd A_;
  Eigen::VectorXd u_min_, u_max_;
  bool fully_actuated_ = false;
  bool square_ = false;  // n == 6 and full rank: A_ is invertible
  Matrix6d A_inv_ = Matrix6d::Zero();
};

}  // namespace aerial_phri
