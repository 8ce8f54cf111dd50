#pragma once
/**
 * @file attitude_control.h
 * @brief Quaternion attitude P law -> body-rate setpoint, shaped like PX4's mc_att_control
 *        (AttitudeControl: "Nonlinear Quadrocopter Attitude Control", Brescianini, Hehn,
 *        D'Andrea, ETH 2013 technical report, the reduced-attitude law PX4 cites).
 *
 * Frames: any right-handed world W and body B used consistently (the board runs it in the topic
 * contract's ENU / FLU; the law is invariant to the fixed NED/FRD relabelling a PX4 board uses).
 * Inputs: the attitude q_W_B, the setpoint q_W_Bd, and a body-rate feed-forward omega_ff (rad/s,
 * in the setpoint's body frame B_d). Output: rate setpoint (rad/s, body B).
 *
 * Law (Brescianini et al. 2013 §3.2, the "reduced attitude" split):
 *   1. tilt first: q_red = q(e_z -> e_z,d) q, the setpoint whose thrust axis is the desired one
 *      but whose yaw is the current one (q(a -> b): the shortest rotation taking a to b, world);
 *   2. yaw second: q_d' = q_red q_z(w_yaw * psi), psi the yaw left between q_red and q_d,
 *      w_yaw = MC_YAW_WEIGHT (1 tracks q_d itself);
 *   3. e = 2 sign(q_e,w) vec(q_e), q_e = q^-1 q_d' (= sin(angle/2) * 2 * axis: ~ the rotation
 *      vector for small errors);
 *   4. omega_sp = P (.) e + R^T R_d omega_ff, P = (MC_ROLL_P, MC_PITCH_P, MC_YAW_P / w_yaw) (the
 *      yaw gain is divided by the weight so that a small yaw error gets MC_YAW_P, as PX4 does);
 *   5. each axis limited to MC_*RATE_MAX.
 * PX4 feeds forward only a yaw rate (about world z); a MAVLink SET_ATTITUDE_TARGET carries the
 * full body rate, so this law feeds the full body rate forward (rotated from B_d into B).
 * When the tilt error is 180 deg (e_z = -e_z,d) step 1 is undefined and the full setpoint is used.
 */
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aerial_phri/board/board_params.h"

namespace aerial_phri {
namespace board {

class AttitudeControl {
 public:
  explicit AttitudeControl(const BoardParams& params = BoardParams()) : params_(params) {}
  void setParams(const BoardParams& params) { params_ = params; }

  /// Returns false (output unchanged, rejectReason() naming the input) for a non-finite input or
  /// a quaternion whose norm is not within 1e-3 of 1.
  bool update(const Eigen::Quaterniond& q_W_B, const Eigen::Quaterniond& q_W_Bd,
              const Eigen::Vector3d& omega_ff_Bd);

  /// Body-rate setpoint, rad/s, body B, within +-MC_*RATE_MAX.
  const Eigen::Vector3d& rateSetpoint_B() const { return rate_sp_B_; }
  /// The attitude error vector e of step 3 (dimensionless, 2 sin(angle/2) axis), body B.
  const Eigen::Vector3d& error_B() const { return error_B_; }
  const std::string& rejectReason() const { return reject_reason_; }

 private:
  BoardParams params_;
  Eigen::Vector3d rate_sp_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_B_ = Eigen::Vector3d::Zero();
  std::string reject_reason_;
};

}  // namespace board
}  // namespace aerial_phri
