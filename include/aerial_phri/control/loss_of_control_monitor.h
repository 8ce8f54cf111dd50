#pragma once
/**
 * @file loss_of_control_monitor.h
 * @brief Crash, flip and runaway detection for an armed multirotor (issue 16, "loss of control"):
 *        the verdict a controller acts on by cutting the rotors and disarming (mode `crashed`).
 *
 * Seen without it: a Crazyflie pushed with 7x its weight for 3 s flew 3.9 km, hit the ground at
 * about 150 m/s and lay upside down, still armed, commanding [2500, 0, 0, 2500] rad/s forever.
 * No law can fly out of that; what it can do is stop the rotors. Four triggers, each a persistent
 * condition so that aggressive but legal flight (the 0.2 rad rolls of seed 000 §5.7.2, 0.5 m
 * Crazyflie steps, landing) never trips one:
 *  - tilt: the angle between body z and world z, acos(R_W_B(2,2)), above max_tilt for tilt_time;
 *  - rate: |omega_B| above max_rate for rate_time (a tumble);
 *  - impact: the vertical velocity rose by more than impact_speed within impact_window (a hard
 *    deceleration of a descent) while the vehicle is below impact_altitude above ground_z;
 *  - saturation: the allocator clipped the demand (Allocator::saturated()) without a break for
 *    saturation_time while the vehicle does not converge (pushed beyond its envelope): clipped
 *    while moving towards the reference faster than 0.1 m/s, or braking (its speed relative to
 *    the reference falling more than 0.1 m/s below its peak in the episode), is a recovery at the
 *    envelope, not a loss;
 *  - runaway: farther than runaway_distance from the flown reference and moving away from it
 *    ever faster (the speed away from it never drops more than 0.1 m/s below its peak) for
 *    runaway_time. A law that bounds its own acceleration (a_max) never saturates the allocator
 *    while a push stronger than that bound carries the vehicle off: this is the trigger that
 *    sees it. A vehicle that decelerates after an excursion is under control and never trips.
 * A time of 0 trips on the first sample; a limit <= 0 disables that trigger (see params).
 *
 * API shape of wrench_controller.h: setters -> update(dt) -> const getters. Pure C++/Eigen.
 * Units SI, angles rad; state in the frames of control_types.h (world ENU, body FLU).
 */
#include <cstdint>
#include <deque>
#include <string>
#include <utility>

#include <Eigen/Dense>

#include "aerial_phri/control/control_types.h"

namespace aerial_phri {

struct LossOfControlParams {
  /// `loss_of_control/enabled`: false disables every trigger (the verdict stays kNone).
  bool enabled = true;
  /// `loss_of_control/max_tilt`: rad, (0, pi]; angle of body z from world z. 1.2 rad (69 deg):
  /// three times the cascaded PID's 0.4 rad tilt limit, six times the hexarotor's 0.2 rad rolls.
  double max_tilt = 1.2;
  /// `loss_of_control/tilt_time`: s, [0, 10]: the tilt must last this long.
  double tilt_time = 0.2;
  /// `loss_of_control/max_rate`: rad/s, [0, 1000], 0: off; bound on |omega_B|. 20 rad/s: twice
  /// the Crazyflie law's 10 rad/s rate setpoint limit.
  double max_rate = 20.0;
  /// `loss_of_control/rate_time`: s, [0, 10].
  double rate_time = 0.2;
  /// `loss_of_control/impact_speed`: m/s, [0, 100], 0: off; rise of v_z (world) within
  /// impact_window that counts as an impact. 2 m/s: seven times the 0.3 m/s landing descent.
  double impact_speed = 2.0;
  /// `loss_of_control/impact_window`: s, (0, 1].
  double impact_window = 0.1;
  /// `loss_of_control/impact_altitude`: m, [0, 1e4]: impacts count only below ground_z + this.
  double impact_altitude = 0.5;
  /// `loss_of_control/ground_z`: m, world, [-1e4, 1e4]: the ground plane's height.
  double ground_z = 0.0;
  /// `loss_of_control/saturation_time`: s, [0, 100], 0: off; allocation clipped without a break
  /// for this long. 1 s: ten times the longest clip of the shipped scenarios' manoeuvres.
  double saturation_time = 1.0;
  /// `loss_of_control/runaway_distance`: m, [0, 1e4], 0: off; distance from the reference
  /// beyond which accelerating away counts. 1 m: twice the 0.5 m steps, ten times the tracking
  /// error of the shipped scenarios.
  double runaway_distance = 1.0;
  /// `loss_of_control/runaway_time`: s, [0, 10].
  double runaway_time = 0.5;

