#pragma once
/**
 * @file envelope_stretcher.h
 * @brief Envelope-aware timelines: checks every segment of a Timeline against the rotor-limit
 *        wrench envelope at the reference attitude (model/wrench_envelope.h) and time-scales a
 *        segment whose peak demand exceeds a share of it (default 80 %).
 *
 * Why: the tilted hexarotor's lateral force at hover is only about 0.22-0.25 g, and holding a
 * roll of 0.2 rad uses most of its +y margin, so the moves of Rajappa's §5.7.2 timeline (thesis,
 * "6 DoF trajectory tracking"), decelerated while tilted, ask for more force than the rotors give;
 * the allocator then clips the lateral force and the vehicle leaves the reference by ~15 cm.
 *
 * A segment is one event's position move (duration > 0) and/or attitude change (duration, or
 * attitude_step_duration for a smoothed step); position steps (duration 0) carry no feedforward
 * and are not checked. Its demand is sampled from the full reference (segments of the other kind
 * that overlap it included) on a dense grid in each overlapping segment's own normalised time plus
 * the minimum-jerk acceleration peaks (tau = 1/2 -+ sqrt(3)/6). Because the dynamic wrench of a
 * minimum-jerk segment scales with 1/k^2 under t -> k t (wrench_envelope.h), the stretch factor is
 * k = sqrt(peak / share), exact for an isolated segment; overlaps are settled by repeated passes.
 * A stretched segment that would run into the next segment of its kind pushes every later event
 * (and end_time) back by the overlap.
 *
 * Refused (TimelineError naming the event): an attitude that cannot be held even at rest, along
 * any segment or at the start; a segment that would need more than max_stretch.
 */
#include <cstddef>
#include <string>
#include <vector>

#include "aerial_phri/model/wrench_envelope.h"
#include "aerial_phri/trajectory/timeline.h"
#include "aerial_phri/trajectory/trajectory_generator.h"

namespace aerial_phri {

struct EnvelopeStretchParams {
  double share = 0.8;  ///< (0, 1]: the peak demand allowed, as a share of the envelope
  /// false: check and report only (refusals still apply). A timeline with
  /// `envelope_stretch: false` is never stretched either.
  bool stretch = true;
  int samples_per_segment = 400;  ///< grid points per segment in its normalised time, >= 10
  double max_stretch = 10.0;  ///< > 1: a segment needing more is refused
  /// Empty if valid, else e.g. "`envelope_share` must be in (0, 1], got 1.2".
  std::string validate() const;
};

/// One segment's check (every checked segment gets one; `stretched` tells whether it changed).
struct SegmentStretch {
  std::size_t event = 0;       ///< index in Timeline::events
  std::string name;            ///< the event's `name`, or a description ("position -> (1, -1, 1)")
  double start = 0.0;          ///< s, timeline time the segment starts (after earlier shifts)
  double nominal_duration = 0.0;  ///< s, as written
  double duration = 0.0;       ///< s, after stretching
  double peak_nominal = 0.0;   ///< peak demand (share of the envelope) as written
  double peak = 0.0;           ///< peak demand after stretching
  double peak_time = 0.0;      ///< s, where the final peak is
  bool stretched = false;
  /// One line for the log: "events[3] `move` : peak demand 2.31 of the envelope at t = 22.0 s;
  /// duration 4.00 s -> 6.80 s (share 0.80)".
  std::string describe(double share) const;
};

class EnvelopeStretcher {
 public:
  /// envelope must be of a fully-actuated vehicle (WrenchEnvelope::fullyActuated()); params
  /// valid. Throws std::invalid_argument otherwise.
  EnvelopeStretcher(const WrenchEnvelope& envelope, const EnvelopeStretchParams& params);

  /// The timeline with its segments fitted to the envelope (unchanged if all are within the
  /// share); report receives one entry per checked segment. Throws TimelineError naming the
  /// event for a reference the vehicle can never fly.
  Timeline fit(const Timeline& timeline, std::vector<SegmentStretch>* report = nullptr) const;

  /// Peak demand of generator's reference over [t0, t1] (s), sampled as described above;
  /// *t_peak gets its time. +inf if an attitude there cannot be held at rest.
  double peakDemand(const TrajectoryGenerator& generator, double t0, double t1,
                    double* t_peak = nullptr) const;

 private:
  const WrenchEnvelope& envelope_;
  EnvelopeStretchParams params_;
};

}  // namespace aerial_phri
