#pragma once
/**
 * @file flight_board.h
 * @brief A PX4-shaped flight board's attitude level: attitude P (attitude_control.h) -> rate PID
 *        (rate_control.h) -> allocation (control_allocator.h) -> rotor speeds, run once per board
 *        cycle on the board's state estimate. What board_emulator runs behind SET_ATTITUDE_TARGET.
 *
 * setters -> update(dt) -> const getters (docs/conventions.md). Frames: world ENU, body FLU; SI.
 * Idle: a setpoint with zero thrust (the bridge sends it while the controller is disarmed) puts
 * every rotor at 0 rad/s (stopped) and resets the rate integrator (PX4 without airmode, disarmed
 * or landed): the board never spins rotors up on its own. The integrator runs only while armed
 * and thrusting.
 */
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aerial_phri/board/attitude_control.h"
#include "aerial_phri/board/attitude_target.h"
#include "aerial_phri/board/board_params.h"
#include "aerial_phri/board/control_allocator.h"
#include "aerial_phri/board/rate_control.h"
#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {
namespace board {

/// The board's estimate of the vehicle state (what PX4's EKF and gyro filter give).
struct BoardState {
  Eigen::Quaterniond q_W_B = Eigen::Quaterniond::Identity();  ///< world ENU <- body FLU
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();          ///< body rate, rad/s, body FLU
};

class FlightBoard {
 public:
  /// model: the board's airframe (valid VehicleParams); params must validate ("" from validate()).
  FlightBoard(const VehicleParams& model, const BoardParams& params);

  void setState(const BoardState& state) { state_ = state; }
  void setSetpoint(const AttitudeSetpoint& setpoint) { setpoint_ = setpoint; }

  /// One board cycle, dt (s) after the previous one (0: first cycle, no integration). False
  /// (outputs unchanged, rejectReason() naming the input) for non-finite input or dt < 0.
  bool update(double dt);
  /// Clears the rate integrator and filters; rotors idle.
  void reset();

  /// Rotor speeds, rad/s, by rotor index: within the rotor limits, or all 0 when idle.
  const Eigen::VectorXd& rotorSpeeds() const { return allocator_.omega(); }
  /// Body-rate setpoint of this cycle, rad/s, body.
  const Eigen::Vector3d& rateSetpoint_B() const { return rate_sp_B_; }
  /// Angular-acceleration demand of this cycle, rad/s^2, body.
  const Eigen::Vector3d& angularAcceleration_B() const { return rate_.angularAcceleration_B(); }
  bool idle() const { return idle_; }
  const AttitudeControl& attitudeControl() const { return attitude_; }
  const RateControl& rateControl() const { return rate_; }
  const ControlAllocator& allocator() const { return allocator_; }
  const std::string& rejectReason() const { return reject_reason_; }

 private:
  AttitudeControl attitude_;
  RateControl rate_;
  ControlAllocator allocator_;
  BoardState state_;
  AttitudeSetpoint setpoint_;
  Eigen::Vector3d rate_sp_B_ = Eigen::Vector3d::Zero();
  bool idle_ = true;
  std::string reject_reason_;
};

}  // namespace board
}  // namespace aerial_phri
