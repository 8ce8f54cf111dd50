#pragma once
/**
 * @file multirotor_dynamics.h
 * @brief Rigid-body + rotor model of a multirotor (Rajappa's thesis eq. 6.2-6.6, the haptic-interface paper's Newton-Euler
 *        equations with docs/conventions.md's errata), shared by simulator, observer and controllers.
 *
 * Terms (docs/conventions.md "signs"), body frame at the CoM, for rotor i with speed Omega_i:
 *   thrust            f_i = kf Omega_i^2 a_i, at p_i  -> force f_i, torque p_i x f_i
 *   drag + reaction   -s_i (km Omega_i^2 + I_P dOmega_i/dt) a_i
 *   gyroscopic        -omega x sum_i I_P s_i Omega_i a_i   (rotor inertia I_P, not the body's Izz)
 * plus gravity (world -z) and an external wrench at the CoM (body frame).
 *   m dv_W/dt = R_W_B F_B + m g_W,   I domega/dt = tau_B - omega x I omega,   dR/dt = R [omega]x
 */
#include <Eigen/Core>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/dynamics/motor_model.h"
#include "aerial_phri/dynamics/multirotor_state.h"
#include "aerial_phri/model/allocation_matrix.h"
#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {

/// Time derivative of a MultirotorState (same layout; dq as a quaternion-rate 4-vector w,x,y,z).
struct MultirotorStateDot {
  Eigen::Vector3d p_dot_W;
  Eigen::Vector3d v_dot_W;
  Eigen::Vector4d q_dot_wxyz;
  Eigen::Vector3d omega_dot_B;
  Eigen::VectorXd rotor_accelerations;
};

class MultirotorDynamics {
 public:
  /// params must be valid (VehicleParams::validate() empty); gravity in m/s^2 along world -z.
  explicit MultirotorDynamics(const VehicleParams& params, double gravity = kGravity);

  /// Wrench of the rotors on the body at the CoM, body frame: thrust, thrust moments, drag,
  /// rotor-acceleration reaction and gyroscopic torque (needs the body rate omega_B, rad/s).
  BodyWrench rotorWrench(const Eigen::VectorXd& omega, const Eigen::VectorXd& omega_dot,
                         const Eigen::Vector3d& omega_B) const;

  /// Full derivative for a speed command (rad/s, limited by the motor model) and an external
  /// wrench acting on the vehicle (at the CoM, body frame).
  MultirotorStateDot derivative(const MultirotorState& x, const Eigen::VectorXd& omega_cmd,
                                const BodyWrench& external) const;

  /// Sum of rotor angular momenta, kg m^2/s, body frame: sum I_P s_i Omega_i a_i.
  Eigen::Vector3d rotorMomentum(const Eigen::VectorXd& omega) const;

  const VehicleParams& params() const { return params_; }
  const MotorModel& motors() const { return motors_; }
  double gravity() const { return gravity_; }

 private:
  VehicleParams params_;
  MotorModel motors_;
  AllocationMatrix alloc_;
  double gravity_;
  Eigen::Matrix3d inertia_inv_;
  Eigen::Matrix3Xd spin_axis_IP_;  // column i: s_i I_P a_i
};

}  // namespace aerial_phri
