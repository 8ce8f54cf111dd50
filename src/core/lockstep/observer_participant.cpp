// ObserverParticipant: the wrench observer's lockstep answer (observer_participant.h), once for
// the wrench_observer node and the batch runner.
#include "aerial_phri/lockstep/observer_participant.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/lockstep/stamp.h"

namespace aerial_phri {
namespace lockstep {

namespace {

constexpr size_t kStreamDepth = 64;  // samples kept per stream (> stale_timeout / period)
// The service and topic the replies name (src/nodes/common/multirotor_controller_topics.h).
const char* const kTareForceService = "tare/force";
const char* const kBiasTopic = "wrench/bias";

std::string vecStr(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "[%.4f, %.4f, %.4f]", v.x(), v.y(), v.z());
  return b;
}

std::string atT(int64_t t) {
  char b[48];
  std::snprintf(b, sizeof b, " at t = %.3f s", 1e-9 * static_cast<double>(t));
  return b;
}

}  // namespace

// --- stream buffers ---------------------------------------------------------------------------------
void ObserverParticipant::Stream::insert(const Sample& s) {
  auto it = samples.end();
  while (it != samples.begin() && std::prev(it)->stamp > s.stamp) --it;
  if (it != samples.begin() && std::prev(it)->stamp == s.stamp) *std::prev(it) = s;  // resent
  else samples.insert(it, s);
  while (samples.size() > kStreamDepth) samples.pop_front();
}

const ObserverParticipant::Sample* ObserverParticipant::Stream::at(int64_t t) const {
  for (auto it = samples.rbegin(); it != samples.rend(); ++it)
    if (it->stamp == t) return &*it;
  return nullptr;
}

const ObserverParticipant::Sample* ObserverParticipant::Stream::newestValidBefore(int64_t t) const {
  for (auto it = samples.rbegin(); it != samples.rend(); ++it)
    if (it->stamp <= t && it->valid) return &*it;
  return nullptr;
}

// --- set-up -------------------------------------------------------------------------------------------
ObserverParticipant::ObserverParticipant(const VehicleParams& urdf_model, const ObserverSettings& settings)
    : settings_(settings) {
  std::string error = settings.validate();
  if (!error.empty()) throw std::runtime_error("observer: " + error);
  // The controller's model: the same URDF, scaled as the controller scales it.
  observer_ = WrenchObserver::create(
      scaledModel(urdf_model, settings.model_mass_scale, settings.model_inertia_scale), settings.params, &error);
  if (!observer_) throw std::runtime_error("observer: " + error);
  tuning_.reset(new LiveTuning<WrenchObserverParams>(
      "observer", settings.params,
      [](WrenchObserverParams& p, const std::string& key, int index) { return p.member(key, index); }));
}

// --- inputs ---------------------------------------------------------------------------------------------
void ObserverParticipant::rotorSpeeds(int64_t stamp, const Eigen::VectorXd& omega) {
  Sample s;
  s.stamp = stamp;
  const int n = observer_->estimator().model().n();
  // The message checks of ros_conv::checkRotorSpeeds, the text built only for a bad sample.
  s.valid = omega.size() == n && omega.allFinite() && (omega.array() >= 0.0).all();
  if (s.valid) {
    s.rotor_speeds = omega;
  } else {
    std::ostringstream why;
    if (omega.size() != n) {
      why << "angular_velocities has " << omega.size() << " entries, the vehicle has " << n << " rotors";
    } else {
      for (int i = 0; i < n && why.tellp() == 0; ++i) {
        if (!std::isfinite(omega(i))) why << "angular_velocities[" << i << "] is not finite";
        else if (omega(i) < 0.0)
          why << "angular_velocities[" << i << "] = " << omega(i) << " is negative (speeds are magnitudes, rad/s)";
      }
    }
    s.why = "motor_speed/measured." + why.str();
  }
  measured_.insert(s);
}

void ObserverParticipant::rotorSpeedsRejected(int64_t stamp, const std::string& why) {
  Sample s;
  s.stamp = stamp;
  s.why = why;
  measured_.insert(s);
}

void ObserverParticipant::imu(int64_t stamp, const Eigen::Vector3d& omega_B, const Eigen::Vector3d& f_B) {
  Sample s;
  s.stamp = stamp;
  s.valid = true;
  const char* axes = "xyz";
  for (int i = 0; i < 3 && s.valid; ++i) {
    if (!std::isfinite(omega_B(i))) {
      s.valid = false;
      s.why = std::string("imu.angular_velocity.") + axes[i] + " is not finite";
    }
  }
  for (int i = 0; i < 3 && s.valid; ++i) {
    if (!std::isfinite(f_B(i))) {
      s.valid = false;
      s.why = std::string("imu.linear_acceleration.") + axes[i] + " is not finite";
    }
  }
  s.omega_B = omega_B;
  s.specific_force_B = f_B;
  imu_.insert(s);
}

void ObserverParticipant::odometry(int64_t stamp, const ObserverMeasurement& m) {
  pending_ = true;
  pending_stamp_ = stamp;
  pending_why_.clear();
  pending_state_ = ObserverMeasurement();  // rotor speeds and specific force come from their streams
  pending_state_.p_W = m.p_W;
  pending_state_.R_W_B = m.R_W_B;
  pending_state_.v_B = m.v_B;
  pending_state_.omega_B = m.omega_B;
  pending_valid_ = true;
}

void ObserverParticipant::odometryRejected(int64_t stamp, const std::string& why) {
  pending_ = true;
  pending_stamp_ = stamp;
  pending_why_ = why;
  pending_state_ = ObserverMeasurement();
  pending_valid_ = false;
}

// --- lockstep answer ------------------------------------------------------------------------------------
const ObserverParticipant::Sample* ObserverParticipant::pick(const Stream& stream, int64_t t, bool force,
                                                             bool* wait, std::string* why) const {
  *wait = false;
  if (const Sample* s = stream.at(t)) {
    if (s->valid) return s;
    *why = s->why;
    return nullptr;
  }
  // Missing: wait if the stream covered the previous state (this one is presumably in flight).
  if (!force && (!have_answer_ || stream.covered(answered_stamp_))) {
    *wait = true;
    return nullptr;
  }
  const Sample* held = stream.newestValidBefore(t);
  if (held && durationSec(t - held->stamp) <= settings_.stale_timeout) return held;
  std::ostringstream os;
  os << stream.name << " stale: ";
  if (held) os << "newest sample " << durationSec(t - held->stamp) << " s old";
  else os << "no sample yet";
  os << " (> " << settings_.stale_timeout << " s)";
  *why = os.str();
  return nullptr;
}

void ObserverParticipant::applyTuning(int64_t t) {
  std::string note;
  if (!tuning_->takeDue(t, &note)) return;
  const std::string error = observer_->setGains(tuning_->current());
  if (error.empty()) events_.info("tuning", "live change applied" + atT(t) + ": " + note);
  else events_.error("tuning", "live change not applied" + atT(t) + ": " + error);
}

bool ObserverParticipant::resolve(bool force, Answer* out) {
  if (!pending_) return false;
  const int64_t t = pending_stamp_;
  const bool use_imu = settings_.usesImu();
  std::string why;
  const Sample* rotors = nullptr;
  const Sample* imu = nullptr;
  if (pending_valid_) {
    bool wait_r = false, wait_i = false;
    rotors = pick(measured_, t, force, &wait_r, &why);
    if (rotors && use_imu) imu = pick(imu_, t, force, &wait_i, &why);
    if (wait_r || wait_i) return false;
  } else {
    why = pending_why_;
  }
  pending_ = false;
  applyTuning(t);  // live changes due at this period boundary (docs/live_tuning.md)
  if (!pending_valid_ || !rotors || (use_imu && !imu)) {
    // One throttle per cause, so that one cause never hides another's first message.
    const char* key = !pending_valid_ ? "odometry" : why.find(" stale: ") != std::string::npos ? "stale" : "input";
    events_.warn(key, why + atT(t) + "; estimate zero");
    *out = finish(t, BodyWrench(), observer_->bias());  // no push known; the model error still is
    return true;
  }
  ObserverMeasurement m = pending_state_;
  m.rotor_speeds = rotors->rotor_speeds;
  if (imu) {
    m.omega_B = imu->omega_B;  // the gyro (the same rate as odometry's in the simulator)
    m.specific_force_B = imu->specific_force_B;
  }
  double dt = have_update_ ? durationSec(t - update_stamp_) : 0.0;
  if (have_update_ && dt > settings_.stale_timeout) {
    // Good input after a gap: restart the estimator (its increments would span the gap).
    std::ostringstream os;
    os << "input good again" << atT(t) << " after " << std::fixed << std::setprecision(3) << dt
       << " s; estimator restarts, residual and bias held";
    events_.info("restart", os.str());
    observer_->resetEstimator();
    dt = 0.0;
  }
  if (!observer_->update(m, dt)) {
    events_.warn("rejected", observer_->rejectReason() + atT(t) + "; estimate zero");
    *out = finish(t, BodyWrench(), observer_->bias());
    return true;
  }
  have_update_ = true;
  update_stamp_ = t;
  if (!observer_->tare().abortReason().empty())
    events_.warn("tare_abort", atT(t).substr(1) + ": " + observer_->tare().abortReason(), false);
  *out = finish(t, observer_->wrench(), observer_->raw());
  if (observer_->taredNow()) {
    out->tared = true;
    out->bias = observer_->bias();
    events_.info("tare", observer_->tare().lastOrigin() + " tare" + atT(t) + ": bias force_B " +
                             vecStr(out->bias.force_B) + " N, torque_B " + vecStr(out->bias.torque_B) + " N m");
  }
  return true;
}

ObserverParticipant::Answer ObserverParticipant::finish(int64_t t, const BodyWrench& w, const BodyWrench& untared) {
  Answer a;
  a.stamp_ns = t;
  a.estimate = w;
  a.untared = untared;
  answered_stamp_ = t;
  have_answer_ = true;
  return a;
}

ObserverParticipant::Answer ObserverParticipant::answer(int64_t t, const ObserverMeasurement& m) {
  Answer a;
  if (pending_) resolve(true, &a);
  rotorSpeeds(t, m.rotor_speeds);
  if (settings_.usesImu()) imu(t, m.omega_B, m.specific_force_B);
  odometry(t, m);
  if (!resolve(false, &a)) resolve(true, &a);  // every sample of t is in: never waits
  return a;
}

// --- services ----------------------------------------------------------------------------------------------
ObserverParticipant::TareReply ObserverParticipant::requestTare() {
  TareReply r;
  const std::string refused = observer_->requestTare();
  std::ostringstream os;
  if (!refused.empty()) {
    os << "tare refused at t = " << std::fixed << std::setprecision(3) << durationSec(update_stamp_)
       << " s: " << refused;
    if (refused.find(kTareForceService) == std::string::npos)
      os << " (" << kTareForceService << " tares unconditionally)";
    r.message = os.str();
    return r;
  }
  os << "averaging the raw estimate over the next " << settings_.params.tare.window
     << " s (sim time) while steady; the bias is removed then and published on " << kBiasTopic;
  r.success = true;
  r.message = os.str();
  return r;
}

ObserverParticipant::TareReply ObserverParticipant::forceTare() {
  observer_->forceTare();
  TareReply r;
  std::ostringstream os;
  os << "forced tare: averaging the raw estimate over the next " << settings_.params.tare.window
     << " s (sim time) whatever the motion; the bias is removed then and published on " << kBiasTopic;
  r.success = true;
  r.message = os.str();
  return r;
}

}  // namespace lockstep
}  // namespace aerial_phri
