// ControllerParticipant: the controller's lockstep behaviour, once for every host
// (controller_participant.h). Formerly the node's multirotor_controller.cpp / _lifecycle.cpp and
// a replica in src/tools/batch/lockstep_participants.cpp.
#include "aerial_phri/lockstep/controller_participant.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

#include "aerial_phri/common/format.h"
#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/control_reference.h"
#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/lockstep/input_limits.h"
#include "aerial_phri/lockstep/stamp.h"

namespace aerial_phri {
namespace lockstep {

namespace {

double sec(int64_t ns) { return durationSec(ns); }

int64_t jumpNs(const ControllerSettings& s) { return static_cast<int64_t>(std::llround(1e9 * s.time_jump_tolerance)); }

TrajectoryPoint levelHold(const Eigen::Vector3d& p_W, double yaw) {
  TrajectoryPoint point;
  point.p_W = p_W;
  point.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, yaw);
  return point;
}

}  // namespace

ControllerParticipant::ControllerParticipant(const VehicleParams& urdf_model, const GainMap& gains,
                                             const ControllerSettings& settings)
    : settings_(settings),
      references_(kControllerInputDepth, jumpNs(settings)),
      nominals_(kControllerInputDepth, jumpNs(settings)),
      estimates_(kControllerInputDepth, jumpNs(settings)) {
  std::string error = settings_.validate();
  if (!error.empty()) throw std::runtime_error(error);
  model_ = scaledModel(urdf_model, settings_.model_mass_scale, settings_.model_inertia_scale);
  limits_.reset(new ReferenceLimits(settings_.limits));
  monitor_.reset(new LossOfControlMonitor(settings_.loss_of_control));
  settings_.geofence.workspace_min_W = settings_.limits.workspace_min_W;  // the fence is the workspace + margin
  settings_.geofence.workspace_max_W = settings_.limits.workspace_max_W;
  geofence_.reset(new Geofence(settings_.geofence));
  feedback_ = DisturbanceFeedback(settings_.disturbance_feedback_shaping);
  law_ = makeController(settings_.law, model_, gains, &error);
  if (!law_) throw std::runtime_error("`" + settings_.law + "`: " + error);
  allocator_.reset(new Allocator(model_));
  limits_->setFullyActuated(!law_->isUnderactuated());
  if (settings_.haptic.enabled)
    haptic_.reset(new ControllerHaptic(settings_.haptic, model_, !law_->isUnderactuated(), jumpNs(settings_)));
  last_safe_command_ = Eigen::VectorXd::Zero(model_.n());
  answer_ = blind_command_ = last_safe_command_;
  // Absurd estimates: twice what all rotors at full speed produce (force; torque about the CoM).
  double f_max = 0.0, tau_max = 0.0;
  for (const Rotor& r : model_.rotors) {
    const double f = r.thrust(r.omega_max);
    f_max += f;
    tau_max += f * r.position_B.norm() + r.km * r.omega_max * r.omega_max;
  }
  estimate_max_force_ = settings_.estimate_max_force > 0.0 ? settings_.estimate_max_force : 2.0 * f_max;
  estimate_max_torque_ = settings_.estimate_max_torque > 0.0 ? settings_.estimate_max_torque : 2.0 * tau_max;
  // The start-up status, before any input (a host publishes it latched).
  setMode(ControllerMode::kDisarmed, "start-up", true);
}

ControllerParticipant::~ControllerParticipant() = default;

// --- modes ----------------------------------------------------------------------------------

void ControllerParticipant::setMode(ControllerMode mode, const std::string& why, bool force) {
  if (mode == mode_ && !force) return;
  mode_ = mode;
  events_.info("mode", format("%s (%s)", controllerModeName(mode), why.c_str()));
  ControllerModeChange c;
  c.mode = mode;
  c.armed = armedMode();
  c.why = why;
  // Stamped with the last state stepped on: a participant answering t_k uses the newest status
  // stamped before t_k, so a change inside a step reaches it at the next state.
  c.stamp_ns = have_step_ ? step_stamp_ : (have_state_ ? state_stamp_ : 0);
  mode_changes_.push_back(c);
}

ControllerReply ControllerParticipant::takeoff() {
  ControllerReply r;
  if (mode_ == ControllerMode::kArmed) {
    r.success = true;
    r.message = "already armed";
  } else if (mode_ != ControllerMode::kDisarmed && mode_ != ControllerMode::kCrashed) {
    r.message = std::string("cannot take off while ") + controllerModeName(mode_);
  } else if (!have_odometry_ || (have_imu_ && odometryStale(imu_stamp_))) {
    r.message = "no fresh odometry";
  } else if (odometry_state_.R_W_B(2, 2) < std::cos(settings_.loss_of_control.max_tilt)) {
    // Crashed upside down or on its side: arming would only spin the rotors into the ground.
    r.message = "tilted " + std::to_string(std::acos(std::max(-1.0, odometry_state_.R_W_B(2, 2)))) +
                " rad (> loss_of_control/max_tilt): set the vehicle upright first";
  } else {
    // A crashed vehicle re-arms only here (an explicit takeoff): monitor and fence start afresh.
    const bool after_crash = mode_ == ControllerMode::kCrashed;
    law_->reset();
    monitor_->reset();
    geofence_->reset();
    setMode(ControllerMode::kArmed, after_crash ? "takeoff after a crash" : "takeoff");
    r.success = true;
    r.message = "armed: climbing to the reference";
  }
  return r;
}

ControllerReply ControllerParticipant::land() {
  ControllerReply r;
  if (mode_ == ControllerMode::kArmed || mode_ == ControllerMode::kGeofence) {
    enterDescent(ControllerMode::kLanding, have_step_ ? step_stamp_ : odometry_stamp_, odometry_state_,
                 "land requested");
    r.success = true;
    r.message = "landing";
  } else {
    r.success = mode_ != ControllerMode::kFailsafe && mode_ != ControllerMode::kBlindFailsafe;
    r.message = std::string("already ") + controllerModeName(mode_);
  }
  return r;
}

void ControllerParticipant::armAtStart() {
  law_->reset();
  setMode(ControllerMode::kArmed, "armed at start");
}

void ControllerParticipant::enterDescent(ControllerMode mode, int64_t stamp, const ControlState& x,
                                         const std::string& why) {
  descent_start_ = stamp;
  descent_origin_W_ = x.p_W;
  descent_yaw_ = rollPitchYaw(x.R_W_B)(2);
  setMode(mode, why);
}

TrajectoryPoint ControllerParticipant::descentReference(int64_t stamp) const {
  // Level at the entry heading, descending from the entry position at ~descent_speed.
  TrajectoryPoint r;
  const double tau = std::max(0.0, sec(stamp - descent_start_));
  r.p_W = descent_origin_W_ - settings_.descent_speed * tau * Eigen::Vector3d::UnitZ();
  r.v_W = -settings_.descent_speed * Eigen::Vector3d::UnitZ();
  r.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, descent_yaw_);
  return r;
}