  /// Empty if valid, else "`loss_of_control/max_tilt` must be in (0, 3.14159], got 4".
  std::string validate() const;
};

class LossOfControlMonitor {
 public:
  enum class Reason { kNone, kTilt, kRate, kImpact, kSaturation, kRunaway };

  /// Throws std::invalid_argument with validate()'s message if `params` is invalid.
  explicit LossOfControlMonitor(const LossOfControlParams& params = LossOfControlParams());

  // --- setters ----------------------------------------------------------------------------------
  /// The measured state the controller stepped on (world position / velocity, attitude, rate).
  void setState(const ControlState& x) { state_ = x; }
  /// Allocator::saturated() of the allocation made for this state.
  void setSaturated(bool saturated) { saturated_ = saturated; }
  /// The reference flown for this state: position (m) and velocity (m/s), world (the velocity is
  /// checked for finiteness; the runaway test uses the vehicle's own velocity).
  void setReference(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
    reference_p_W_ = p_W;
    reference_v_W_ = v_W;
  }

  // --- update -----------------------------------------------------------------------------------
  /**
   * Advances the timers by dt (s, >= 0; 0: a repeated state, nothing advances) and evaluates the
   * triggers. Returns true while no trigger has fired; once one fired the verdict latches until
   * reset(). Returns false (and keeps the verdict) for a non-finite state or dt < 0, without
   * tripping: rejectReason() names the field.
   */
  bool update(double dt);
  /// Clears the timers and the verdict (at takeoff; while disarmed the caller does not update).
  void reset();

  // --- getters ----------------------------------------------------------------------------------
  bool tripped() const { return reason_ != Reason::kNone; }
  Reason reason() const { return reason_; }
  /// "tilt", "rate", "impact", "saturation", "runaway" or "none".
  static const char* reasonName(Reason r);
  /// One line with the numbers, e.g. "tilt 1.62 rad > 1.20 rad for 0.20 s" (empty if none).
  const std::string& description() const { return description_; }
  const std::string& rejectReason() const { return reject_reason_; }
  const LossOfControlParams& params() const { return params_; }
  /// The current tilt (rad), |omega_B| (rad/s) and how long each condition has held (s).
  double tilt() const { return tilt_; }
  double rate() const { return rate_; }
  double tiltDuration() const { return tilt_time_; }
  double rateDuration() const { return rate_time_; }
  double saturationDuration() const { return saturation_time_; }
  /// The largest values seen since reset() (s, rad, rad/s, m/s): margins for tests and logs.
  double maxTiltSeen() const { return max_tilt_seen_; }
  double maxRateSeen() const { return max_rate_seen_; }
  double maxSaturationSeen() const { return max_saturation_seen_; }
  double maxVerticalRiseSeen() const { return max_rise_seen_; }
  double maxReferenceDistanceSeen() const { return max_distance_seen_; }  ///< m
  double maxRunawaySeen() const { return max_runaway_seen_; }             ///< s

 private:
  void trip(Reason r, const std::string& description);

  LossOfControlParams params_;
  ControlState state_;
  bool saturated_ = false;
  Eigen::Vector3d reference_p_W_ = Eigen::Vector3d::Zero(), reference_v_W_ = Eigen::Vector3d::Zero();
  double runaway_time_ = 0.0, runaway_peak_ = 0.0;  // s held; m/s peak speed away in the episode
  double saturation_peak_ = 0.0;                    // m/s peak speed in the saturation episode
  Reason reason_ = Reason::kNone;
  std::string description_, reject_reason_;
  double tilt_ = 0.0, rate_ = 0.0;
  double tilt_time_ = 0.0, rate_time_ = 0.0, saturation_time_ = 0.0;  // s the condition held
  double clock_ = 0.0;                                // s since reset (sum of dt)
  std::deque<std::pair<double, double>> vz_history_;  // (clock s, v_z m/s), impact_window deep
  unsigned held_mask_ = 0;  // bit per condition (tilt, rate, saturation): held on the last sample
  double max_tilt_seen_ = 0.0, max_rate_seen_ = 0.0, max_saturation_seen_ = 0.0, max_rise_seen_ = 0.0;
  double max_distance_seen_ = 0.0, max_runaway_seen_ = 0.0;
};

}  // namespace aerial_phri
