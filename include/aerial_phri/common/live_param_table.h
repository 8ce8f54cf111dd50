#pragma once
/**
 * @file live_param_table.h
 * @brief The one table of parameter ranges shared by the start-up validation (the YAML keys of
 *        config/<vehicle>_<node>.yaml, checked by AdmittanceParams / WrenchObserverParams / the gain structs ::validate())
 *        and the dynamic_reconfigure descriptions (cfg/<Node>.cfg read the rows below, between the
 *        TABLE markers, with cfg/live_param_table.py). Change a range here and both follow; the
 *        rostest test/ros/tuning/live_ranges_agree fails if the served ranges and the validation
 *        ever disagree (docs/live_tuning.md).
 *
 * A row covers indices [first, first + count) of one YAML key of one group (a scalar key: 0, 1).
 * Its range is lo .. hi, each end open or closed (dynamic_reconfigure has closed ranges only:
 * the .cfg declares lo and hi, and the server refuses an open end itself). live: the key is
 * served by dynamic_reconfigure (name, or name_<axis> for the key's indices, axes listing the
 * names of all the key's indices); else it is only read from the YAML at start-up.
 *
 * Row format (parsed by cfg/live_param_table.py: one row per line, C literals only, kInf /
 * kHalfPi / kPi for infinity, pi/2, pi):
 *   {group, key, name, first, count, lo, lo_open, hi, hi_open, default, unit, live, axes, description}
 * Units SI and rad; frames as the owning struct documents (admittance: translation in world,
 * rotation about the shaped body axes; observer: force axes in tare/force_frame, torque body).
 */
#include <cstddef>
#include <limits>
#include <string>