TrajectoryPoint ControllerParticipant::geofenceReference() const {
  return levelHold(geofence_->holdPosition_W(), geofence_yaw_);
}

void ControllerParticipant::enterBlind(int64_t now) {
  // Level, the trim torque, a little less thrust than the law last asked for (clamped around
  // m g): a descent of about (1 - fraction) g, bounded in time. Open loop, so the body rate the
  // vehicle enters with would tilt it by omega t: predict that rate from the newest measured one
  // and the torque the rotors held since, J d(omega)/dt = tau_applied - tau_trim, and cancel it
  // over ~blind_rate_cancel_time before holding the trim alone.
  const double mg = model_.mass * kGravity;
  const double hover = trim_.learnt() ? trim_.thrust() : mg;
  blind_thrust_ = settings_.blind_thrust_fraction * std::max(0.8 * mg, std::min(1.2 * mg, hover));
  blind_yaw_ = rollPitchYaw(odometry_state_.R_W_B)(2);
  const Eigen::Vector3d trim = trim_.learnt() ? trim_.torque_B() : Eigen::Vector3d::Zero();
  const bool imu_newer = have_imu_ && imu_stamp_ > odometry_stamp_;
  const int64_t rate_stamp = imu_newer ? imu_stamp_ : odometry_stamp_;
  const double horizon = std::max(0.0, sec(now - rate_stamp));
  const Eigen::Vector3d& omega_entry = blind_entry_rate_B_ =
      (imu_newer ? imu_omega_B_ : odometry_state_.omega_B) +
      model_.inertia.ldlt().solve(applied_torque_B_ - trim) * horizon;  // rad/s, body, predicted
  BodyWrench w;
  w.force_B = Eigen::Vector3d(0.0, 0.0, blind_thrust_);
  w.torque_B = trim;
  blind_trim_command_ = allocator_->allocate(w) ? allocator_->omega() : last_safe_command_;
  blind_command_ = blind_trim_command_;
  blind_cancelling_ = false;
  if (settings_.blind_rate_cancel_time > 0.0) {
    BodyWrench c = w;
    c.torque_B -= model_.inertia * omega_entry / settings_.blind_rate_cancel_time;
    if (allocator_->allocate(c) && !allocator_->saturated()) {
      blind_command_ = allocator_->omega();
      blind_cancelling_ = true;
    }
  }
  blind_start_ = now;
  events_.error("blind", format("odometry stale for %.3f s (> ~stale_odometry_timeout %.3f s) and imu for %.3f s (> "
                                "~imu_timeout %.3f s): blind failsafe, the trim torque (%.4f, %.4f, %.4f) N m learnt "
                                "in flight and %.3f N (%.2f of the hover thrust) for %.2f s, then motors off; the "
                                "predicted entry rate (%.4f, %.4f, %.4f) rad/s %s",
                                sec(now - odometry_stamp_), settings_.stale_odometry_timeout,
                                have_imu_ ? sec(now - imu_stamp_) : -1.0, settings_.imu_timeout, trim.x(), trim.y(),
                                trim.z(), blind_thrust_, settings_.blind_thrust_fraction, settings_.blind_duration,
                                omega_entry.x(), omega_entry.y(), omega_entry.z(),
                                blind_cancelling_ ? format("cancelled over %.2f s (~blind_rate_cancel_time)",
                                                           settings_.blind_rate_cancel_time).c_str()
                                : settings_.blind_rate_cancel_time > 0.0 ? "not cancelled: the rotors cannot (clipped)"
                                                                         : "not cancelled (~blind_rate_cancel_time 0)"));
  setMode(ControllerMode::kBlindFailsafe, "odometry and imu stale");
}

