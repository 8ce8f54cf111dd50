#pragma once
/**
 * @file allocation_matrix.h
 * @brief The 6 x n map from squared rotor speeds to the body wrench, [F; H] (Rajappa's thesis eq. 6.2-6.7).
 *
 * u = (Omega_1^2 ... Omega_n^2), (rad/s)^2. [F; H] u = (force_B [N]; torque_B [N m]) at the CoM,
 * body frame, with column i = (kf_i a_i ; p_i x kf_i a_i - s_i km_i a_i). For tilted rotors this
 * is the allocation of Rajappa, Ryll, Buelthoff, Franchi, ICRA 2015, eq. (4)-(6).
 */
#include <Eigen/Dense>

#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

class AllocationMatrix {
 public:
  explicit AllocationMatrix(const VehicleParams& params);

  /// [F; H], 6 x n, body frame.
  const Matrix6Xd& matrix() const { return A_; }
  /// F: force per unit u, N/(rad/s)^2, 3 x n, body frame.
  Eigen::Matrix3Xd F() const { return A_.topRows<3>(); }
  /// H: torque per unit u, N m/(rad/s)^2, 3 x n, body frame.
  Eigen::Matrix3Xd H() const { return A_.bottomRows<3>(); }

  /// J = blkdiag(R_W_B / m, I^-1) [F; H] (Rajappa's thesis eq. 6.7): maps u to (p_ddot_W, omega_dot_B)
  /// minus the drift; mass in kg, inertia in kg m^2 about the CoM in the body frame.
  Matrix6Xd J(const Eigen::Matrix3d& R_W_B, double mass, const Eigen::Matrix3d& inertia) const;

  /// Wrench (force_B; torque_B) produced by squared speeds u.
  Vector6d wrench(const Eigen::VectorXd& u) const { return A_ * u; }

  int n() const { return static_cast<int>(A_.cols()); }

 private:
  Matrix6Xd A_;
};

}  // namespace aerial_phri
