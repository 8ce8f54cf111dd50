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
 * Reference model (PX4's MC_REF_W_N): the P law tracks q_ref, a critically damped second-order
 * follower of the setpoint on SO(3): with e = 2 vec(q_ref^-1 q_d) (tangent error) and the model
 * rate w_corr (ref body frame), de/dt = -w_corr, dw_corr/dt = w_n^2 e - 2 w_n w_corr, discretised
 * exactly (repeated eigenvalue -w_n: exp(A dt) = e^(-w_n dt) [(1 + w_n dt) I + A dt]), and q_ref
 * turned by the integral of w_cmd + w_corr over the step, w_cmd = BOARD_SP_RATE_FF x the
 * setpoint's body rate. The model bounds the angular acceleration the board asks for (a step s
 * gives at most w_n^2 s) whatever the sender's setpoint does. MC_REF_W_N = 0: q_ref = q_d.
 * Law (Brescianini et al. 2013 §3.2, the "reduced attitude" split), on q_d = q_ref:
 *   1. tilt first: q_red = q(e_z -> e_z,d) q, the setpoint whose thrust axis is the desired one
 *      but whose yaw is the current one (q(a -> b): the shortest rotation taking a to b, world);
 *   2. yaw second: q_d' = q_red q_z(w_yaw * psi), psi the yaw left between q_red and q_d,
 *      w_yaw = MC_YAW_WEIGHT (1 tracks q_d itself);
 *   3. e = 2 sign(q_e,w) vec(q_e), q_e = q^-1 q_d' (= sin(angle/2) * 2 * axis: ~ the rotation
 *      vector for small errors);
 *   4. omega_sp = P (.) e + R^T R_ref (w_cmd + MC_REF_FF w_corr (each axis capped at
 *      MC_REF_FF_MAX)), P = (MC_ROLL_P, MC_PITCH_P, MC_YAW_P / w_yaw) (the yaw gain is divided by
 *      the weight so that a small yaw error gets MC_YAW_P, as PX4 does);
 *   5. each axis limited to MC_*RATE_MAX.
 * PX4 feeds forward only an operator's yaw rate; a MAVLink SET_ATTITUDE_TARGET carries the full
 * body rate, which BOARD_SP_RATE_FF feeds forward (0: ignored, as PX4 does when an attitude is
 * given).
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

  /// dt (s) since the previous update advances the reference model (0: first call, or a repeated
  /// state: the model snaps to the setpoint on the first call and holds otherwise). Returns false
  /// (output and model unchanged, rejectReason() naming the input) for a non-finite input, dt < 0,
  /// or a quaternion whose norm is not within 1e-3 of 1.
  bool update(const Eigen::Quaterniond& q_W_B, const Eigen::Quaterniond& q_W_Bd,
              const Eigen::Vector3d& omega_Bd, double dt);
  /// Forgets the reference model (the next update snaps it to the setpoint).
  void reset() { ref_initialized_ = false; }

  /// Body-rate setpoint, rad/s, body B, within +-MC_*RATE_MAX.
  const Eigen::Vector3d& rateSetpoint_B() const { return rate_sp_B_; }
  /// The attitude error vector e of step 3 (dimensionless, 2 sin(angle/2) axis), body B.
  const Eigen::Vector3d& error_B() const { return error_B_; }
  /// The reference model's attitude (world <- ref body) and its correction rate (rad/s, ref body).
  const Eigen::Quaterniond& referenceAttitude() const { return q_ref_; }
  const Eigen::Vector3d& referenceCorrectionRate() const { return omega_corr_; }
  const std::string& rejectReason() const { return reject_reason_; }

 private:
  BoardParams params_;
  Eigen::Vector3d rate_sp_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_B_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ref_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_corr_ = Eigen::Vector3d::Zero();
  bool ref_initialized_ = false;
  std::string reject_reason_;
};

}  // namespace board
}  // namespace aerial_phri