bool ControllerParticipant::tick(int64_t now, Eigen::VectorXd* omega) {
  if (!armedMode() || !have_odometry_) return false;
  const double odometry_age = sec(now - odometry_stamp_);
  const double imu_age = have_imu_ ? sec(now - imu_stamp_) : odometry_age;
  if (mode_ == ControllerMode::kBlindFailsafe) {
    if (blind_cancelling_ && sec(now - blind_start_) >= settings_.blind_rate_cancel_time) {
      blind_command_ = blind_trim_command_;  // the entry rate is cancelled: hold the trim
      blind_cancelling_ = false;
    }
    if (sec(now - blind_start_) >= settings_.blind_duration) {
      blind_command_.setZero();
      blind_cancelling_ = false;
      last_safe_command_.setZero();
      law_->reset();
      setMode(ControllerMode::kDisarmed, "blind failsafe over: motors off");
    }
    *omega = holdCommand();
    return true;
  }
  if (odometry_age > settings_.stale_odometry_timeout && imu_age > settings_.imu_timeout) {
    enterBlind(now);
    *omega = blind_command_;
    return true;
  }
  if (have_imu_ && imu_age > settings_.imu_timeout)
    events_.warn("imu_stale", format("imu stale for %.3f s (> ~imu_timeout %.3f s): no IMU failsafe if odometry "
                                     "stops", imu_age, settings_.imu_timeout));
  return false;
}

