// AdmittanceParticipant: the admittance's lockstep answer (admittance_participant.h), once for
// the admittance node and the batch runner.
#include "aerial_phri/lockstep/admittance_participant.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "aerial_phri/lockstep/input_limits.h"
#include "aerial_phri/lockstep/stamp.h"

namespace aerial_phri {
namespace lockstep {

namespace {

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
  char b[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(b, sizeof b, format, args);
  va_end(args);
  return b;
}

double sec(int64_t t) { return 1e-9 * static_cast<double>(t); }

}  // namespace

AdmittanceParticipant::AdmittanceParticipant(const AdmittanceSettings& settings)
    : settings_(settings),
      compliant_(settings.compliant),
      nominals_(kAdmittanceInputDepth),
      estimates_(kAdmittanceInputDepth),
      // A controller/state older than the newest: a restarted clock or controller (any amount).
      modes_(kAdmittanceInputDepth, 0) {
  const std::string error = settings.validate();
  if (!error.empty()) throw std::runtime_error("admittance: " + error);
  admittance_.reset(new Admittance(settings.params));
  admittance_->setCompliant(false);  // until engaged
  engagement_.reset(new AdmittanceEngagement(settings.engagement));
  AdmittanceLiveSettings live;
  live.params = admittance_->params();
  live.compliant = compliant_;
  tuning_.reset(new LiveTuning<AdmittanceLiveSettings>(
      "admittance", live,
      [](AdmittanceLiveSettings& s, const std::string& key, int index) { return s.params.member(key, index); },
      [](AdmittanceLiveSettings& s, const std::string& name) { return name == "compliant" ? &s.compliant : nullptr; }));
}

// --- inputs -------------------------------------------------------------------------------------------
void AdmittanceParticipant::nominal(int64_t stamp, const TrajectoryPoint& point) {
  if (point.p_W.norm() > kNominalMaxPosition || point.v_W.norm() > kNominalMaxSpeed) {
    events_.warn("nominal", fmt("reference/nominal rejected: |p_W| %.3g m or |v_W| %.3g m/s is absurd; keeping "
                                "the last one", point.p_W.norm(), point.v_W.norm()));
    return;
  }
  nominals_.insert(stamp, point);
}

void AdmittanceParticipant::nominalRejected(const std::string& why) {
  events_.warn("nominal", "reference/nominal rejected: " + why + "; keeping the last one");
}

void AdmittanceParticipant::estimate(int64_t stamp, const BodyWrench& w, const std::string& frame) {
  Estimate e;
  e.valid = true;
  e.w = w;
  const char* names[6] = {"force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"};
  for (int i = 0; i < 6 && e.valid; ++i) {
    if (!std::isfinite(i < 3 ? w.force_B(i) : w.torque_B(i - 3))) {
      events_.warn("estimate", std::string("wrench/estimate.wrench.") + names[i] +
                                   " is not finite; counted as zero (the nominal reference is flown)");
      e.valid = false;
    }
  }
  const std::string suffix = "base_link";
  if (e.valid && !frame.empty() &&
      (frame.size() < suffix.size() || frame.compare(frame.size() - suffix.size(), suffix.size(), suffix) != 0)) {
    events_.warn("estimate_frame", "wrench/estimate.header.frame_id `" + frame +
                                       "` is not the body frame (<ns>/base_link); counted as zero");
    e.valid = false;
  }
  // |force| > admittance/max_force is checked where the estimate is used (answer): the limit is
  // live, and a change applies at a period boundary, not at an estimate's arrival.
  if (!e.valid) e.w = BodyWrench();
  if (estimates_.insert(stamp, e) == StampedBuffer<Estimate>::Insertion::kDroppedOutOfOrder) return;
  // The observer answers in step again (e.g. after a restart): wait for it from now on.
  if (have_answer_ && stamp >= answered_stamp_) estimate_in_step_ = true;
}

void AdmittanceParticipant::bias(int64_t stamp) {
  if (have_bias_) return;
  have_bias_ = true;
  bias_stamp_ = stamp;
  events_.info("tare", fmt("the observer tared at t = %.3f s", sec(stamp)));
}

void AdmittanceParticipant::controllerMode(int64_t stamp, ControllerMode mode) {
  const StampedBuffer<ControllerMode>::Entry* newest = modes_.newest();
  const int64_t newest_stamp = newest ? newest->stamp_ns : 0;
  if (modes_.insert(stamp, mode, [](int64_t) { return true; }) == StampedBuffer<ControllerMode>::Insertion::kRestarted)
    events_.warn("mode", fmt("controller/state stamped %.3f s after one stamped %.3f s (a restarted clock or "
                             "controller): the older states are forgotten", sec(stamp), sec(newest_stamp)),
                 false);
}

void AdmittanceParticipant::controllerModeUnknown(int64_t stamp, const std::string& name) {
  events_.warn("mode_unknown", "controller/state.mode `" + name + "` is not a known mode (disarmed, armed, "
               "landing, failsafe, blind_failsafe, crashed, geofence): taken as not flying `reference` (not engaged)");
  controllerMode(stamp, ControllerMode::kOther);
}

// --- lockstep -------------------------------------------------------------------------------------------
bool AdmittanceParticipant::inputsMissing() const {
  if (!have_answer_ || !settings_.lockstep) return false;
  const int64_t prev = answered_stamp_;
  const auto* n = nominals_.newestBefore(prev + 1);
  const auto* e = estimates_.newestBefore(prev + 1);
  const bool nominal_missing = !n || n->stamp_ns != prev;
  const bool estimate_missing = (!e || e->stamp_ns != prev) && estimate_in_step_;
  return nominal_missing || estimate_missing;
}

void AdmittanceParticipant::applyTuning(int64_t stamp) {
  std::string note;
  if (!tuning_->takeDue(stamp, &note)) return;
  const AdmittanceLiveSettings& s = tuning_->current();
  const std::string error = admittance_->setParams(s.params);
  if (!error.empty()) {  // validated on request: cannot happen, but never apply half
    events_.error("tuning", fmt("live change not applied at t = %.3f s: %s", sec(stamp), error.c_str()));
    return;
  }
  compliant_ = s.compliant;
  events_.info("tuning", fmt("live change applied at t = %.3f s: %s", sec(stamp), note.c_str()));
}

void AdmittanceParticipant::engage(int64_t stamp, int64_t prev, double z_W) {
  AdmittanceEngagement& e = *engagement_;
  const auto* mode = modes_.newestBefore(stamp);
  e.setControllerMode(mode ? mode->value : ControllerMode::kNone);
  e.setTared(have_bias_ && prev >= bias_stamp_);
  const double since_first = durationSec(stamp - first_stamp_);
  e.setState(since_first, z_W);
  e.setWrenchActive(admittance_->wrenchAboveDeadband());
  e.update();
  if (e.changed() || e.reasonChanged() || e.resetStarted()) {
    const Eigen::Vector3d d = admittance_->displacement_W();
    if (e.engaged())
      events_.info("engage", fmt("engaged at t = %.3f s (%s; controller armed, %.3f m above the ground reference)",
                                 sec(stamp), compliant_ ? "compliant" : "stiff", e.heightAboveGround()));
    else if (e.action() == AdmittanceEngagement::Action::kReset)
      events_.info("engage", fmt("not engaged at t = %.3f s (%s): reset to the nominal reference (displacement "
                                 "was [%.3f %.3f %.3f] m)", sec(stamp), e.reason().c_str(), d.x(), d.y(), d.z()));
    else
      events_.info("engage", fmt("not engaged at t = %.3f s (%s): the displacement [%.3f %.3f %.3f] m decays to "
                                 "the nominal reference", sec(stamp), e.reason().c_str(), d.x(), d.y(), d.z()));
  }
  if (e.params().require_controller_state && modes_.empty() && since_first > 2.0)
    events_.warn("no_controller_state",
                 fmt("no controller/state (aerial_phri/ControllerStatus) for %.1f s of sim time and "
                     "~require_controller_state is true: not engaged, flying reference/nominal (start the "
                     "controller, or set ~require_controller_state false to run without one)", since_first));
  e.apply(compliant_, admittance_.get());
}

const TrajectoryPoint& AdmittanceParticipant::done(int64_t stamp, const TrajectoryPoint& out,
                                                   const Eigen::Matrix3d& R_W_B) {
  answered_ = out;
  have_answer_ = true;
  answered_stamp_ = stamp;
  R_prev_W_B_ = R_W_B;
  return answered_;
}

const TrajectoryPoint& AdmittanceParticipant::answer(int64_t stamp, const Eigen::Vector3d& p_in,
                                                     const Eigen::Matrix3d& R_in) {
  if (p_in.allFinite()) last_p_W_ = p_in;
  const Eigen::Vector3d p_W = last_p_W_;
  Eigen::Matrix3d R_W_B = R_in;
  if (!R_in.allFinite()) {
    events_.warn("odometry", "odometry.pose.pose.orientation unusable; using the last attitude");
    R_W_B = R_prev_W_B_;
  }
  if (!have_answer_) {
    // The first state: no input stamped before it. Hold the current pose (the controller has no
    // reference before t_0 either); the displacement starts at zero.
    TrajectoryPoint hold;
    hold.p_W = p_W;
    hold.R_W_B = R_W_B;
    first_stamp_ = stamp;
    estimate_in_step_ = false;
    return done(stamp, hold, R_W_B);
  }
  const int64_t prev = answered_stamp_;
  applyTuning(stamp);  // live changes due at this period boundary (docs/live_tuning.md)
  const bool lockstep = settings_.lockstep;
  // The inputs of t_{k-1}; else the last good ones (real time: the newest stamped before t_k).
  const auto* nominal = nominals_.newestBefore(prev + 1);
  if (nominal && nominal->stamp_ns != prev && !lockstep) nominal = nominals_.newestBefore(stamp);
  const auto* estimate = estimates_.newestBefore(prev + 1);
  if (estimate && estimate->stamp_ns == prev) {
    estimate_in_step_ = true;
  } else {
    if (lockstep) estimate_in_step_ = false;  // the observer is late, dropped or dead: do not wait for it
    if (!lockstep) estimate = estimates_.newestBefore(stamp);
    if (estimate && durationSec(prev - estimate->stamp_ns) > settings_.estimate_timeout) estimate = nullptr;
  }
  if (!nominal && !lockstep) nominal = nominals_.newestBefore(stamp);

  if (nominal) admittance_->setNominal(nominal->value);
  const AdmittanceParams& p = admittance_->params();
  const bool valid = estimate && estimate->value.valid;
  if (valid && (estimate->value.w.force_B.norm() > p.max_force || estimate->value.w.torque_B.norm() > p.max_torque)) {
    events_.warn("estimate_absurd",
                 fmt("wrench/estimate |force| %.3g N or |torque| %.3g N m beyond admittance/max_force %.3g N, "
                     "max_torque %.3g N m; counted as zero", estimate->value.w.force_B.norm(),
                     estimate->value.w.torque_B.norm(), p.max_force, p.max_torque));
    estimate = nullptr;
  }
  if (estimate && estimate->value.valid)
    admittance_->setWrench(estimate->value.w.force_B, estimate->value.w.torque_B, R_prev_W_B_);
  else
    admittance_->clearWrench();
  // Engaged only while armed, airborne and tared (and switched compliant), from a quiet estimate
  // on; otherwise back to the nominal reference (admittance_engagement.h).
  engage(stamp, prev, p_W.z());
  const double dt = durationSec(stamp - prev);
  if (!admittance_->update(dt)) {
    events_.warn("rejected", admittance_->rejectReason() + "; wrench counted as zero");
    admittance_->clearWrench();
    if (!admittance_->update(dt)) {  // the nominal itself is unusable: the last answer again
      events_.warn("rejected_nominal", admittance_->rejectReason() + "; last reference kept");
      return done(stamp, TrajectoryPoint(answered_), R_W_B);
    }
  }
  if (admittance_->rollPitchTorqueIgnored() && !roll_pitch_warned_) {
    roll_pitch_warned_ = true;
    events_.warn("roll_pitch_ignored", "roll/pitch torque on an underactuated vehicle ignored (only x, y, z and "
                 "yaw are shaped)", false);
  }
  if (!nominal) return done(stamp, TrajectoryPoint(answered_), R_W_B);  // no nominal ever: hold the first pose
  return done(stamp, admittance_->shaped(), R_W_B);
}

}  // namespace lockstep
}  // namespace aerial_phri
