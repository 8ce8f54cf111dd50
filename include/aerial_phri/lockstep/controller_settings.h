#pragma once
/**
 * @file controller_settings.h
 * @brief Every setting the multirotor controller's behaviour uses (ControllerParticipant), read
 *        by one function from a ParamSource: the node reads its private parameters
 *        (RosParamSource), the batch runner and Python the same YAML files (YamlParamSource), so
 *        a node and the batch runner cannot disagree on a key, a default or a bound.
 *
 * Keys are those of the node's private namespace (`~key`, config/<vehicle>_<law>.yaml). What only
 * a ROS host needs (clock waits, ~state_source, which inputs are awaited, real-time priority,
 * throttling) is the node's (src/nodes/controller/multirotor_controller_params.h). Physics comes
 * only from the URDF; the law's gains (`~<law>/...`) are checked by the law itself.
 */
#include <string>

#include <Eigen/Core>

#include "aerial_phri/common/param_source.h"
#include "aerial_phri/control/disturbance_feedback.h"
#include "aerial_phri/control/geofence.h"
#include "aerial_phri/control/loss_of_control_monitor.h"
#include "aerial_phri/control/reference_limits.h"
#include "aerial_phri/interaction/hand_hold_detector.h"
#include "aerial_phri/interaction/haptic_renderer.h"

namespace aerial_phri {
namespace lockstep {

/// The haptic mode's settings (docs/haptics.md; ControllerHaptic).
struct ControllerHapticSettings {
  /// ~haptic: from ~haptic_start on, render haptic/wrench_desired on the hand (stamped t_{k-1}
  /// for state t_k) and hold the pose loosely. Excludes ~disturbance_feedback.
  bool enabled = false;
  double start = 0.0;    ///< ~haptic_start: sim time from which it renders, s, [0, 1e6]
  double timeout = 0.05;  ///< ~haptic_timeout: an older haptic/wrench_desired renders zero, s, (0, 10]
  /// ~haptic_release_force: below this rendered force nothing is checked for a release (N,
  /// [0, 100]; 0: 2 % of the model's weight).
  double release_force = 0.0;
  double release_filter = 0.02;  ///< ~haptic_release_filter: low-pass of the hand force, s, (0, 1]
  /// ~haptic_handle_point, ~haptic_quad_lateral, ~haptic_max_force, ~haptic_max_torque
  /// (fully_actuated is set from the law by the participant).
  HapticRendererParams renderer;
  /// ~haptic_release_dwell, ~haptic_release_share, ~haptic_hold_share.
  HandHoldParams hold;
};

struct ControllerSettings {
  std::string law;  ///< ~law: cascaded_pid | geometric | feedback_linearization | super_twisting (required)
  double model_mass_scale = 1.0;     ///< ~model_mass_scale: controller's mass / URDF mass, [0.2, 5]
  double model_inertia_scale = 1.0;  ///< ~model_inertia_scale: same for the inertia, [0.2, 5]
  /// ~stale_odometry_timeout: odometry older than this (s) is stale, (0, 10]: with a fresh IMU the
  /// IMU failsafe descends, without one the blind failsafe runs.
  double stale_odometry_timeout = 0.1;
  double imu_timeout = 0.1;  ///< ~imu_timeout: IMU older than this is stale, s, (0, 10]
  /// ~reference_timeout: a reference older than this (relative to the state it is used for) is
  /// stale: hold its position, level, its yaw. s, (0, 10].
  double reference_timeout = 0.1;
  /// ~blind_thrust_fraction: odometry and IMU both stale: this fraction of the hover thrust learnt
  /// while armed (clamped to [0.8, 1.2] m g of the model), level, the trim torque, (0, 1].
  double blind_thrust_fraction = 0.95;
  double blind_duration = 2.0;  ///< ~blind_duration: ... for this long (s, [0, 10]), then motors off
  /// ~blind_rate_cancel_time: first cancel the body rate predicted at the failsafe's start over this
  /// long (s, [0, 1]; 0: off). Long against the 0.02 s watchdog period that ends it, short against
  /// blind_duration.
  double blind_rate_cancel_time = 0.25;
  double descent_speed = 0.3;   ///< ~descent_speed: land and failsafe descent, m/s, (0, 2]
  /// ~touchdown_lag: the descending reference this far below the vehicle (m, (0, 2]) is touchdown.
  double touchdown_lag = 0.2;
  /// ~nominal_fallback: `reference` stale while `reference/nominal` is fresh: fly the nominal.
  bool nominal_fallback = true;
  /// ~time_jump_tolerance: an input or state this far (s, (0, 100]) before the newest, with the
  /// clock gone back too, is a restart (simulator, bag).
  double time_jump_tolerance = 0.5;
  /// ~disturbance_feedback: subtract wrench/estimate (stamped t_{k-1} for state t_k).
  bool disturbance_feedback = false;
  /// ~disturbance_feedback_shaping/...: how the estimate is shaped (disturbance_feedback.h).
  DisturbanceFeedbackParams disturbance_feedback_shaping;
  double estimate_timeout = 0.05;  ///< ~estimate_timeout: an older estimate is zero, s, (0, 10]
  /// ~estimate_max_force / ~estimate_max_torque: larger estimates are absurd (rejected, zero),
  /// N / N m, [0, 1e4]; 0: twice what all rotors at omega_max produce (model).
  double estimate_max_force = 0.0;
  double estimate_max_torque = 0.0;
  /// ~reference_limits/...: the reference envelope (the live_param_table bounds of
  /// ReferenceLimitsParams::validate()); its workspace box is the geofence's.
  ReferenceLimitsParams limits;
  LossOfControlParams loss_of_control;  ///< ~loss_of_control/...
  GeofenceParams geofence;              ///< ~geofence/... (workspace = limits.workspace_*)
  ControllerHapticSettings haptic;      ///< ~haptic, ~haptic_...

  /// Empty if valid, else "`~name` must be in [a, b], got x" (or the sub-struct's message).
  std::string validate() const;
};

/// Reads every key above from `src` (a missing key keeps the default), then validate(); throws
/// std::runtime_error naming the key (with src.where()) for a wrong type, a bad list length or an
/// invalid value.
ControllerSettings readControllerSettings(const ParamSource& src);

}  // namespace lockstep
}  // namespace aerial_phri