Eigen::VectorXd ControllerParticipant::holdCommand() const {
  if (!armedMode()) return Eigen::VectorXd::Zero(model_.n());
  return mode_ == ControllerMode::kBlindFailsafe ? blind_command_ : last_safe_command_;
}

bool ControllerParticipant::odometryStale(int64_t stamp) const {
  return have_odometry_ && sec(stamp - odometry_stamp_) > settings_.stale_odometry_timeout;
}

void ControllerParticipant::resetAfterTimeJump(int64_t from, int64_t to) {
  ++time_jumps_;
  events_.warn("time_jump",
               format("time jumped back from %.3f s to %.3f s (more than ~time_jump_tolerance %.3f s; a restarted "
                      "simulator or bag): law, stamps, reference and estimate buffers reset (%lu time jump(s))",
                      sec(from), sec(to), settings_.time_jump_tolerance, static_cast<unsigned long>(time_jumps_)),
               false);
  law_->reset();
  have_step_ = have_state_ = have_odometry_ = have_imu_ = false;
  references_.reset();
  nominals_.reset();
  estimates_.reset();
  if (haptic_) haptic_->reset();
  flying_nominal_ = reference_stale_ = estimate_stale_ = have_estimate_ = false;
  feedback_.reset();
  // A descent or blind failsafe refers to stamps of the old time line: stop it.
  if (mode_ == ControllerMode::kLanding || mode_ == ControllerMode::kFailsafe ||
      mode_ == ControllerMode::kBlindFailsafe || mode_ == ControllerMode::kGeofence) {
    last_safe_command_.setZero();
    setMode(ControllerMode::kDisarmed, "time jumped back during a descent");
  }
}

// --- inputs ---------------------------------------------------------------------------------

ControllerParticipant::Input ControllerParticipant::insert(StampedBuffer<TrajectoryPoint>* buffer, int64_t stamp,
                                                           const TrajectoryPoint& point) {
  // A restarted source (time went back with the clock) starts a new buffer; else out of order.
  return buffer->insert(stamp, point, clock_went_back_) == StampedBuffer<TrajectoryPoint>::Insertion::kDroppedOutOfOrder
             ? Input::kDroppedOutOfOrder
             : Input::kAccepted;
}

ControllerParticipant::Input ControllerParticipant::reference(int64_t stamp, const TrajectoryPoint& point) {
  if (!limits_->accept(point)) {
    events_.warn("reference_rejected",
                 format("reference rejected by the limits: %s; holding the last accepted reference (%lu rejected so far)",
                        limits_->rejectReason().c_str(), static_cast<unsigned long>(limits_->rejected())));
    return Input::kRejected;
  }
  return insert(&references_, stamp, point);
}

ControllerParticipant::Input ControllerParticipant::nominal(int64_t stamp, const TrajectoryPoint& point) {
  if (!settings_.nominal_fallback) return Input::kRejected;
  if (!limits_->accept(point)) {
    events_.warn("nominal_rejected", "reference/nominal rejected: " + limits_->rejectReason() + "; not a fallback");
    return Input::kRejected;
  }
  return insert(&nominals_, stamp, point);
}

