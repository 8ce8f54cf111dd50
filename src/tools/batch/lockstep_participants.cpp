// The lockstep participants of the batch runner: each method follows the node function named in
// its comment (src/nodes/...), on the path where every answer arrives (lockstep_participants.h).
#include "lockstep_participants.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/lockstep/input_limits.h"
#include "message_emulation.h"

namespace aerial_phri {
namespace batch {

namespace {
using lockstep::kAdmittanceInputDepth;  // the nodes' own (aerial_phri/lockstep/input_limits.h)
using lockstep::kNominalMaxPosition;
using lockstep::kNominalMaxSpeed;
}  // namespace

// --- observer: wrench_observer.cpp resolve ------------------------------------------------------
LockstepObserver::LockstepObserver(const VehicleParams& model, const WrenchObserverParams& params,
                                   double stale_timeout)
    : stale_timeout_(stale_timeout) {
  std::string error = params.validate();
  if (!error.empty()) throw std::runtime_error("observer: " + error);
  observer_ = WrenchObserver::create(model, params, &error);
  if (!observer_) throw std::runtime_error("observer: " + error);
}

BodyWrench LockstepObserver::answer(int64_t t, const ObserverMeasurement& m, bool* tared, BodyWrench* untared) {
  *tared = false;
  *untared = BodyWrench();
  double dt = have_update_ ? durationSec(t - update_stamp_) : 0.0;
  if (have_update_ && dt > stale_timeout_) {
    observer_->resetEstimator();
    dt = 0.0;
  }
  if (!observer_->update(m, dt)) {  // as the node: no push known, the model error still is
    *untared = observer_->bias();
    return BodyWrench();
  }
  have_update_ = true;
  update_stamp_ = t;
  *tared = observer_->taredNow();
  *untared = observer_->raw();
  return observer_->wrench();
}

// --- admittance: admittance_shaper.cpp ---------------------------------------------------------
LockstepAdmittance::LockstepAdmittance(const AdmittanceParams& params, const AdmittanceSettings& settings)
    : settings_(settings), admittance_(new Admittance(params)) {
  AdmittanceEngagementParams e;  // AdmittanceShaper's constructor
  e.engage_after = settings.engage_after;
  e.wait_for_tare = settings.wait_for_tare;
  e.require_controller_state = settings.require_controller_state;
  e.airborne_height = settings.airborne_height;
  e.ground_height = settings.ground_height;
  engagement_.reset(new AdmittanceEngagement(e));
  admittance_->setCompliant(false);
}

// admittance_shaper.cpp onControllerState.
void LockstepAdmittance::controllerMode(int64_t stamp, ControllerMode mode) {
  if (!statuses_.empty() && stamp < statuses_.back().stamp) statuses_.clear();
  if (!statuses_.empty() && stamp == statuses_.back().stamp) statuses_.pop_back();
  statuses_.push_back(Status{stamp, mode});
  while (statuses_.size() > kAdmittanceInputDepth) statuses_.pop_front();
}

void LockstepAdmittance::nominal(int64_t stamp, const TrajectoryPoint& point) {
  if (point.p_W.norm() > kNominalMaxPosition || point.v_W.norm() > kNominalMaxSpeed) return;
  if (!nominals_.empty() && stamp < nominals_.back().stamp) return;
  if (!nominals_.empty() && stamp == nominals_.back().stamp) nominals_.pop_back();
  nominals_.push_back(Nominal{stamp, point});
  while (nominals_.size() > kAdmittanceInputDepth) nominals_.pop_front();
}

void LockstepAdmittance::estimate(int64_t stamp, const BodyWrench& w) {
  Estimate e{stamp, true, w.force_B, w.torque_B};
  const AdmittanceParams& p = admittance_->params();
  if (!e.force_B.allFinite() || !e.torque_B.allFinite() || e.force_B.norm() > p.max_force ||
      e.torque_B.norm() > p.max_torque) {
    e.valid = false;
    e.force_B.setZero();
    e.torque_B.setZero();
  }
  if (!estimates_.empty() && stamp < estimates_.back().stamp) return;
  if (!estimates_.empty() && stamp == estimates_.back().stamp) estimates_.pop_back();
  estimates_.push_back(e);
  while (estimates_.size() > kAdmittanceInputDepth) estimates_.pop_front();
}

void LockstepAdmittance::bias(int64_t stamp) {
  if (have_bias_) return;
  have_bias_ = true;
  bias_stamp_ = stamp;
}

TrajectoryPoint LockstepAdmittance::answer(int64_t stamp, const Eigen::Vector3d& p_W,
                                           const Eigen::Matrix3d& R_W_B) {
  auto done = [&](const TrajectoryPoint& out) {
    answered_ = out;
    answered_stamp_ = stamp;
    have_answer_ = true;
    R_prev_W_B_ = R_W_B;
    return out;
  };
  if (!have_answer_) {  // the first state: hold its pose
    TrajectoryPoint hold, out;
    hold.p_W = p_W;
    hold.R_W_B = R_W_B;
    first_stamp_ = stamp;
    referenceRoundTrip(hold, &out);
    return done(out);
  }
  const int64_t prev = answered_stamp_;
  const Nominal* nominal = nullptr;
  const Estimate* estimate = nullptr;
  for (auto it = nominals_.rbegin(); it != nominals_.rend() && !nominal; ++it)
    if (it->stamp <= prev) nominal = &*it;  // nominalAt(prev), else nominalBefore(prev)
  for (auto it = estimates_.rbegin(); it != estimates_.rend() && !estimate; ++it)
    if (it->stamp <= prev) estimate = &*it;
  if (estimate && estimate->stamp != prev && durationSec(prev - estimate->stamp) > settings_.estimate_timeout)
    estimate = nullptr;
  if (nominal) admittance_->setNominal(nominal->point);
  if (estimate && estimate->valid)
    admittance_->setWrench(estimate->force_B, estimate->torque_B, R_prev_W_B_);
  else
    admittance_->clearWrench();
  // AdmittanceShaper::engage: the newest controller state stamped before t_k.
  ControllerMode mode = ControllerMode::kNone;
  for (auto it = statuses_.rbegin(); it != statuses_.rend(); ++it) {
    if (it->stamp < stamp) {
      mode = it->mode;
      break;
    }
  }
  engagement_->setControllerMode(mode);
  engagement_->setTared(have_bias_ && prev >= bias_stamp_);
  engagement_->setState(durationSec(stamp - first_stamp_), p_W.z());
  engagement_->setWrenchActive(admittance_->wrenchAboveDeadband());
  engagement_->update();
  engagement_->apply(settings_.compliant, admittance_.get());
  const double dt = durationSec(stamp - prev);
  if (!admittance_->update(dt)) {
    admittance_->clearWrench();
    if (!admittance_->update(dt)) return done(answered_);
  }
  if (!nominal) return done(answered_);
  TrajectoryPoint out;
  if (!referenceRoundTrip(admittance_->shaped(), &out)) return done(answered_);
  return done(out);
}

}  // namespace batch
}  // namespace aerial_phri
