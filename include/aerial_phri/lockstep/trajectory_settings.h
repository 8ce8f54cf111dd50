#pragma once
/**
 * @file trajectory_settings.h
 * @brief The trajectory player's settings (the `trajectory` node's private parameters, the batch
 *        runner's and Python's scenario), read by one function from any ParamSource, so a node and
 *        the batch runner cannot disagree on a key or a default; and the envelope fit of a
 *        timeline both hosts call (trajectory/envelope_stretcher.h).
 *
 * Keys (all optional but `timeline`): timeline (path of a config/timeline_*.yaml file), frame_id
 * (default world), urdf (path; empty: the host's robot_description), envelope_share ((0, 1],
 * 0.8), envelope_stretch (bool, true; false: check and warn only), envelope_max_stretch (> 1,
 * 10), state_source (a node name; empty: any publisher), future_stamp_tolerance (s, [0, 1], 0),
 * clock_wait (s wall, [0, 5], 0.5), future_clock_wait (s wall, [0, 1], 0.02), max_state_step
 * (s, (0, 1], 0.005), time_jump_tolerance (s, (0, 100], 0.5). The last five are a node's
 * transport (which publisher and which clock it trusts); a batch run reads them and has no use
 * for them.
 */
#include <string>
#include <vector>

#include "aerial_phri/common/param_source.h"
#include "aerial_phri/lockstep/participant_events.h"
#include "aerial_phri/model/vehicle_params.h"
#include "aerial_phri/trajectory/envelope_stretcher.h"
#include "aerial_phri/trajectory/timeline.h"

namespace aerial_phri {
namespace lockstep {

struct TrajectorySettings {
  std::string timeline;            ///< path of the timeline YAML file (required by the node)
  std::string frame_id = "world";  ///< frame of the published reference
  std::string urdf;                ///< vehicle description for the envelope check; empty: robot_description
  /// envelope_share, envelope_stretch, envelope_max_stretch (samples_per_segment: the default).
  EnvelopeStretchParams envelope;
  std::string state_source;             ///< node whose odometry is answered; empty: any
  double future_stamp_tolerance = 0.0;  ///< s, [0, 1]
  double clock_wait = 0.5;              ///< s wall, [0, 5]
  double future_clock_wait = 0.02;      ///< s wall, [0, 1]
  double max_state_step = 0.005;        ///< s, (0, 1]
  double time_jump_tolerance = 0.5;     ///< s, (0, 100]
  /// Empty if valid, else one line naming the key: "`envelope_share` must be in (0, 1], got 1.2".
  std::string validate() const;
};

/// Reads every key above from src (a missing key keeps the default; `timeline` is not required
/// here: a batch run may play a timeline it built), then validates. Throws std::runtime_error
/// naming the key: "parameter `/hex/trajectory/envelope_share` must be ..." for a ROS namespace,
/// "<file>: `envelope_share` must be ..." for YAML files.
TrajectorySettings readTrajectorySettings(const ParamSource& src);

/// Throws std::runtime_error naming `key` as readTrajectorySettings does (`what`: "must be ...").
[[noreturn]] void failSetting(const ParamSource& src, const std::string& key, const std::string& what);

/// What fitTimelineToEnvelope did, for the host to log and expose (the node's ~envelope/checked
/// and ~envelope/stretches).
struct EnvelopeFitReport {
  bool checked = false;             ///< the timeline was checked (a fully-actuated vehicle was given)
  std::vector<std::string> lines;   ///< one per segment stretched or over the share
  int stretched = 0, over = 0;      ///< segments stretched; over the share and kept
  size_t segments = 0;              ///< segments checked
};

/// The trajectory player's envelope check at load (trajectory_player.h): with `vehicle` null
/// (no description) or a vehicle that is not fully actuated (a quadrotor's law tilts instead of
/// following the attitude), the timeline is returned unchanged and said so (info event);
/// otherwise every segment is checked against the rotor envelope at its reference attitude and a
/// segment over settings.envelope.share is stretched (warn events name the segment, nominal and
/// new duration). Throws TimelineError naming the event for a reference the vehicle can never
/// fly, std::runtime_error for invalid envelope settings.
Timeline fitTimelineToEnvelope(const Timeline& timeline, const VehicleParams* vehicle,
                               const EnvelopeStretchParams& params, ParticipantEvents* events,
                               EnvelopeFitReport* report = nullptr);

}  // namespace lockstep
}  // namespace aerial_phri