ControllerParticipant::Input ControllerParticipant::estimate(int64_t stamp, const BodyWrench& in) {
  BodyWrench e = in;
  std::string why;
  if (!e.force_B.allFinite()) why = "wrench.force is not finite";
  else if (!e.torque_B.allFinite()) why = "wrench.torque is not finite";
  else if (e.force_B.norm() > estimate_max_force_)
    why = "|wrench.force| = " + std::to_string(e.force_B.norm()) + " N is above " +
          std::to_string(estimate_max_force_) + " N (~estimate_max_force)";
  else if (e.torque_B.norm() > estimate_max_torque_)
    why = "|wrench.torque| = " + std::to_string(e.torque_B.norm()) + " N m is above " +
          std::to_string(estimate_max_torque_) + " N m (~estimate_max_torque)";
  if (!why.empty()) {
    // It still answers its stamp (a lockstep state may wait for it), with zero.
    events_.warn("estimate_rejected", "wrench/estimate rejected: " + why + "; treated as zero");
    e.force_B.setZero();
    e.torque_B.setZero();
  }
  if (estimates_.insert(stamp, e, clock_went_back_) == StampedBuffer<BodyWrench>::Insertion::kDroppedOutOfOrder)
    return Input::kDroppedOutOfOrder;
  have_estimate_ = true;
  return why.empty() ? Input::kAccepted : Input::kRejected;
}

ControllerParticipant::Input ControllerParticipant::hapticWrench(int64_t stamp, const HapticWrench& w) {
  if (!haptic_) return Input::kRejected;
  return haptic_->wrench(stamp, w, clock_went_back_) == StampedBuffer<HapticWrench>::Insertion::kDroppedOutOfOrder
             ? Input::kDroppedOutOfOrder
             : Input::kAccepted;
}

void ControllerParticipant::hapticImu(int64_t stamp, const Eigen::Vector3d& f_B) {
  if (haptic_) haptic_->imu(stamp, f_B);
}

// --- states ---------------------------------------------------------------------------------

void ControllerParticipant::odometry(int64_t stamp, const ControlState& x) {
  state_stamp_ = have_state_ ? std::max(state_stamp_, stamp) : stamp;
  have_state_ = true;
  have_odometry_ = true;
  odometry_stamp_ = stamp;
  odometry_state_ = x;
}

void ControllerParticipant::imu(int64_t stamp, const ControllerImu& s) {
  if (mode_ == ControllerMode::kFailsafe && have_imu_ && stamp > imu_stamp_) {
    // Dead reckoning: dv/dt = R f_B - g e_z (specific force), semi-implicit Euler.
    const double dt = sec(stamp - imu_stamp_);
    v_est_W_ += dt * (s.R_W_B * s.specific_force_B - kGravity * Eigen::Vector3d::UnitZ());
    p_est_W_ += dt * v_est_W_;
  }
  have_imu_ = true;
  imu_stamp_ = stamp;
  imu_omega_B_ = s.omega_B;
  state_stamp_ = have_state_ ? std::max(state_stamp_, stamp) : stamp;
  have_state_ = true;
}

bool ControllerParticipant::answerImu(int64_t stamp, const ControllerImu& s, Eigen::VectorXd* omega) {
  if (mode_ == ControllerMode::kBlindFailsafe) {  // odometry lost for good: the blind command
    *omega = blind_command_;
    return true;
  }
  if (!odometryStale(stamp)) return false;
  if (mode_ == ControllerMode::kArmed || mode_ == ControllerMode::kLanding || mode_ == ControllerMode::kGeofence) {
    // Start dead reckoning from the last good odometry.
    p_est_W_ = odometry_state_.p_W;
    v_est_W_ = odometry_state_.v_W;
    const ControlState x = odometry_state_;
    enterDescent(ControllerMode::kFailsafe, stamp, x, "stale odometry");
    events_.error("odometry_stale",
                  format("odometry stale for %.3f s (> %.3f s): failsafe, level attitude from the IMU and descent at "
                         "%.2f m/s", sec(stamp - odometry_stamp_), settings_.stale_odometry_timeout,
                         settings_.descent_speed));
  }
  if (mode_ == ControllerMode::kFailsafe) {
    ControlState x;
    x.p_W = p_est_W_;
    x.v_W = v_est_W_;
    x.R_W_B = s.R_W_B;
    x.omega_B = s.omega_B;
    saturated_ = false;
    step(stamp, x);
    *omega = answer_;
  } else {
    *omega = Eigen::VectorXd::Zero(model_.n());
  }
  return true;
}

