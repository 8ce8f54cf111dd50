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
using lockstep::kControllerInputDepth;
using lockstep::kNominalMaxPosition;
using lockstep::kNominalMaxSpeed;
}  // namespace

// --- controller: multirotor_controller_setup.cpp (constructor) ------------------------------------
LockstepController::LockstepController(const VehicleParams& model, const GainMap& gains,
                                       const ControllerSettings& settings)
    : settings_(settings), model_(model), feedback_(settings.disturbance_feedback_shaping) {
  std::string error = settings.limits.validate();
  if (!error.empty()) throw std::runtime_error("controller reference_limits: " + error);
  limits_.reset(new ReferenceLimits(settings.limits));
  monitor_.reset(new LossOfControlMonitor(settings.loss_of_control));
  GeofenceParams fence = settings.geofence;
  fence.workspace_min_W = settings.limits.workspace_min_W;
  fence.workspace_max_W = settings.limits.workspace_max_W;
  geofence_.reset(new Geofence(fence));
  law_ = makeController(settings.law, model_, gains, &error);
  if (!law_) throw std::runtime_error("`" + settings.law + "`: " + error);
  allocator_.reset(new Allocator(model_));
  limits_->setFullyActuated(!law_->isUnderactuated());
  last_safe_command_ = Eigen::VectorXd::Zero(model_.n());
  answer_ = last_safe_command_;
  double f_max = 0.0, tau_max = 0.0;
  for (const Rotor& r : model_.rotors) {
    const double f = r.thrust(r.omega_max);
    f_max += f;
    tau_max += f * r.position_B.norm() + r.km * r.omega_max * r.omega_max;
  }
  estimate_max_force_ = settings.estimate_max_force > 0.0 ? settings.estimate_max_force : 2.0 * f_max;
  estimate_max_torque_ = settings.estimate_max_torque > 0.0 ? settings.estimate_max_torque : 2.0 * tau_max;
}

// multirotor_controller_lifecycle.cpp onTakeoff / onLand.
bool LockstepController::takeoff() {
  if (mode_ == Mode::kArmed) return true;
  if ((mode_ != Mode::kDisarmed && mode_ != Mode::kCrashed) || !have_odometry_) return false;
  if (odometry_state_.R_W_B(2, 2) < std::cos(settings_.loss_of_control.max_tilt)) return false;
  law_->reset();
  monitor_->reset();
  geofence_->reset();
  mode_ = Mode::kArmed;
  return true;
}

void LockstepController::armAtStart() {
  law_->reset();
  mode_ = Mode::kArmed;
}

void LockstepController::land() {
  if (mode_ != Mode::kArmed && mode_ != Mode::kGeofence) return;
  enterLanding(step_stamp_, odometry_state_);
}

// multirotor_controller_lifecycle.cpp enterDescent(kLanding, ...).
void LockstepController::enterLanding(int64_t stamp, const ControlState& x) {
  descent_start_ = stamp;
  descent_origin_W_ = x.p_W;
  descent_yaw_ = rollPitchYaw(x.R_W_B)(2);
  mode_ = Mode::kLanding;
}

// multirotor_controller.cpp checkSafety.
bool LockstepController::checkSafety(const ControlState& x, const TrajectoryPoint& point, double dt) {
  monitor_->setState(x);
  monitor_->setReference(point.p_W, point.v_W);
  monitor_->setSaturated(allocator_->saturated());
  monitor_->update(dt);
  if (monitor_->tripped()) {
    law_->reset();
    last_safe_command_.setZero();
    mode_ = Mode::kCrashed;
    return true;
  }
  if (mode_ == Mode::kArmed) {
    geofence_->setPosition(x.p_W);
    geofence_->update(dt);
    if (geofence_->breached()) {
      geofence_yaw_ = rollPitchYaw(x.R_W_B)(2);
      mode_ = Mode::kGeofence;
    }
  } else if (mode_ == Mode::kGeofence) {
    geofence_->update(dt);
  }
  return false;
}

// multirotor_controller.cpp onReference (after fromReferenceMsg).
void LockstepController::reference(int64_t stamp, const TrajectoryPoint& point) {
  if (!limits_->accept(point)) return;  // the last accepted reference is held
  if (!references_.empty() && stamp < references_.back().stamp) return;
  if (!references_.empty() && stamp == references_.back().stamp) references_.pop_back();
  references_.push_back(Stamped{stamp, point});
  while (references_.size() > kControllerInputDepth) references_.pop_front();
}

