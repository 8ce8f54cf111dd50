// TrajectoryParticipant: the trajectory player's lockstep rules (trajectory_participant.h).
#include "aerial_phri/lockstep/trajectory_participant.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "aerial_phri/lockstep/stamp.h"

namespace aerial_phri {
namespace lockstep {

namespace {
std::string seconds(int64_t ns, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, durationSec(ns));
  return buf;
}
}  // namespace

TrajectoryParticipant::TrajectoryParticipant(const Timeline& timeline, double time_jump_tolerance)
    : file_timeline_(timeline), timeline_(timeline), time_jump_tolerance_(time_jump_tolerance) {
  if (!(time_jump_tolerance > 0.0))
    throw std::invalid_argument("`time_jump_tolerance` must be > 0 s, got " + std::to_string(time_jump_tolerance));
  const std::string e = timeline.validate();
  if (!e.empty()) throw TimelineError(e);
}

bool TrajectoryParticipant::answer(int64_t stamp, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W_B,
                                   TrajectoryAnswer* out, const TrajectoryHostChecks& host) {
  if (!p_W.allFinite() || !q_W_B.coeffs().allFinite()) {
    ++invalid_;
    events_.warn("invalid_state", "trajectory: odometry.pose.pose is not finite: state ignored (" +
                                      std::to_string(invalid_) + " so far)");
    return false;
  }
  out->actions.clear();
  if (answered_ && stamp == last_stamp_ns_) {
    // A repeated t_k (the simulator republished after a timeout) is answered again, identically.
    out->reference = generator_->sample(last_t_);
    out->t = last_t_;
    out->repeated = true;
    return true;
  }
  out->repeated = false;
  if (host.clock_reaches && !host.clock_reaches(stamp)) {
    ++future_;
    events_.warn("future_state", "trajectory: future state: odometry stamped " + seconds(stamp, 6) +
                                     " s is ahead of the clock: ignored (" + std::to_string(future_) + " so far)");
    return false;
  }
  if (answered_ && stamp < last_stamp_ns_) {
    if (durationSec(last_stamp_ns_ - stamp) <= time_jump_tolerance_ || !host.clock_went_back ||
        !host.clock_went_back(last_stamp_ns_))
      return false;  // an old state: already answered
    ++restarts_;
    char tol[32];
    std::snprintf(tol, sizeof(tol), "%.3f", time_jump_tolerance_);
    events_.warn("time_jump", "trajectory: time jumped back from " + seconds(last_stamp_ns_, 3) + " s to " +
                                  seconds(stamp, 3) + " s (more than ~time_jump_tolerance " + tol +
                                  " s; a restarted simulator or bag): timeline restarted", false);
    generator_.reset();
    answered_ = false;
    last_t_ = -1.0;
  }
  if (!generator_) {
    timeline_ = file_timeline_;
    if (timeline_.start_from_odometry) timeline_.start_position_W = p_W;
    generator_.reset(new TrajectoryGenerator(timeline_));
    t0_ns_ = stamp;
  }
  const double t = durationSec(stamp - t0_ns_);
  answered_ = true;
  out->actions = generator_->actionsBetween(last_t_, t);
  last_t_ = t;
  last_stamp_ns_ = stamp;
  out->t = t;
  out->reference = generator_->sample(t);
  return true;
}

}  // namespace lockstep
}  // namespace aerial_phri