const Eigen::VectorXd& ControllerParticipant::answer(int64_t stamp, const ControlState& x) {
  saturated_ = false;
  step(stamp, x);
  return answer_;
}

TrajectoryPoint ControllerParticipant::referenceFor(int64_t t_ns, const ControlState& x) {
  const auto* r = references_.newestBefore(t_ns);
  if (!r) return levelHold(x.p_W, rollPitchYaw(x.R_W_B)(2));  // armed without any reference yet: hold here, level
  const double age = sec(t_ns - r->stamp_ns);
  if (age <= settings_.reference_timeout) {
    if (reference_stale_) {
      reference_stale_ = flying_nominal_ = false;
      events_.info("reference_fresh", format("reference fresh again at t = %.3f s: flying it", sec(t_ns)));
    }
    return r->value;
  }
  // Stale, but the admittance's input is fresh: fly that (a killed admittance leaves the vehicle
  // on its trajectory, as without the admittance).
  const auto* n = nominals_.newestBefore(t_ns);
  if (n && sec(t_ns - n->stamp_ns) <= settings_.reference_timeout) {
    if (!flying_nominal_) {
      events_.warn("reference_stale_nominal",
                   format("reference stale: the newest is %.3f s old at t = %.3f s (> ~reference_timeout %.3f s): "
                          "flying reference/nominal (%.3f s old) instead, as without the admittance "
                          "(~nominal_fallback)", age, sec(t_ns), settings_.reference_timeout, sec(t_ns - n->stamp_ns)),
                   false);
      reference_stale_ = flying_nominal_ = true;
    }
    return n->value;
  }
  // Both stale: hold the last one flown, at its position, level, its yaw, at rest. The nominal was
  // flown last iff it outlived the reference by more than the timeout (it was fresh when the
  // reference went stale); kept stateless so every period picks the same point.
  if (n && sec(n->stamp_ns - r->stamp_ns) > settings_.reference_timeout) r = n;
  const bool was_flying_nominal = flying_nominal_;
  flying_nominal_ = false;
  const TrajectoryPoint point = levelHold(r->value.p_W, rollPitchYaw(r->value.R_W_B)(2));
  if (!reference_stale_ || was_flying_nominal) {
    reference_stale_ = true;
    events_.warn("reference_stale_hold",
                 format("reference stale: the newest is %.3f s old at t = %.3f s (> ~reference_timeout %.3f s): "
                        "holding (%.3f, %.3f, %.3f) m, level, yaw %.3f rad", age, sec(t_ns),
                        settings_.reference_timeout, point.p_W.x(), point.p_W.y(), point.p_W.z(),
                        rollPitchYaw(point.R_W_B)(2)),
                 false);
  }
  events_.warn("reference_stale", format("reference stale for %.3f s: holding", age));
  return point;
}

