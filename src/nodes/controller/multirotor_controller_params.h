#pragma once
/**
 * @file multirotor_controller_params.h
 * @brief Behaviour settings of the multirotor_controller node (ROS private parameters), checked
 *        at start-up with the parameter named. Gains live in config/<vehicle>_<law>.yaml and
 *        are checked by the law's own validate(); physics comes only from the URDF; the
 *        reference envelope is ReferenceLimitsParams (`~reference_limits/...`).
 */
#include <cmath>
#include <sstream>
#include <string>

#include "aerial_phri/control/disturbance_feedback.h"
#include "aerial_phri/control/geofence.h"
#include "aerial_phri/control/loss_of_control_monitor.h"

namespace aerial_phri {

struct MultirotorControllerParams {
  std::string law;                 ///< ~law: cascaded_pid | geometric | feedback_linearization |
                                   ///< super_twisting (required)
  double model_mass_scale = 1.0;     ///< ~model_mass_scale: controller's mass / URDF mass, [0.2, 5]
  double model_inertia_scale = 1.0;  ///< ~model_inertia_scale: same for the inertia, [0.2, 5]
  /// ~stale_odometry_timeout: odometry older than this (s of ROS time) is stale, (0, 10]: with
  /// a fresh IMU the IMU failsafe descends, without one the blind failsafe runs.
  double stale_odometry_timeout = 0.1;
  double imu_timeout = 0.1;        ///< ~imu_timeout: IMU older than this is stale, s, (0, 10]
  /// ~reference_timeout: a reference older than this (relative to the state it is used for) is
  /// stale: the controller holds its position, level, yaw kept. s, (0, 10].
  double reference_timeout = 0.1;
  /// ~blind_thrust_fraction: odometry and IMU both stale: the rotors produce this fraction of the
  /// hover thrust learnt while armed (a low-pass of the law's thrust over ~1 s, clamped to
  /// [0.8, 1.2] m g of the model), level, no torque, (0, 1].
  double blind_thrust_fraction = 0.95;
  /// ~blind_duration: ... for this long (s, [0, 10]), then the motors stop.
  double blind_duration = 2.0;
  double descent_speed = 0.3;  ///< ~descent_speed: land and failsafe descent, m/s, (0, 2]
  /// ~touchdown_lag: the descending reference is this far below the vehicle (m, (0, 2]): the
  /// ground holds it, so the motors stop.
  double touchdown_lag = 0.2;
  double warn_throttle_period = 1.0;  ///< ~warn_throttle_period: s (wall clock), (0, 60]
  /// ~reference_lockstep: the reference source is a lockstep participant; for state t_k wait for
  /// its answer to t_{k-1} (never use a newer one), so a run does not depend on message timing.
  bool reference_lockstep = true;
  /// ~nominal_fallback: when `reference` (the admittance's output) goes stale while
  /// `reference/nominal` (its input, the trajectory's) is fresh, fly the nominal: a killed or
  /// stalled admittance leaves the vehicle on its trajectory, stiff, as without the admittance. Not
  /// a lockstep input (never awaited); without the admittance both names are one topic and this
  /// does nothing.
  bool nominal_fallback = true;
  /// ~state_source: the node expected to publish odometry and imu (as MessageEvent::
  /// getPublisherName() reports it, e.g. /sim, or /flight_manager for nodelets in one manager).
  /// States from anyone else are ignored and counted. Empty: accept any publisher.
  std::string state_source;
  /// ~future_stamp_tolerance: a state or input stamped more than this ahead of ros::Time::now()
  /// (after waiting for /clock, see below) is ignored, s, [0, 1].
  double future_stamp_tolerance = 0.0;
  /// ~clock_wait: the simulator publishes /clock t_k before the state t_k but on another
  /// connection; a stamp at most ~max_state_step after the newest state (the genuine next one)
  /// waits at most this long (s, wall clock, [0, 5]) for the clock to reach it.
  double clock_wait = 0.5;
  /// ~future_clock_wait: ... a stamp further ahead only this long (s, wall, [0, 1]).
  double future_clock_wait = 0.02;
  /// ~max_state_step: the largest step between consecutive states (s, (0, 1]; > one control
  /// period; 500 Hz: 0.002).
  double max_state_step = 0.005;
  /// ~time_jump_tolerance: a state stamped this far (s, (0, 100]) before the last one, with the
  /// clock gone back too, is a restart (simulator, bag): the controller resets and carries on.
  double time_jump_tolerance = 0.5;
  std::string world_frame = "world";  ///< ~world_frame: odometry header.frame_id, non-empty
  /// ~disturbance_feedback: subtract wrench/estimate (stamped t_{k-1} for state t_k).
  bool disturbance_feedback = false;
  /// ~disturbance_feedback_shaping/...: how the estimate is shaped before it is cancelled
  /// (include/aerial_phri/control/disturbance_feedback.h; validated there, at load).
  DisturbanceFeedbackParams disturbance_feedback_shaping;
  /// ~estimate_timeout: an estimate older than this is zero, s, (0, 10].
  double estimate_timeout = 0.05;
  /// ~estimate_lockstep: the estimate source is a lockstep participant: wait for its answer to
  /// t_{k-1} (never forever: a republished state or a newer state ends the wait).
  bool estimate_lockstep = true;
  /// ~estimate_max_force / ~estimate_max_torque: larger estimates are absurd (rejected, zero),
  /// N / N m, [0, 1e4]; 0: twice what all rotors at omega_max produce (model).
  double estimate_max_force = 0.0;
  double estimate_max_torque = 0.0;
  /// ~publish_attitude_thrust: publish command/attitude_thrust beside every motor command.
  bool publish_attitude_thrust = true;
  /// ~haptic: haptic mode (docs/haptics.md, multirotor_controller_haptic.cpp): from ~haptic_start
  /// on, render haptic/wrench_desired on the hand (stamped t_{k-1} for state t_k) and hold the
  /// pose loosely (the hand constrains the vehicle). Excludes ~disturbance_feedback.
  bool haptic = false;
  /// ~haptic_start: sim time (s, [0, 1e6]) from which the haptic mode renders; before it the
  /// controller flies its reference (take-off, hover where the hand grabs the handle).
  double haptic_start = 0.0;
  /// ~haptic_timeout: a haptic/wrench_desired older than this is stale: zero, s, (0, 10].
  double haptic_timeout = 0.05;
  /// ~haptic_lockstep: the virtual environment is a lockstep participant: wait for its answer to
  /// t_{k-1} (never forever, as for the estimate).
  bool haptic_lockstep = true;
  /// ~haptic_release_force: the hand counts as holding while the accelerometer feels at least
  /// 30 % of the reaction to the rendered force (>= 70 % to take hold again); below this
  /// rendered force (N, [0, 100]; 0: 2 % of the model's weight) nothing is checked. Released, the
  /// vehicle renders nothing and hovers, level, where the hand let go.
  double haptic_release_force = 0.0;
  /// ~haptic_release_filter: time constant of the low-pass on that measured hand force, s, (0, 1].
  double haptic_release_filter = 0.02;