namespace aerial_phri {

struct LiveParamRow {
  const char* group;  ///< "admittance", "observer", a law ("super_twisting", ...), "reference_limits"
  const char* key;    ///< YAML key inside the group, e.g. "stiffness", "momentum/gain"
  const char* name;   ///< dynamic_reconfigure name (vector keys: name_<axis>), e.g. "K" -> K_x
  int first, count;   ///< the key's indices this row covers
  double lo;
  bool lo_open;  ///< true: value > lo, else value >= lo
  double hi;
  bool hi_open;  ///< true: value < hi, else value <= hi (hi = inf: no upper bound)
  double default_value;  ///< the .cfg default (the node serves its loaded values, not this)
  const char* unit;
  bool live;          ///< served by dynamic_reconfigure
  const char* axes;   ///< names of all the key's indices, space separated ("" for a scalar key)
  const char* description;
};

namespace live_table_constants {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = kPi / 2.0;
}  // namespace live_table_constants

namespace live_table_detail {
using live_table_constants::kHalfPi;
using live_table_constants::kInf;
using live_table_constants::kPi;
// clang-format off
inline constexpr LiveParamRow kRows[] = {  // inline: one copy, so row pointers compare across libraries
// TABLE BEGIN
{"admittance", "mass", "M", 0, 3, 0.0, true, kInf, false, 3.0, "kg", true, "x y z roll pitch yaw", "admittance mass along the world axis"},
{"admittance", "mass", "M", 3, 3, 0.0, true, kInf, false, 0.2, "kg m^2", true, "x y z roll pitch yaw", "admittance inertia about the shaped body axis"},
{"admittance", "damping", "D", 0, 3, 0.0, false, kInf, false, 18.97, "N s/m", true, "x y z roll pitch yaw", "admittance damping along the world axis"},
{"admittance", "damping", "D", 3, 3, 0.0, false, kInf, false, 1.265, "N m s/rad", true, "x y z roll pitch yaw", "admittance damping about the shaped body axis"},
{"admittance", "stiffness", "K", 0, 3, 0.0, false, kInf, false, 30.0, "N/m", true, "x y z roll pitch yaw", "admittance stiffness along the world axis (0: a pure damper)"},
{"admittance", "stiffness", "K", 3, 3, 0.0, false, kInf, false, 2.0, "N m/rad", true, "x y z roll pitch yaw", "admittance stiffness about the shaped body axis (0: a pure damper)"},
{"admittance", "damping_ratio", "zeta", 0, 6, 0.0, false, kInf, false, 1.0, "", false, "x y z roll pitch yaw", "D = 2 zeta sqrt(K M), YAML only"},
{"admittance", "force_deadband", "force_deadband", 0, 1, 0.0, false, kInf, false, 0.3, "N", true, "", "|force_W| at or below is no push"},
{"admittance", "torque_deadband", "torque_deadband", 0, 1, 0.0, false, kInf, false, 0.03, "N m", true, "", "|torque_B| at or below is no twist"},
{"admittance", "max_displacement", "max_displacement", 0, 3, 0.0, true, kInf, false, 0.5, "m", true, "x y z roll pitch yaw", "|e| limit along the world axis (clamped, no windup)"},
{"admittance", "max_displacement", "max_displacement", 3, 3, 0.0, true, kHalfPi, false, 0.25, "rad", true, "x y z roll pitch yaw", "|e| limit about the shaped body axis (clamped, no windup)"},
{"admittance", "max_velocity", "max_velocity", 0, 3, 0.0, true, kInf, false, 1.0, "m/s", true, "x y z roll pitch yaw", "displacement-rate limit along the world axis"},
{"admittance", "max_velocity", "max_velocity", 3, 3, 0.0, true, kInf, false, 1.0, "rad/s", true, "x y z roll pitch yaw", "displacement-rate limit about the shaped body axis"},
{"admittance", "max_force", "max_force", 0, 1, 0.0, true, kInf, false, 50.0, "N", true, "", "a larger |force| estimate is absurd: counted as zero"},
{"admittance", "max_torque", "max_torque", 0, 1, 0.0, true, kInf, false, 10.0, "N m", true, "", "a larger |torque| estimate is absurd: counted as zero"},
{"observer", "momentum/gain", "momentum_gain", 0, 3, 0.0, true, 1000.0, false, 1.0, "rad/s", true, "fx fy fz tx ty tz", "momentum observer gain K (time constant 1/K), force axis"},
{"observer", "momentum/gain", "momentum_gain", 3, 3, 0.0, true, 1000.0, false, 5.0, "rad/s", true, "fx fy fz tx ty tz", "momentum observer gain K (time constant 1/K), torque axis"},
{"observer", "acceleration/cutoff_hz", "cutoff_hz", 0, 3, 0.0, true, 100.0, false, 0.5, "Hz", true, "fx fy fz tx ty tz", "acceleration estimator low-pass cut-off, force axis"},
{"observer", "acceleration/cutoff_hz", "cutoff_hz", 3, 3, 0.0, true, 100.0, false, 1.0, "Hz", true, "fx fy fz tx ty tz", "acceleration estimator low-pass cut-off, torque axis"},
{"observer", "tare/min_altitude", "tare_min_altitude", 0, 1, 0.0, true, kInf, false, 0.3, "m", false, "", "tare guard: height above the ground reference"},
{"observer", "tare/min_thrust_share", "tare_min_thrust_share", 0, 1, 0.0, true, 1.0, false, 0.5, "", false, "", "tare guard: rotors carry this share of the weight"},
{"observer", "tare/max_speed", "tare_max_speed", 0, 1, 0.0, true, kInf, false, 0.05, "m/s", false, "", "tare guard: |v| below"},
{"observer", "tare/max_rate", "tare_max_rate", 0, 1, 0.0, true, kInf, false, 0.05, "rad/s", false, "", "tare guard: |omega| below"},
{"observer", "tare/hold_time", "tare_hold_time", 0, 1, 0.0, true, kInf, false, 5.0, "s", false, "", "steady hover before the tare averages"},
{"observer", "tare/window", "tare_window", 0, 1, 0.0, true, kInf, false, 1.0, "s", false, "", "tare averaging window"},
{"observer", "tare/max_change_force", "tare_max_change_force", 0, 1, 0.0, true, kInf, false, 0.1, "N", false, "", "tare guard: estimate not changing (force)"},
{"observer", "tare/max_change_torque", "tare_max_change_torque", 0, 1, 0.0, true, kInf, false, 0.02, "N m", false, "", "tare guard: estimate not changing (torque)"},
{"observer", "tare/max_push_force", "tare_max_push_force", 0, 1, 0.0, true, kInf, false, 0.3, "N", false, "", "a requested tare is refused while pushed (force)"},
{"observer", "tare/max_push_torque", "tare_max_push_torque", 0, 1, 0.0, true, kInf, false, 0.03, "N m", false, "", "a requested tare is refused while pushed (torque)"},
{"cascaded_pid", "position/kp", "position_kp", 0, 3, 0.0, true, 1e3, false, 2.0, "", true, "x y z", "cascaded pid position/kp (controller_gains.h)"},
{"cascaded_pid", "position/v_max", "position_v_max", 0, 3, 0.0, true, 100, false, 1.0, "", true, "x y z", "cascaded pid position/v_max (controller_gains.h)"},
{"cascaded_pid", "velocity/kp", "velocity_kp", 0, 3, 0.0, true, 1e3, false, 6.0, "", true, "x y z", "cascaded pid velocity/kp (controller_gains.h)"},
{"cascaded_pid", "velocity/ki", "velocity_ki", 0, 3, 0.0, false, 1e3, false, 4.0, "", true, "x y z", "cascaded pid velocity/ki (controller_gains.h)"},
{"cascaded_pid", "velocity/kd", "velocity_kd", 0, 3, 0.0, false, 10, false, 0.0, "", true, "x y z", "cascaded pid velocity/kd (controller_gains.h)"},
{"cascaded_pid", "velocity/d_cutoff", "velocity_d_cutoff", 0, 1, 0.0, true, 1e4, false, 20.0, "", true, "", "cascaded pid velocity/d_cutoff (controller_gains.h)"},
{"cascaded_pid", "velocity/i_limit", "velocity_i_limit", 0, 3, 0.0, false, 100, false, 3.0, "", true, "x y z", "cascaded pid velocity/i_limit (controller_gains.h)"},
{"cascaded_pid", "velocity/max_tilt", "velocity_max_tilt", 0, 1, 0.0, true, 1.2, false, 0.4, "", true, "", "cascaded pid velocity/max_tilt (controller_gains.h)"},
{"cascaded_pid", "attitude/kp", "attitude_kp", 0, 3, 0.0, true, 1e3, false, 10.0, "", true, "x y z", "cascaded pid attitude/kp (controller_gains.h)"},
{"cascaded_pid", "attitude/rate_max", "attitude_rate_max", 0, 3, 0.0, true, 100, false, 10.0, "", true, "x y z", "cascaded pid attitude/rate_max (controller_gains.h)"},
{"cascaded_pid", "rate/kp", "rate_kp", 0, 3, 0.0, true, 1e4, false, 40.0, "", true, "x y z", "cascaded pid rate/kp (controller_gains.h)"},
{"cascaded_pid", "rate/ki", "rate_ki", 0, 3, 0.0, false, 1e4, false, 0.0, "", true, "x y z", "cascaded pid rate/ki (controller_gains.h)"},
{"cascaded_pid", "rate/kd", "rate_kd", 0, 3, 0.0, false, 10, false, 0.0, "", true, "x y z", "cascaded pid rate/kd (controller_gains.h)"},
{"cascaded_pid", "rate/d_cutoff", "rate_d_cutoff", 0, 1, 0.0, true, 1e4, false, 50.0, "", true, "", "cascaded pid rate/d_cutoff (controller_gains.h)"},
{"cascaded_pid", "rate/i_limit", "rate_i_limit", 0, 3, 0.0, false, 1e3, false, 5.0, "", true, "x y z", "cascaded pid rate/i_limit (controller_gains.h)"},
{"geometric", "position/kp", "position_kp", 0, 3, 0.0, true, 1e3, false, 6.0, "", true, "x y z", "geometric position/kp (controller_gains.h)"},
{"geometric", "position/kd", "position_kd", 0, 3, 0.0, true, 1e3, false, 4.0, "", true, "x y z", "geometric position/kd (controller_gains.h)"},
{"geometric", "position/ki", "position_ki", 0, 3, 0.0, false, 1e3, false, 2.0, "", true, "x y z", "geometric position/ki (controller_gains.h)"},
{"geometric", "position/i_limit", "position_i_limit", 0, 3, 0.0, false, 100, false, 3.0, "", true, "x y z", "geometric position/i_limit (controller_gains.h)"},
{"geometric", "position/i_band", "position_i_band", 0, 3, 0.0, true, 100, false, 0.1, "", true, "x y z", "geometric position/i_band (controller_gains.h)"},
{"geometric", "position/i_v_band", "position_i_v_band", 0, 3, 0.0, true, 100, false, 0.05, "", true, "x y z", "geometric position/i_v_band (controller_gains.h)"},
{"geometric", "position/max_tilt", "position_max_tilt", 0, 1, 0.0, true, 1.2, false, 0.4, "", true, "", "geometric position/max_tilt (controller_gains.h)"},
{"geometric", "attitude/kp", "attitude_kp", 0, 3, 0.0, true, 1e5, false, 150.0, "", true, "x y z", "geometric attitude/kp (controller_gains.h)"},
{"geometric", "attitude/kd", "attitude_kd", 0, 3, 0.0, true, 1e4, false, 25.0, "", true, "x y z", "geometric attitude/kd (controller_gains.h)"},
{"feedback_linearization", "position/kp", "position_kp", 0, 3, 0.0, true, 1e4, false, 36.0, "", true, "x y z", "feedback linearization position/kp (controller_gains.h)"},
{"feedback_linearization", "position/kd", "position_kd", 0, 3, 0.0, true, 1e3, false, 12.0, "", true, "x y z", "feedback linearization position/kd (controller_gains.h)"},
{"feedback_linearization", "position/ki", "position_ki", 0, 3, 0.0, false, 1e4, false, 20.0, "", true, "x y z", "feedback linearization position/ki (controller_gains.h)"},
{"feedback_linearization", "position/i_limit", "position_i_limit", 0, 3, 0.0, false, 100, false, 3.0, "", true, "x y z", "feedback linearization position/i_limit (controller_gains.h)"},
{"feedback_linearization", "position/v_max", "position_v_max", 0, 3, 0.0, true, 100, false, 1.0, "", true, "x y z", "feedback linearization position/v_max (controller_gains.h)"},
{"feedback_linearization", "position/a_max", "position_a_max", 0, 3, 0.0, true, 1e3, false, 1.5, "", true, "x y z", "feedback linearization position/a_max (controller_gains.h)"},
{"feedback_linearization", "attitude/kp", "attitude_kp", 0, 3, 0.0, true, 1e5, false, 49.0, "", true, "x y z", "feedback linearization attitude/kp (controller_gains.h)"},
{"feedback_linearization", "attitude/kd", "attitude_kd", 0, 3, 0.0, true, 1e4, false, 14.0, "", true, "x y z", "feedback linearization attitude/kd (controller_gains.h)"},
{"feedback_linearization", "attitude/ki", "attitude_ki", 0, 3, 0.0, false, 1e5, false, 10.0, "", true, "x y z", "feedback linearization attitude/ki (controller_gains.h)"},
{"feedback_linearization", "attitude/i_limit", "attitude_i_limit", 0, 3, 0.0, false, 1e3, false, 10.0, "", true, "x y z", "feedback linearization attitude/i_limit (controller_gains.h)"},
{"feedback_linearization", "attitude/i_band", "attitude_i_band", 0, 3, 0.0, true, 10, false, 0.05, "", true, "x y z", "feedback linearization attitude/i_band (controller_gains.h)"},
{"feedback_linearization", "attitude/alpha_max", "attitude_alpha_max", 0, 3, 0.0, true, 1e4, false, 3.0, "", true, "x y z", "feedback linearization attitude/alpha_max (controller_gains.h)"},
{"feedback_linearization", "attitude/alpha_max_hold", "attitude_alpha_max_hold", 0, 3, 0.0, true, 1e4, false, 20.0, "", true, "x y z", "feedback linearization attitude/alpha_max_hold (controller_gains.h)"},
{"super_twisting", "position/lambda", "position_lambda", 0, 3, 0.0, true, 1e3, false, 6.0, "", true, "x y z", "super twisting position/lambda (controller_gains.h)"},
{"super_twisting", "position/kp", "position_kp", 0, 3, 0.0, false, 1e3, false, 6.0, "", true, "x y z", "super twisting position/kp (controller_gains.h)"},
{"super_twisting", "position/k1_init", "position_k1_init", 0, 3, 0.0, true, 1e6, false, 2.0, "", true, "x y z", "super twisting position/k1_init (controller_gains.h)"},
{"super_twisting", "position/k1_min", "position_k1_min", 0, 3, 0.0, true, 1e6, false, 0.5, "", true, "x y z", "super twisting position/k1_min (controller_gains.h)"},
{"super_twisting", "position/k1_max", "position_k1_max", 0, 3, 0.0, true, 1e6, false, 30.0, "", true, "x y z", "super twisting position/k1_max (controller_gains.h)"},
{"super_twisting", "position/omega", "position_omega", 0, 3, 0.0, true, 1e6, false, 20.0, "", true, "x y z", "super twisting position/omega (controller_gains.h)"},
{"super_twisting", "position/gamma", "position_gamma", 0, 3, 0.0, true, 1e6, false, 4.0, "", true, "x y z", "super twisting position/gamma (controller_gains.h)"},
{"super_twisting", "position/epsilon", "position_epsilon", 0, 3, 0.0, true, 1e6, false, 1.0, "", true, "x y z", "super twisting position/epsilon (controller_gains.h)"},
{"super_twisting", "position/mu", "position_mu", 0, 3, 0.0, true, 10, false, 0.02, "", true, "x y z", "super twisting position/mu (controller_gains.h)"},
{"super_twisting", "position/v_max", "position_v_max", 0, 3, 0.0, true, 100, false, 1.0, "", true, "x y z", "super twisting position/v_max (controller_gains.h)"},
{"super_twisting", "position/a_max", "position_a_max", 0, 3, 0.0, true, 1e3, false, 1.5, "", true, "x y z", "super twisting position/a_max (controller_gains.h)"},
{"super_twisting", "attitude/lambda", "attitude_lambda", 0, 3, 0.0, true, 1e3, false, 7.0, "", true, "x y z", "super twisting attitude/lambda (controller_gains.h)"},
{"super_twisting", "attitude/kp", "attitude_kp", 0, 3, 0.0, false, 1e3, false, 7.0, "", true, "x y z", "super twisting attitude/kp (controller_gains.h)"},
{"super_twisting", "attitude/k1_init", "attitude_k1_init", 0, 3, 0.0, true, 1e6, false, 0.5, "", true, "x y z", "super twisting attitude/k1_init (controller_gains.h)"},
{"super_twisting", "attitude/k1_min", "attitude_k1_min", 0, 3, 0.0, true, 1e6, false, 0.1, "", true, "x y z", "super twisting attitude/k1_min (controller_gains.h)"},
{"super_twisting", "attitude/k1_max", "attitude_k1_max", 0, 3, 0.0, true, 1e6, false, 3.0, "", true, "x y z", "super twisting attitude/k1_max (controller_gains.h)"},
{"super_twisting", "attitude/omega", "attitude_omega", 0, 3, 0.0, true, 1e6, false, 2.0, "", true, "x y z", "super twisting attitude/omega (controller_gains.h)"},
{"super_twisting", "attitude/gamma", "attitude_gamma", 0, 3, 0.0, true, 1e6, false, 2.0, "", true, "x y z", "super twisting attitude/gamma (controller_gains.h)"},
{"super_twisting", "attitude/epsilon", "attitude_epsilon", 0, 3, 0.0, true, 1e6, false, 0.5, "", true, "x y z", "super twisting attitude/epsilon (controller_gains.h)"},
{"super_twisting", "attitude/mu", "attitude_mu", 0, 3, 0.0, true, 10, false, 0.05, "", true, "x y z", "super twisting attitude/mu (controller_gains.h)"},
{"super_twisting", "attitude/alpha_max", "attitude_alpha_max", 0, 3, 0.0, true, 1e4, false, 3.0, "", true, "x y z", "super twisting attitude/alpha_max (controller_gains.h)"},
{"super_twisting", "attitude/alpha_max_hold", "attitude_alpha_max_hold", 0, 3, 0.0, true, 1e4, false, 20.0, "", true, "x y z", "super twisting attitude/alpha_max_hold (controller_gains.h)"},
{"reference_limits", "workspace_min", "reference_workspace_min", 0, 3, -1e4, false, 1e4, false, -50.0, "m", false, "x y z", "reference box lower corner, world"},
{"reference_limits", "workspace_max", "reference_workspace_max", 0, 3, -1e4, false, 1e4, false, 50.0, "m", false, "x y z", "reference box upper corner, world"},
{"reference_limits", "max_speed", "reference_max_speed", 0, 1, 0.0, true, 100.0, false, 5.0, "m/s", true, "", "bound on the reference speed |v_W|"},
{"reference_limits", "max_acceleration", "reference_max_acceleration", 0, 1, 0.0, true, 1000.0, false, 20.0, "m/s^2", true, "", "bound on the reference acceleration |a_W|"},
{"reference_limits", "max_tilt", "reference_max_tilt", 0, 1, 0.0, true, kPi, false, 0.6, "rad", true, "", "bound on the reference tilt (fully actuated vehicles)"},
// TABLE END
};
// clang-format on
}  // namespace live_table_detail

/// All rows, in table order.
inline const LiveParamRow* liveParamRows() { return live_table_detail::kRows; }
inline constexpr std::size_t liveParamRowCount() {
  return sizeof(live_table_detail::kRows) / sizeof(live_table_detail::kRows[0]);
}

/// The row of group/key covering `index`; nullptr if none (a programming error in a caller).
const LiveParamRow* findLiveParamRow(const std::string& group, const std::string& key, int index = 0);
/// The row whose dynamic_reconfigure name (with axis suffix) is `name` in `group`; *index set.
const LiveParamRow* findLiveParamRowByName(const std::string& group, const std::string& name, int* index);
/// The dynamic_reconfigure name of `row` at `index`: name, or name_<axis>.
std::string liveParamName(const LiveParamRow& row, int index);
/// True if v is finite and inside the row's range.
bool liveParamInRange(const LiveParamRow& row, double v);
/// "" if v is in range, else e.g. "`admittance/mass[2]` must be > 0, got 0" or
/// "`momentum/gain[2]` must be in (0, 1000] rad/s, got -1" (prefix: "admittance/" or "").
std::string checkLiveParam(const LiveParamRow& row, const std::string& prefix, int index, double v);
/// The same, looking the row up (group/key/index); a missing row is reported as such.
std::string checkLiveParam(const std::string& group, const std::string& key, const std::string& prefix,
                           int index, double v);

}  // namespace aerial_phri