void ControllerParticipant::applyDisturbanceFeedback(int64_t stamp, const ControlState& x, double dt) {
  if (!settings_.disturbance_feedback) return;
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero(), torque_B = Eigen::Vector3d::Zero();
  const auto* e = estimates_.newestBefore(stamp);  // t_{k-1}: the newest stamped strictly before t_k
  const bool usable = mode_ == ControllerMode::kArmed || mode_ == ControllerMode::kLanding;
  if (e && sec(stamp - e->stamp_ns) <= settings_.estimate_timeout) {
    force_W = x.R_W_B * e->value.force_B;
    torque_B = e->value.torque_B;
    if (estimate_stale_) {
      estimate_stale_ = false;
      events_.info("estimate_fresh", format("wrench/estimate fresh again at t = %.3f s", sec(stamp)));
    }
  } else if (have_estimate_ && usable && !estimate_stale_) {
    estimate_stale_ = true;
    events_.warn("estimate_stale",
                 format("wrench/estimate stale at t = %.3f s (> ~estimate_timeout %.3f s): disturbance feedback zero",
                        sec(stamp), settings_.estimate_timeout),
                 false);
  }
  if (!usable) {
    // Not flying: nothing to cancel; the shaping restarts from the first estimate when armed.
    feedback_.reset();
    law_->setWrenchCompensation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    return;
  }
  if (!feedback_.update(force_W, torque_B, dt)) events_.warn("feedback_rejected", feedback_.rejectReason());
  law_->setWrenchCompensation(feedback_.force_W(), feedback_.torque_B());
}

void ControllerParticipant::step(int64_t stamp, const ControlState& x) {
  const double dt = have_step_ ? std::max(0.0, sec(stamp - step_stamp_)) : 0.0;
  have_step_ = true;
  step_stamp_ = stamp;
  trim_.update(dt);  // closes the interval the previous answer held
  if (step_hook_) step_hook_(stamp);  // live changes at this period boundary
  if (mode_ == ControllerMode::kBlindFailsafe) {
    // Odometry is back after the blind failsafe: land from here.
    law_->reset();
    enterDescent(ControllerMode::kFailsafe, stamp, x, "odometry back after the blind failsafe: descent");
  }
  if (!armedMode()) {  // disarmed or crashed: the rotors stay off
    answer_.setZero();
    return;
  }
  if (mode_ == ControllerMode::kGeofence && geofence_->dwellOver()) {
    law_->reset();  // the hold's integrators would pull the descent sideways
    enterDescent(ControllerMode::kLanding, stamp, x, "geofence: held for ~geofence/dwell, landing");
  }
  const bool descending = mode_ == ControllerMode::kLanding || mode_ == ControllerMode::kFailsafe;
  TrajectoryPoint point = descending ? descentReference(stamp)
                                     : mode_ == ControllerMode::kGeofence ? geofenceReference() : referenceFor(stamp, x);
  if (haptic_) haptic_->apply(stamp, mode_ == ControllerMode::kArmed, x, law_.get(), &point, &events_);
  applyDisturbanceFeedback(stamp, x, dt);
  // Integrators hold their values while descending (on the ground they would only wind up).
  law_->setIntegrationEnabled(mode_ == ControllerMode::kArmed);
  if (!law_->update(x, toControlReference(point), dt)) {
    events_.warn("law_rejected", "law rejected the input: " + law_->rejectReason() + "; last safe command kept");
    answer_ = last_safe_command_;
    return;
  }
  if (law_->rollPitchReferenceIgnored())
    events_.warn("roll_pitch_ignored", law_->name() + " is underactuated: the roll/pitch of the reference is ignored "
                                                      "(position and yaw tracked)");
  if (!allocator_->allocate(law_->wrench())) {
    events_.warn("allocator_refused",
                 "allocator refused the wrench: " + allocator_->rejectReason() + "; last safe command kept");
    answer_ = last_safe_command_;
    return;
  }
  saturated_ = allocator_->saturated();
  if (saturated_) {
    static const char* kAxes[6] = {"f_x", "f_y", "f_z", "tau_x", "tau_y", "tau_z"};
    std::string clipped;  // per clipped axis: achieved - demanded (N, N m) of the demand
    for (int i = 0; i < 6; ++i) {
      if (!allocator_->clipped()(i)) continue;
      clipped += format(" %s %+.3g of %.3g%s", kAxes[i], allocator_->axisError()(i),
                        allocator_->achievedWrench()(i) - allocator_->axisError()(i), i < 3 ? " N" : " N m");
    }
    events_.warn("rotor_limits", "rotor limits: demand clipped (achieved - demanded):" + clipped + "; " +
                                     allocator_->saturationSummary());
  }
  // Anti-windup: the law's integrators hold while the rotors cannot deliver its demand.
  law_->setAllocationSaturated(saturated_);
  // Hover thrust and trim torque for the blind failsafe: learnt from steady armed flight only.
  applied_torque_B_ = allocator_->achievedWrench().tail<3>();
  trim_.hold(law_->force_B().z(), applied_torque_B_, mode_ == ControllerMode::kArmed && !saturated_);
  last_safe_command_ = allocator_->omega();
  if (checkSafety(stamp, x, point, dt)) {  // crashed: rotors off from this very answer
    answer_.setZero();
    return;
  }
  if (descending && x.p_W.z() - point.p_W.z() > settings_.touchdown_lag) {
    // The ground holds the vehicle while the reference keeps descending: touchdown.
    setMode(ControllerMode::kDisarmed, "touchdown");
    law_->reset();
    last_safe_command_.setZero();
  }
  if (mode_ == ControllerMode::kDisarmed) answer_.setZero();
  else answer_ = last_safe_command_;
}