  /// ~lockstep: the simulator awaits this controller's answer to every state (default). false:
  /// free-running real time (hardware-like): act on the newest state as it arrives, never wait
  /// for /clock (the header comment of multirotor_controller.h).
  bool lockstep = true;
  /// ~max_state_age: free-running: a state older than this on arrival (ros::Time::now() - stamp)
  /// is stale: ignored and counted, s, (0, 10].
  double max_state_age = 0.25;
  /// ~future_state_tolerance: free-running: a state stamped more than this ahead of
  /// ros::Time::now() is a future (foreign-clock) state: ignored and counted, s, (0, 10]. Less is
  /// the /clock delivery jitter of a loaded machine (/clock and states travel on other connections).
  double future_state_tolerance = 0.5;
  /// ~realtime_min_timeout: free-running: ~stale_odometry_timeout, ~imu_timeout,
  /// ~reference_timeout and ~estimate_timeout are at least this, s, [0, 10]: three times a 50 ms
  /// scheduling hiccup, so one is ridden through; a true loss still engages the failsafe.
  double realtime_min_timeout = 0.15;
  /// ~realtime_priority: SCHED_FIFO priority of the thread running the state callbacks, [0, 99],
  /// 0: off (needs CAP_SYS_NICE or an rtprio limit: else a named warning and normal priority).
  int realtime_priority = 0;
  /// ~lock_memory: mlockall(MCL_CURRENT | MCL_FUTURE) at the first state (no page faults on the
  /// control path; needs CAP_IPC_LOCK or a memlock limit: else a named warning).
  bool lock_memory = false;
  /// `~loss_of_control/...` and `~geofence/...` (the geofence's box is `~reference_limits/
  /// workspace_min/max`).
  LossOfControlParams loss_of_control;
  GeofenceParams geofence;

