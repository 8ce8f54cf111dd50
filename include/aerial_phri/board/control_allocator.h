#pragma once
/**
 * @file control_allocator.h
 * @brief The board's control allocation, shaped like PX4's control_allocator: a thrust setpoint
 *        and an angular-acceleration setpoint -> rotor speeds through the vehicle's effectiveness.
 *
 * PX4 builds an effectiveness matrix from its rotor geometry parameters (CA_ROTORx_PX/PY/PZ,
 * AX/AY/AZ, CT, KM) and inverts it (pseudo-inverse, then sequential desaturation). Here the
 * effectiveness is the vehicle's own allocation matrix [F; H] (allocation_matrix.h, Rajappa et al.
 * ICRA 2015 eq. 4-6, from the URDF) and the inversion with prioritised saturation is the project's
 * Allocator (allocator.h: weighted pseudo-inverse, then roll/pitch > thrust > yaw > lateral, each
 * level exact given the ones above; PX4's ControlAllocationSequentialDesaturation makes the same
 * roll/pitch-first choice). The angular acceleration becomes torque with the board's inertia:
 * torque_B = I alpha_B (no gyroscopic term: PX4's rate loop has none either).
 *   - fully actuated (tilted hexarotor, PX4's thrust_body 3-D setpoint): force_B = the setpoint;
 *   - quadrotor (scalar thrust along body z): force_B = (0, 0, T); its lateral axes are
 *     unreachable and the Allocator drops them (never reported as clipped).
 * Frames: body FLU, N, N m, rad/s^2; rotor speeds rad/s by rotor index.
 */
#include <string>

#include <Eigen/Core>

#include "aerial_phri/control/allocator.h"
#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {
namespace board {

class ControlAllocator {
 public:
  /// model must be valid (VehicleParams::validate() empty): the board's airframe description.
  explicit ControlAllocator(const VehicleParams& model);

  /// thrust_B: force setpoint on the vehicle at the CoM, N, body; alpha_B: angular acceleration
  /// setpoint, rad/s^2, body. False (outputs unchanged, rejectReason()) for a refused demand.
  bool allocate(const Eigen::Vector3d& thrust_B, const Eigen::Vector3d& alpha_B);
  /// All rotors stopped (0 rad/s: idle / disarmed); clears the saturation flags.
  void idle();

  /// Rotor speeds, rad/s, by rotor index: within [omega_min, omega_max], or all 0 after idle().
  const Eigen::VectorXd& omega() const { return omega_; }
  /// The wrench those speeds produce (force_B; torque_B), N, N m.
  const Vector6d& achievedWrench() const { return achieved_; }
  /// The wrench asked for (force_B; I alpha_B).
  const Vector6d& demandedWrench() const { return demand_; }
  /// Per body axis (roll, pitch, yaw torque): the achieved torque fell short of a positive
  /// (negative) demand by more than the allocator's clip threshold: the rate integrator must not
  /// push further that way (PX4: control_allocator_status saturation flags).
  const Eigen::Matrix<bool, 3, 1>& saturationPositive() const { return sat_pos_; }
  const Eigen::Matrix<bool, 3, 1>& saturationNegative() const { return sat_neg_; }
  const Allocator& allocator() const { return allocator_; }
  const Eigen::Matrix3d& inertia() const { return inertia_; }
  const std::string& rejectReason() const { return allocator_.rejectReason(); }

 private:
  Allocator allocator_;
  Eigen::Matrix3d inertia_;
  Eigen::VectorXd omega_idle_, omega_;
  Vector6d achieved_ = Vector6d::Zero();
  Vector6d demand_ = Vector6d::Zero();
  Eigen::Matrix<bool, 3, 1> sat_pos_ = Eigen::Matrix<bool, 3, 1>::Constant(false);
  Eigen::Matrix<bool, 3, 1> sat_neg_ = Eigen::Matrix<bool, 3, 1>::Constant(false);
};

}  // namespace board
}  // namespace aerial_phri
