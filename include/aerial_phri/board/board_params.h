#pragma once
/**
 * @file board_params.h
 * @brief Parameters of the PX4-shaped attitude/rate controller of a simulated flight board
 *        (flight_board.h), named as PX4 names them (MC_ROLL_P, MC_ROLLRATE_P, ...).
 *
 * Structure and names follow PX4's mc_att_control, mc_rate_control and control_allocator
 * (docs.px4.io "Multicopter PID Tuning Guide", "Parameter Reference"). Two deliberate differences,
 * so that the values are SI and carry across vehicles of a class (as this project's own
 * cascaded_pid does, config/crazyflie_*_cascaded_pid.yaml):
 *   - rates and rate limits are rad/s (PX4's MC_*RATE_MAX are deg/s);
 *   - the rate controller's output is an angular acceleration (rad/s^2), which the allocation
 *     turns into torque with the vehicle's inertia; PX4's output is a normalised torque. So
 *     MC_ROLLRATE_P here is (rad/s^2) per (rad/s) = 1/s, and PX4's value would be ours x I_xx /
 *     (the roll torque at full normalised command).
 * Every value has a range; validate() names the first one outside it.
 */
#include <string>
#include <vector>

#include <Eigen/Core>

namespace aerial_phri {
namespace board {

struct BoardParams {
  // --- mc_att_control: attitude P -> body-rate setpoint -------------------------------------
  /// MC_ROLL_P, MC_PITCH_P, MC_YAW_P: body-rate setpoint per rad of attitude error, 1/s, (0, 100].
  Eigen::Vector3d attitude_p = Eigen::Vector3d(6.5, 6.5, 2.8);
  /// MC_YAW_WEIGHT: share of the yaw error corrected together with roll/pitch, [0, 1]; a
  /// fully-actuated vehicle tracks all axes alike: 1.
  double yaw_weight = 0.4;
  /// MC_REF_W_N: natural frequency of the critically damped reference model that smooths the
  /// attitude setpoint and gives the rate feed-forward, rad/s, [0, 200]; 0 (not in PX4, whose
  /// range starts at 1): no model, the setpoint itself is tracked.
  double ref_w_n = 50.0;
  /// MC_REF_FF: share of the reference model's rate fed forward, [0, 1].
  double ref_ff = 1.0;
  /// MC_REF_FF_MAX: per-axis cap on that feed-forward, rad/s, [0, 100], 0 = no cap (PX4: deg/s).
  double ref_ff_max = 1.745;  // PX4's 100 deg/s
  /// BOARD_SP_RATE_FF (not PX4): share of SET_ATTITUDE_TARGET's body rates fed forward when an
  /// attitude is given too, [0, 1]. PX4 flies the attitude alone (0); 1 feeds the sender's rates
  /// forward (and, with the reference model on, moves the model's attitude with them).
  double setpoint_rate_ff = 0.0;
  /// MC_ROLLRATE_MAX, MC_PITCHRATE_MAX, MC_YAWRATE_MAX: body-rate setpoint limits, rad/s, (0, 100].
  Eigen::Vector3d rate_max = Eigen::Vector3d(3.84, 3.84, 3.49);  // PX4's 220, 220, 200 deg/s

  // --- mc_rate_control: body-rate PID -> angular acceleration --------------------------------
  /// MC_*RATE_P: angular acceleration per rad/s of rate error, 1/s, [0, 10000].
  Eigen::Vector3d rate_p = Eigen::Vector3d(20.0, 20.0, 10.0);
  /// MC_*RATE_I: integral gain, 1/s^2, [0, 100000].
  Eigen::Vector3d rate_i = Eigen::Vector3d(10.0, 10.0, 5.0);
  /// MC_*RATE_D: derivative gain on the measured rate (no setpoint kick), dimensionless, [0, 100].
  Eigen::Vector3d rate_d = Eigen::Vector3d::Zero();
  /// MC_*RATE_FF: feed-forward of the rate setpoint, 1/s, [0, 10000].
  Eigen::Vector3d rate_ff = Eigen::Vector3d::Zero();
  /// MC_*RATE_K: global gain of P, I and D (PX4's "ideal form"), dimensionless, (0, 100].
  Eigen::Vector3d rate_k = Eigen::Vector3d::Ones();
  /// MC_RR_INT_LIM, MC_PR_INT_LIM, MC_YR_INT_LIM: |integral term| limit, rad/s^2, [0, 10000].
  Eigen::Vector3d rate_int_lim = Eigen::Vector3d(5.0, 5.0, 5.0);
  /// IMU_DGYRO_CUTOFF: first-order low-pass cut-off on the differentiated rate (D term), Hz,
  /// (0, 10000].
  double d_cutoff_hz = 30.0;

  /// One PX4-named parameter: its address, range, unit and meaning.
  struct Entry {
    const char* name;
    double BoardParams::*scalar;             ///< set for scalars
    Eigen::Vector3d BoardParams::*vector;    ///< set for per-axis values
    int axis;                                ///< 0 roll, 1 pitch, 2 yaw (vector entries)
    double min, max;
    bool min_open;                           ///< the range excludes min
    const char* unit;
  };
  /// Every parameter (the names a config file may use).
  static const std::vector<Entry>& entries();

  /// Sets one parameter by its PX4 name. False (and *why naming it) for an unknown name, a
  /// non-finite value or one outside the range; the parameter is then unchanged.
  bool set(const std::string& name, double value, std::string* why);
  /// The value of a parameter by name (NaN for an unknown name).
  double get(const std::string& name) const;

  /// Empty if every value is in range, else e.g. "board/MC_ROLL_P = 0 must be in (0, 100] 1/s".
  std::string validate(const std::string& prefix) const;
};

/**
 * Reads the map under `board:` of a YAML file (config/board_<vehicle>.yaml: `MC_ROLL_P: 6.5`, ...)
 * over *params (keys not in the file keep their value). Returns "" or a message naming the file
 * and the key (unknown name, not a number, out of range); *params is then unchanged.
 */
std::string loadBoardParams(const std::string& path, BoardParams* params);

}  // namespace board
}  // namespace aerial_phri
