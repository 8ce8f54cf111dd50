#pragma once
/**
 * @file rate_control.h
 * @brief Body-rate PID -> angular acceleration, shaped like PX4's mc_rate_control (RateControl).
 *
 * Per body axis i (rad/s in, rad/s^2 out; body frame B, FLU on this board):
 *   alpha_i = K_i (P_i e_i + int_i - D_i d/dt(omega_i)_filtered) + FF_i omega_sp,i,
 *   e = omega_sp - omega,  int_i += K_i I_i f_i e_i dt limited to +-MC_*_INT_LIM,
 * with P, I, D, FF, K = MC_*RATE_P, _I, _D, _FF, _K (board_params.h). As PX4:
 *   - D acts on the measured rate only (no kick on a setpoint step), differentiated and low-passed
 *     (first order, IMU_DGYRO_CUTOFF);
 *   - the integrator does not grow further into an allocator saturation of the same sign
 *     (setSaturation(), from the previous allocation), and f_i = max(0, 1 - (e_i / 400 deg/s)^2)
 *     reduces its gain at large rate errors (PX4's bounce-back guard after flips);
 *   - it does not integrate while integration is disabled (PX4: landed).
 * PX4 places K on P, I and D; here K also multiplies the integral gain as it is accumulated
 * (identical for a constant K).
 */
#include <string>

#include <Eigen/Core>

#include "aerial_phri/board/board_params.h"

namespace aerial_phri {
namespace board {

class RateControl {
 public:
  explicit RateControl(const BoardParams& params = BoardParams()) : params_(params) {}
  void setParams(const BoardParams& params) { params_ = params; }

  /// Allocator saturation of the previous step per body axis: positive = the achieved angular
  /// acceleration fell short of a positive demand (more was not available), negative likewise.
  void setSaturation(const Eigen::Matrix<bool, 3, 1>& positive, const Eigen::Matrix<bool, 3, 1>& negative) {
    sat_pos_ = positive;
    sat_neg_ = negative;
  }
  /// false: the integrator holds (on the ground, idle). Default true.
  void setIntegrationEnabled(bool enabled) { integrate_ = enabled; }

  /**
   * omega_B: measured body rate, rad/s; rate_sp_B: setpoint, rad/s; dt: s since the previous
   * update (0: first call or a repeated state: no integration, no derivative). Returns false
   * (output and memory unchanged, rejectReason() naming the input) for non-finite input or dt < 0.
   */
  bool update(const Eigen::Vector3d& omega_B, const Eigen::Vector3d& rate_sp_B, double dt);
  /// Clears the integrator and the derivative filter.
  void reset();

  /// Angular-acceleration demand, rad/s^2, body B.
  const Eigen::Vector3d& angularAcceleration_B() const { return alpha_B_; }
  /// The integral term (already times K I), rad/s^2, body B.
  const Eigen::Vector3d& integral_B() const { return integral_B_; }
  const std::string& rejectReason() const { return reject_reason_; }

 private:
  BoardParams params_;
  Eigen::Matrix<bool, 3, 1> sat_pos_ = Eigen::Matrix<bool, 3, 1>::Constant(false);
  Eigen::Matrix<bool, 3, 1> sat_neg_ = Eigen::Matrix<bool, 3, 1>::Constant(false);
  bool integrate_ = true;
  bool have_prev_ = false;
  Eigen::Vector3d omega_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_dot_filt_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d integral_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha_B_ = Eigen::Vector3d::Zero();
  std::string reject_reason_;
};

}  // namespace board
}  // namespace aerial_phri
