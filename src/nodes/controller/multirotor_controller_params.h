#pragma once
/**
 * @file multirotor_controller_params.h
 * @brief The multirotor_controller node's transport settings (ROS private parameters): what only
 *        a ROS host needs -- clock waits, ~state_source, which inputs are awaited, free-running
 *        limits, real-time priority, log throttling. Every behaviour setting is
 *        lockstep::ControllerSettings (include/aerial_phri/lockstep/controller_settings.h), read
 *        by the same function the batch runner uses. Checked at start-up with the parameter named.
 */
#include <cmath>
#include <sstream>
#include <string>

#include "aerial_phri/common/param_source.h"

namespace aerial_phri {

struct MultirotorControllerParams {
  double warn_throttle_period = 1.0;  ///< ~warn_throttle_period: s (wall clock), (0, 60]
  /// ~reference_lockstep: the reference source is a lockstep participant; for state t_k wait for
  /// its answer to t_{k-1} (never use a newer one), so a run does not depend on message timing.
  bool reference_lockstep = true;
  /// ~estimate_lockstep / ~haptic_lockstep: the same for wrench/estimate and haptic/wrench_desired
  /// (never forever: a republished state or a newer state ends the wait).
  bool estimate_lockstep = true;
  bool haptic_lockstep = true;
  /// ~state_source: the node expected to publish odometry and imu (MessageEvent::
  /// getPublisherName(), e.g. /sim, or /flight_manager for nodelets in one manager); others are
  /// ignored and counted. Empty: any publisher.
  std::string state_source;
  /// ~haptic_source: the only publisher of haptic/wrench_desired accepted (empty: any).
  std::string haptic_source;
  /// ~future_stamp_tolerance: a state or input stamped more than this ahead of ros::Time::now()
  /// (after waiting for /clock) is ignored, s, [0, 1].
  double future_stamp_tolerance = 0.0;
  /// ~clock_wait: a stamp at most ~max_state_step after the newest state waits at most this long
  /// (s, wall, [0, 5]) for /clock to reach it (another connection than the state's).
  double clock_wait = 0.5;
  double future_clock_wait = 0.02;  ///< ~future_clock_wait: ... a stamp further ahead (s, wall, [0, 1])
  double max_state_step = 0.005;    ///< ~max_state_step: largest step between states, s, (0, 1]
  std::string world_frame = "world";  ///< ~world_frame: odometry header.frame_id, non-empty
  bool publish_attitude_thrust = true;  ///< ~publish_attitude_thrust: command/attitude_thrust too
  /// ~lockstep: the simulator awaits this controller's answer to every state (default). false:
  /// free-running real time: act on the newest state as it arrives, never wait for /clock.
  bool lockstep = true;
  double max_state_age = 0.25;  ///< ~max_state_age: free-running: older on arrival is stale, s, (0, 10]
  /// ~future_state_tolerance: free-running: a state stamped further ahead of ros::Time::now() is
  /// from a foreign clock: ignored, s, (0, 10].
  double future_state_tolerance = 0.5;
  /// ~realtime_min_timeout: free-running: the odometry, imu, reference and estimate timeouts are
  /// at least this, s, [0, 10] (a 50 ms scheduling hiccup is ridden through).
  double realtime_min_timeout = 0.15;
  int realtime_priority = 0;  ///< ~realtime_priority: SCHED_FIFO priority, [0, 99], 0 off
  bool lock_memory = false;   ///< ~lock_memory: mlockall at start-up

  /// Reads every key above from `src` (defaults kept for absent keys) and checks it; throws
  /// std::runtime_error "`~name` must be in [a, b], got x" naming the key.
  static MultirotorControllerParams read(const ParamSource& src) {
    MultirotorControllerParams p;
    src.get("warn_throttle_period", &p.warn_throttle_period);
    src.get("reference_lockstep", &p.reference_lockstep);
    src.get("estimate_lockstep", &p.estimate_lockstep);
    src.get("haptic_lockstep", &p.haptic_lockstep);
    src.get("state_source", &p.state_source);
    src.get("haptic_source", &p.haptic_source);
    src.get("future_stamp_tolerance", &p.future_stamp_tolerance);
    src.get("clock_wait", &p.clock_wait);
    src.get("future_clock_wait", &p.future_clock_wait);
    src.get("max_state_step", &p.max_state_step);
    src.get("world_frame", &p.world_frame);
    src.get("publish_attitude_thrust", &p.publish_attitude_thrust);
    src.get("lockstep", &p.lockstep);
    src.get("max_state_age", &p.max_state_age);
    src.get("future_state_tolerance", &p.future_state_tolerance);
    src.get("realtime_min_timeout", &p.realtime_min_timeout);
    src.get("realtime_priority", &p.realtime_priority);
    src.get("lock_memory", &p.lock_memory);
    for (std::string* s : {&p.state_source, &p.haptic_source})
      if (!s->empty() && (*s)[0] != '/') *s = "/" + *s;
    const std::string e = p.validate();
    if (!e.empty()) throw std::runtime_error(e);
    return p;
  }

  std::string validate() const {
    auto range = [](const char* name, double v, double lo, double hi, bool open_lo) -> std::string {
      if (std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi) return "";
      std::ostringstream os;
      os << "`~" << name << "` must be in " << (open_lo ? "(" : "[") << lo << ", " << hi << "], got " << v;
      return os.str();
    };
    if (world_frame.empty() || world_frame[0] == '/')
      return "`~world_frame` must be a non-empty frame id without a leading '/', got '" + world_frame + "'";
    for (const std::string& e : {range("warn_throttle_period", warn_throttle_period, 0.0, 60.0, true),
                                 range("future_stamp_tolerance", future_stamp_tolerance, 0.0, 1.0, false),
                                 range("clock_wait", clock_wait, 0.0, 5.0, false),
                                 range("future_clock_wait", future_clock_wait, 0.0, 1.0, false),
                                 range("max_state_step", max_state_step, 0.0, 1.0, true),
                                 range("max_state_age", max_state_age, 0.0, 10.0, true),
                                 range("future_state_tolerance", future_state_tolerance, 0.0, 10.0, true),
                                 range("realtime_min_timeout", realtime_min_timeout, 0.0, 10.0, false),
                                 range("realtime_priority", realtime_priority, 0.0, 99.0, false)})
      if (!e.empty()) return e;
    return "";
  }
};

}  // namespace aerial_phri