// multirotor_controller.cpp onEstimate.
void LockstepController::estimate(int64_t stamp, const BodyWrench& w) {
  StampedWrench e{stamp, w.force_B, w.torque_B};
  if (!e.force_B.allFinite() || !e.torque_B.allFinite() || e.force_B.norm() > estimate_max_force_ ||
      e.torque_B.norm() > estimate_max_torque_) {
    e.force_B.setZero();
    e.torque_B.setZero();
  }
  if (!estimates_.empty() && stamp < estimates_.back().stamp) return;
  if (!estimates_.empty() && stamp == estimates_.back().stamp) estimates_.pop_back();
  estimates_.push_back(e);
  while (estimates_.size() > kControllerInputDepth) estimates_.pop_front();
}

// multirotor_controller.cpp referenceFor.
TrajectoryPoint LockstepController::referenceFor(int64_t stamp, const ControlState& x) {
  const Stamped* r = nullptr;
  for (auto it = references_.rbegin(); it != references_.rend(); ++it) {
    if (it->stamp < stamp) {
      r = &*it;
      break;
    }
  }
  TrajectoryPoint point;
  if (!r) {
    point.p_W = x.p_W;
    point.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, rollPitchYaw(x.R_W_B)(2));
    return point;
  }
  if (durationSec(stamp - r->stamp) <= settings_.reference_timeout) return r->point;
  point.p_W = r->point.p_W;
  point.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, rollPitchYaw(r->point.R_W_B)(2));
  return point;
}

// multirotor_controller.cpp applyDisturbanceFeedback.
void LockstepController::applyDisturbanceFeedback(int64_t stamp, const ControlState& x, double dt) {
  if (!settings_.disturbance_feedback) return;
  const bool usable = mode_ == Mode::kArmed || mode_ == Mode::kLanding;
  if (!usable) {
    feedback_.reset();
    law_->setWrenchCompensation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    return;
  }
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero(), torque_B = Eigen::Vector3d::Zero();
  const StampedWrench* e = nullptr;
  for (auto it = estimates_.rbegin(); it != estimates_.rend(); ++it) {
    if (it->stamp < stamp) {
      e = &*it;
      break;
    }
  }
  if (e && durationSec(stamp - e->stamp) <= settings_.estimate_timeout) {
    force_W = x.R_W_B * e->force_B;
    torque_B = e->torque_B;
  }
  feedback_.update(force_W, torque_B, dt);
  law_->setWrenchCompensation(feedback_.force_W(), feedback_.torque_B());
}

// multirotor_controller_lifecycle.cpp descentReference.
TrajectoryPoint LockstepController::descentReference(int64_t stamp) const {
  TrajectoryPoint r;
  const double tau = std::max(0.0, durationSec(stamp - descent_start_));
  r.p_W = descent_origin_W_ - settings_.descent_speed * tau * Eigen::Vector3d::UnitZ();
  r.v_W = -settings_.descent_speed * Eigen::Vector3d::UnitZ();
  r.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, descent_yaw_);
  return r;
}

// multirotor_controller.cpp onOdometry (every input in) -> step.
const Eigen::VectorXd& LockstepController::answer(int64_t stamp, const ControlState& x) {
  have_odometry_ = true;
  odometry_state_ = x;
  const double dt = have_step_ ? std::max(0.0, durationSec(stamp - step_stamp_)) : 0.0;
  have_step_ = true;
  step_stamp_ = stamp;
  saturated_ = false;
  if (mode_ == Mode::kDisarmed || mode_ == Mode::kCrashed) {
    answer_.setZero();
    return answer_;
  }
  if (mode_ == Mode::kGeofence && geofence_->dwellOver()) {
    law_->reset();
    enterLanding(stamp, x);
  }
  TrajectoryPoint point;
  if (mode_ == Mode::kLanding) {
    point = descentReference(stamp);
  } else if (mode_ == Mode::kGeofence) {  // multirotor_controller.cpp geofenceReference
    point.p_W = geofence_->holdPosition_W();
    point.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, geofence_yaw_);
  } else {
    point = referenceFor(stamp, x);
  }
  applyDisturbanceFeedback(stamp, x, dt);
  law_->setIntegrationEnabled(mode_ == Mode::kArmed);
  if (!law_->update(x, toControlReference(point), dt) || !allocator_->allocate(law_->wrench())) {
    answer_ = last_safe_command_;
    return answer_;
  }
  saturated_ = allocator_->saturated();
  law_->setAllocationSaturated(saturated_);
  last_safe_command_ = allocator_->omega();
  if (checkSafety(x, point, dt)) {
    answer_.setZero();
    return answer_;
  }
  if (mode_ == Mode::kLanding && x.p_W.z() - point.p_W.z() > settings_.touchdown_lag) {
    mode_ = Mode::kDisarmed;
    law_->reset();
    last_safe_command_.setZero();
  }
  if (mode_ == Mode::kDisarmed) answer_.setZero();
  else answer_ = last_safe_command_;
  return answer_;
}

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
