// Attitude P -> rate PID -> allocation, one board cycle, see flight_board.h.
#include "aerial_phri/board/flight_board.h"

#include <cmath>

namespace aerial_phri {
namespace board {

FlightBoard::FlightBoard(const VehicleParams& model, const BoardParams& params)
    : attitude_(params), rate_(params), allocator_(model) {
  allocator_.idle();
}

void FlightBoard::reset() {
  rate_.reset();
  attitude_.reset();
  allocator_.idle();
  rate_sp_B_.setZero();
  idle_ = true;
}

bool FlightBoard::update(double dt) {
  const AttitudeSetpoint& sp = setpoint_;
  if (!sp.thrust_B.allFinite()) {
    reject_reason_ = "setpoint thrust is not finite";
    return false;
  }
  if (!std::isfinite(dt) || dt < 0.0) {
    reject_reason_ = "dt must be finite and >= 0";
    return false;
  }
  // Idle (disarmed controller, landed): rotors stopped, integrator cleared.
  if (sp.thrust_B.isZero(0.0)) {
    if (!state_.omega_B.allFinite()) {
      reject_reason_ = "measured body rate is not finite";
      return false;
    }
    reset();
    reject_reason_.clear();
    return true;
  }
  const Eigen::Vector3d rate_ff = sp.omega_Bd.cwiseProduct(sp.rate_valid.cast<double>());
  Eigen::Vector3d rate_sp;
  if (sp.attitude_valid) {
    if (!attitude_.update(state_.q_W_B, sp.q_W_Bd, rate_ff, idle_ ? 0.0 : dt)) {
      reject_reason_ = attitude_.rejectReason();
      return false;
    }
    rate_sp = attitude_.rateSetpoint_B();
  } else {
    rate_sp = rate_ff;  // rates only: B_d is the current body frame
  }
  rate_.setSaturation(allocator_.saturationPositive(), allocator_.saturationNegative());
  rate_.setIntegrationEnabled(true);
  // A cycle after idle starts without the old derivative memory (reset() cleared it) and dt = 0.
  if (!rate_.update(state_.omega_B, rate_sp, idle_ ? 0.0 : dt)) {
    reject_reason_ = rate_.rejectReason();
    return false;
  }
  if (!allocator_.allocate(sp.thrust_B, rate_.angularAcceleration_B())) {
    reject_reason_ = allocator_.rejectReason();
    return false;
  }
  rate_sp_B_ = rate_sp;
  idle_ = false;
  reject_reason_.clear();
  return true;
}

}  // namespace board
}  // namespace aerial_phri