  /// Empty if valid, else "`~name` must be in [a, b], got x".
  std::string validate() const {
    auto range = [](const char* name, double v, double lo, double hi, bool open_lo) -> std::string {
      if (std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi) return "";
      std::ostringstream os;
      os << "`~" << name << "` must be in " << (open_lo ? "(" : "[") << lo << ", " << hi
         << "], got " << v;
      return os.str();
    };
    if (law.empty()) return "`~law` is required (cascaded_pid, geometric, "
                            "feedback_linearization, super_twisting)";
    if (world_frame.empty() || world_frame[0] == '/')
      return "`~world_frame` must be a non-empty frame id without a leading '/', got '" +
             world_frame + "'";
    for (const std::string& e :
         {range("model_mass_scale", model_mass_scale, 0.2, 5.0, false),
          range("model_inertia_scale", model_inertia_scale, 0.2, 5.0, false),
          range("stale_odometry_timeout", stale_odometry_timeout, 0.0, 10.0, true),
          range("imu_timeout", imu_timeout, 0.0, 10.0, true),
          range("reference_timeout", reference_timeout, 0.0, 10.0, true),
          range("blind_thrust_fraction", blind_thrust_fraction, 0.0, 1.0, true),
          range("blind_duration", blind_duration, 0.0, 10.0, false),
          range("descent_speed", descent_speed, 0.0, 2.0, true),
          range("touchdown_lag", touchdown_lag, 0.0, 2.0, true),
          range("warn_throttle_period", warn_throttle_period, 0.0, 60.0, true),
          range("future_stamp_tolerance", future_stamp_tolerance, 0.0, 1.0, false),
          range("clock_wait", clock_wait, 0.0, 5.0, false),
          range("future_clock_wait", future_clock_wait, 0.0, 1.0, false),
          range("max_state_step", max_state_step, 0.0, 1.0, true),
          range("time_jump_tolerance", time_jump_tolerance, 0.0, 100.0, true),
          range("estimate_timeout", estimate_timeout, 0.0, 10.0, true),
          range("estimate_max_force", estimate_max_force, 0.0, 1e4, false),
          range("estimate_max_torque", estimate_max_torque, 0.0, 1e4, false),
          range("haptic_start", haptic_start, 0.0, 1e6, false),
          range("haptic_timeout", haptic_timeout, 0.0, 10.0, true),
          range("haptic_release_force", haptic_release_force, 0.0, 100.0, false),
          range("haptic_release_filter", haptic_release_filter, 0.0, 1.0, true),
          range("max_state_age", max_state_age, 0.0, 10.0, true),
          range("future_state_tolerance", future_state_tolerance, 0.0, 10.0, true),
          range("realtime_min_timeout", realtime_min_timeout, 0.0, 10.0, false),
          range("realtime_priority", realtime_priority, 0.0, 99.0, false)})
      if (!e.empty()) return e;
    std::string e = loss_of_control.validate();
    if (!e.empty()) return "`~" + e.substr(1);
    e = geofence.validate();
    if (!e.empty()) return e[0] == '`' ? "`~" + e.substr(1) : e;
    if (haptic && disturbance_feedback)
      return "`~haptic` and `~disturbance_feedback` cannot both be true (the observer would see the "
             "hand's reaction and cancel the rendered wrench twice)";
    return "";
  }
};

}  // namespace aerial_phri
