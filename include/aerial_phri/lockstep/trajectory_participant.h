#pragma once
/**
 * @file trajectory_participant.h
 * @brief The trajectory player's lockstep logic without ROS: a timeline played into the nominal
 *        reference, one answer per state t_k, at timeline time t_k - t_0 (t_0 = the first
 *        state's stamp), so a run does not depend on message timing. Hosted by the `trajectory`
 *        node (src/nodes/trajectory/), the batch runner and the Python API alike.
 *
 * Rules (every host):
 * - the first answered state sets t_0 and, for a timeline with `start: {from_odometry: true}`,
 *   the start position (not the attitude) to that state's measured position;
 * - a state answers with generator.sample(t_k - t_0) (lockstep::durationSec, the nodes' dt);
 * - the timeline's takeoff / land actions with event time in (t_{k-1} - t_0, t_k - t_0] are
 *   returned with the answer to t_k, each exactly once: the host requests them of the controller
 *   before it delivers the answer, so they take effect at a defined state;
 * - after end_time the last pose is held (the generator holds its last goal);
 * - a repeated t_k (the simulator republished after a timeout) is answered again with the same
 *   point and no action;
 * - a state whose pose is not finite, or (host check) ahead of the host's clock, is ignored (a
 *   throttled warning, counted); a state older than the last answered one is ignored, unless it
 *   is older by more than time_jump_tolerance and the host confirms its clock went back (a
 *   restarted simulator or bag): the timeline then restarts from that state (warning).
 * Events (ParticipantEvents) carry the warnings; the core never prints.
 */
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aerial_phri/lockstep/participant_events.h"
#include "aerial_phri/trajectory/timeline.h"
#include "aerial_phri/trajectory/trajectory_generator.h"
#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {
namespace lockstep {

/// What the player answers to one state.
struct TrajectoryAnswer {
  TrajectoryPoint reference;            ///< the timeline sample (world frame, SI)
  std::vector<TimelineAction> actions;  ///< requests to make of the controller before the answer
  double t = 0.0;                       ///< s, timeline time of the answer
  bool repeated = false;                ///< a republished state answered again
};

/// What only the host can tell: its clock. Both optional (a batch run: every stamp is reachable
/// and the clock never goes back).
struct TrajectoryHostChecks {
  /// A new stamp is answered only if this returns true (the node waits for /clock to reach it).
  std::function<bool(int64_t stamp_ns)> clock_reaches;
  /// Asked for a stamp older than the last answered by more than time_jump_tolerance: true if the
  /// host's clock went back too (then the timeline restarts).
  std::function<bool(int64_t last_stamp_ns)> clock_went_back;
};

class TrajectoryParticipant {
 public:
  /// timeline: valid (already fitted to the envelope; fitTimelineToEnvelope). time_jump_tolerance
  /// s > 0. Throws TimelineError with validate()'s message, std::invalid_argument for the tolerance.
  explicit TrajectoryParticipant(const Timeline& timeline, double time_jump_tolerance = 0.5);

  /// The answer to state stamp_ns (ns of the run's clock) with measured pose p_W (m, world),
  /// q_W_B: true and *out filled, or false: the state is ignored (the reason is an event).
  bool answer(int64_t stamp_ns, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W_B,
              TrajectoryAnswer* out, const TrajectoryHostChecks& host = {});

  /// The timeline as played (after the start position was taken from the first state).
  const Timeline& timeline() const { return timeline_; }
  bool started() const { return generator_ != nullptr; }
  int64_t t0Ns() const { return t0_ns_; }
  /// ns, the stamp of the last answered state (valid once started()).
  int64_t lastStampNs() const { return last_stamp_ns_; }
  uint64_t invalidStates() const { return invalid_; }
  uint64_t futureStates() const { return future_; }
  uint64_t restarts() const { return restarts_; }
  ParticipantEvents& events() { return events_; }

 private:
  Timeline file_timeline_;  // as given (the start position is taken again after a restart)
  Timeline timeline_;
  double time_jump_tolerance_;
  std::unique_ptr<TrajectoryGenerator> generator_;  // built at the first state (start position)
  int64_t t0_ns_ = 0, last_stamp_ns_ = 0;
  bool answered_ = false;
  double last_t_ = -1.0;  // timeline time of the last answered state, s
  uint64_t invalid_ = 0, future_ = 0, restarts_ = 0;
  ParticipantEvents events_;
};

}  // namespace lockstep
}  // namespace aerial_phri