bool ControllerParticipant::checkSafety(int64_t stamp, const ControlState& x, const TrajectoryPoint& point,
                                        double dt) {
  monitor_->setState(x);
  monitor_->setReference(point.p_W, point.v_W);
  monitor_->setSaturated(allocator_->saturated());
  monitor_->update(dt);
  if (monitor_->tripped()) {
    events_.error("loss_of_control",
                  format("LOSS OF CONTROL (%s) at t = %.3f s: %s; position (%.2f, %.2f, %.2f) m, speed %.2f m/s: "
                         "rotors off, mode crashed (only `takeoff` re-arms)",
                         LossOfControlMonitor::reasonName(monitor_->reason()), sec(stamp),
                         monitor_->description().c_str(), x.p_W.x(), x.p_W.y(), x.p_W.z(), x.v_W.norm()));
    law_->reset();
    last_safe_command_.setZero();
    setMode(ControllerMode::kCrashed, std::string("loss of control: ") + monitor_->description());
    return true;
  }
  if (mode_ == ControllerMode::kArmed) {
    geofence_->setPosition(x.p_W);
    geofence_->update(dt);
    if (geofence_->breached()) {
      geofence_yaw_ = rollPitchYaw(x.R_W_B)(2);
      events_.error("geofence", format("GEOFENCE at t = %.3f s: %s: holding at (%.2f, %.2f, %.2f) m, landing after "
                                       "%.1f s (~geofence/dwell)", sec(stamp), geofence_->description().c_str(),
                                       geofence_->holdPosition_W().x(), geofence_->holdPosition_W().y(),
                                       geofence_->holdPosition_W().z(), settings_.geofence.dwell));
      setMode(ControllerMode::kGeofence, geofence_->description());
    }
  } else if (mode_ == ControllerMode::kGeofence) {
    geofence_->update(dt);  // the dwell runs (the land decision is taken at the next step)
  }
  return false;
}

AttitudeThrustCommand ControllerParticipant::attitudeThrust(const Eigen::VectorXd& omega) const {
  AttitudeThrustCommand a;
  if (!armedMode() || omega.isZero()) {
    a.R_W_B = law_->commandedAttitude();
    return a;
  }
  if (mode_ == ControllerMode::kBlindFailsafe) {
    a.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, blind_yaw_);
    a.thrust_B = Eigen::Vector3d(0.0, 0.0, blind_thrust_);
    return a;
  }
  a.R_W_B = law_->commandedAttitude();
  a.body_rate_B = law_->commandedBodyRate();
  a.thrust_B = law_->force_B();
  a.torque_B = law_->torque_B();
  return a;
}

}  // namespace lockstep
}  // namespace aerial_phri
