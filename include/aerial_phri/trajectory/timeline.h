#pragma once
/**
 * @file timeline.h
 * @brief A scripted flight: a list of timed position / attitude targets and lifecycle actions,
 *        read from config/timeline_*.yaml and played by TrajectoryGenerator.
 *
 * YAML format (times in s from the start of the timeline, positions in m in `world`, angles in
 * rad as Z-Y-X roll, pitch, yaw — an edge format only; the generator works on rotation matrices):
 * @code
 *   name: hover_and_reorient
 *   vehicle: hexarotor_tilted          # informative: the vehicle the timeline is written for
 *   end_time: 80.0                     # s, > every event's end
 *   attitude_step_duration: 0.3        # s, (0, 0.3]: smoothing of an attitude step
 *   envelope_stretch: true             # optional: false = keep durations beyond the envelope
 *   start: {position: [0, 0, 0], rpy: [0, 0, 0], from_odometry: true}
 *   events:
 *     - {t: 0.5, action: takeoff}                        # calls the controller's takeoff service
 *     - {t: 1.0, duration: 4.0, position: [0, 0, 1]}     # minimum-jerk move over 4 s
 *     - {t: 20.0, rpy: [0.2, 0, 0]}                      # attitude step, smoothed over 0.3 s
 *     - {t: 30.0, duration: 5.0, position: [-1, -1, 1], rpy: [0.2, -0.2, -0.52]}  # both over 5 s
 *     - {t: 35.0, position: [0.5, 0.5, 1]}               # duration 0: an unsmoothed step
 *     - {t: 50.0, action: land}                          # calls the controller's land service
 * @endcode
 * Any event may carry `name: <label>`, used in messages (envelope stretches, refusals).
 * A position event with duration 0 is a step (no feedforward); an attitude event with duration 0
 * is smoothed over attitude_step_duration. Segments of one kind (position, attitude) must not
 * overlap, so each starts at rest.
 */
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace aerial_phri {

/// Thrown for a malformed or invalid timeline; what() names the offending key, e.g.
/// "events[3].t = 19 is before events[2].t = 20 (times must be non-decreasing)".
class TimelineError : public std::runtime_error {
 public:
  explicit TimelineError(const std::string& what) : std::runtime_error(what) {}
};

/// Lifecycle requests a timeline can make of the controller.
enum class TimelineAction { kNone, kTakeoff, kLand };

struct TimelineEvent {
  double t = 0.0;         ///< s from the timeline start, >= 0
  double duration = 0.0;  ///< s, >= 0; position: 0 = step; attitude: 0 = attitude_step_duration
  bool has_position = false;
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();  ///< m, world
  bool has_attitude = false;
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  ///< rad, Z-Y-X (roll, pitch, yaw) of R_W_B
  TimelineAction action = TimelineAction::kNone;
  std::string name;  ///< optional label (`name:` key), used in messages about this event
};

struct Timeline {
  std::string name;
  std::string vehicle;                 ///< informative
  double end_time = 0.0;               ///< s, > 0
  double attitude_step_duration = 0.3;  ///< s, (0, kMaxAttitudeStepDuration]
  Eigen::Vector3d start_position_W = Eigen::Vector3d::Zero();  ///< m, world
  Eigen::Vector3d start_rpy = Eigen::Vector3d::Zero();         ///< rad
  /// True: the player replaces start_position_W (not the attitude) by the first measured
  /// position, so a take-off starts where the vehicle actually rests.
  bool start_from_odometry = true;
  /// `envelope_stretch` key: false keeps the timeline's durations even where they exceed the
  /// rotor envelope (the trajectory node then only warns; trajectory/envelope_stretcher.h), for
  /// timelines whose timing is itself the requirement (issue 4's 0.3 s attitude steps).
  bool envelope_stretch = true;
  std::vector<TimelineEvent> events;  ///< non-decreasing t

  /// Attitude steps are smoothed over at most this long (issue 4), s.
  static constexpr double kMaxAttitudeStepDuration = 0.3;

  /// Empty if valid, else one line naming the first offending key: non-finite numbers, negative
  /// times or durations, non-monotonic event times, overlapping segments of one kind, an
  /// attitude_step_duration outside (0, 0.3], pitch outside (-pi/2, pi/2), events after end_time.
  std::string validate() const;

  /// Time at which the last segment ends, s.
  double lastSegmentEnd() const;
};

/// Parses YAML text (format above) and validates it; throws TimelineError naming the key.
Timeline parseTimelineYaml(const std::string& yaml_text);

/// Reads a file and parses it; a missing file is a TimelineError too.
Timeline loadTimelineFile(const std::string& path);

}  // namespace aerial_phri
