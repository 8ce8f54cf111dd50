#include "wrench_observer.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/model/urdf_loader.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "aerial_phri/ros/conversions.h"
#include "common/log_throttle.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {

constexpr size_t kStreamDepth = 64;  // samples kept per stream (> stale_timeout / period)

std::string vecStr(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "[%.4f, %.4f, %.4f]", v.x(), v.y(), v.z());
  return b;
}

// Reads a list of 6 numbers; throws naming the full parameter.
void readVector6(const ros::NodeHandle& pnh, const std::string& key, Vector6d* out) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam(key, v)) return;  // keeps the default
  const std::string name = pnh.resolveName(key);
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() != 6)
    throw std::runtime_error("`" + name + "` must be a list of 6 numbers (fx fy fz tx ty tz)");
  for (int i = 0; i < 6; ++i) {
    if (v[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) (*out)(i) = static_cast<double>(v[i]);
    else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeInt) (*out)(i) = static_cast<int>(v[i]);
    else throw std::runtime_error("`" + name + "[" + std::to_string(i) + "]` must be a number");
  }
}

// Odometry -> the odometry part of a measurement (twist in the body frame); false names the field.
bool fromOdometry(const nav_msgs::Odometry& m, ObserverMeasurement* x, std::string* why) {
  return ros_conv::fromOdometryMsg(m, &x->p_W, &x->R_W_B, &x->v_B, &x->omega_B, why);
}

}  // namespace

// --- stream buffers -------------------------------------------------------------------------
void WrenchObserverNode::Stream::insert(const Sample& s) {
  auto it = samples.end();
  while (it != samples.begin() && std::prev(it)->stamp > s.stamp) --it;
  if (it != samples.begin() && std::prev(it)->stamp == s.stamp) *std::prev(it) = s;  // resent
  else samples.insert(it, s);
  while (samples.size() > kStreamDepth) samples.pop_front();
}

const WrenchObserverNode::Sample* WrenchObserverNode::Stream::at(const ros::Time& t) const {
  for (auto it = samples.rbegin(); it != samples.rend(); ++it)
    if (it->stamp == t) return &*it;
  return nullptr;
}

const WrenchObserverNode::Sample* WrenchObserverNode::Stream::newestValidBefore(const ros::Time& t) const {
  for (auto it = samples.rbegin(); it != samples.rend(); ++it)
    if (it->stamp <= t && it->valid) return &*it;
  return nullptr;
}

// --- set-up -----------------------------------------------------------------------------------
WrenchObserverNode::WrenchObserverNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  if (!pnh.getParam("mode", params_.mode))
    throw std::runtime_error("`" + pnh.resolveName("mode") + "` is not set (momentum | acceleration)");
  double mass_scale = 1.0, inertia_scale = 1.0;
  pnh.param("model_mass_scale", mass_scale, mass_scale);
  pnh.param("model_inertia_scale", inertia_scale, inertia_scale);
  for (const auto& s : {std::make_pair("model_mass_scale", mass_scale),
                        std::make_pair("model_inertia_scale", inertia_scale)}) {
    if (!std::isfinite(s.second) || s.second <= 0.0 || s.second > 10.0)
      throw std::runtime_error("`" + pnh.resolveName(s.first) + "` must be in (0, 10], got " +
                               std::to_string(s.second));
  }
  readVector6(pnh, "momentum/gain", &params_.momentum_gain);
  readVector6(pnh, "acceleration/cutoff_hz", &params_.acceleration_cutoff_hz);
  TareParams& t = params_.tare;
  pnh.param("tare/automatic", t.automatic, t.automatic);
  pnh.param("tare/min_altitude", t.min_altitude, t.min_altitude);
  pnh.param("tare/max_speed", t.max_speed, t.max_speed);
  pnh.param("tare/max_rate", t.max_rate, t.max_rate);
  pnh.param("tare/min_thrust_share", t.min_thrust_share, t.min_thrust_share);
  pnh.param("tare/max_change_force", t.max_change_force, t.max_change_force);
  pnh.param("tare/max_change_torque", t.max_change_torque, t.max_change_torque);
  pnh.param("tare/max_push_force", t.max_push_force, t.max_push_force);
  pnh.param("tare/max_push_torque", t.max_push_torque, t.max_push_torque);
  pnh.param("tare/hold_time", t.hold_time, t.hold_time);
  pnh.param("tare/window", t.window, t.window);
  pnh.param<std::string>("tare/force_frame", t.force_frame, t.force_frame);
  pnh.param<std::string>("tare/residual_frame", t.residual_frame, t.residual_frame);
  pnh.param("stale_timeout", stale_timeout_, stale_timeout_);
  if (!std::isfinite(stale_timeout_) || stale_timeout_ <= 0.0 || stale_timeout_ > 10.0)
    throw std::runtime_error("`" + pnh.resolveName("stale_timeout") + "` must be in (0, 10] s, got " +
                             std::to_string(stale_timeout_));
  std::string error = params_.validate();
  if (!error.empty()) throw std::runtime_error("in `" + pnh.getNamespace() + "/`: " + error);

  // The controller's model: the same URDF, scaled as the controller scales it.
  const VehicleParams urdf_model = ros_conv::loadVehicleModelParam(nh, pnh);
  observer_ = WrenchObserver::create(scaledModel(urdf_model, mass_scale, inertia_scale), params_, &error);
  if (!observer_) throw std::runtime_error(error);
  use_imu_ = params_.mode == "acceleration";

  std::string ns = nh.getNamespace();
  while (!ns.empty() && ns.front() == '/') ns.erase(0, 1);
  frame_ = ns.empty() ? "base_link" : ns + "/base_link";

  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  estimate_pub_ = LockstepPublisher<geometry_msgs::WrenchStamped>(nh, topics::kWrenchEstimate, 1000);
  untared_pub_ = LockstepPublisher<geometry_msgs::WrenchStamped>(nh, topics::kWrenchEstimateUntared, 1000);
  bias_pub_ = nh.advertise<geometry_msgs::WrenchStamped>(topics::kWrenchBias, 1, true);
  // Deep queues: an observer that is not a declared participant must not drop states.
  measured_sub_ = LockstepSubscriber::subscribe(
      nh, topics::kMotorMeasured, 100, &WrenchObserverNode::onMeasured, this, hints);
  if (use_imu_) imu_sub_ = LockstepSubscriber::subscribe(
      nh, topics::kImu, 100, &WrenchObserverNode::onImu, this, hints);
  odometry_sub_ = LockstepSubscriber::subscribe(
      nh, topics::kOdometry, 100, &WrenchObserverNode::onOdometry, this, hints);
  tuning_.reset(new LiveTuning<WrenchObserverParams>(
      "observer", params_,
      [](WrenchObserverParams& p, const std::string& key, int index) { return p.member(key, index); }));
  tuning_server_.reset(new LiveParamServer<WrenchObserverConfig, WrenchObserverParams>(
      pnh, tuning_.get(), &tuning_mutex_, "wrench_observer (" + frame_ + ")"));
  tare_srv_ = nh.advertiseService(topics::kTare, &WrenchObserverNode::onTare, this);
  tare_force_srv_ = nh.advertiseService(topics::kTareForce, &WrenchObserverNode::onTareForce, this);
  ROS_INFO("wrench_observer: %s mode, model mass %.4f kg (x%.2f), inertia x%.2f, %s; tare %s after "
           "%.2f s steady hover over %.2f s, force bias held in %s, residual filtered in %s",
           params_.mode.c_str(), observer_->estimator().model().mass, mass_scale, inertia_scale,
           use_imu_ ? "odometry + imu + motor_speed/measured" : "odometry + motor_speed/measured",
           t.automatic ? "automatic" : "on request only", t.hold_time, t.window, t.force_frame.c_str(),
           t.residualFrame().c_str());
}

// --- inputs ------------------------------------------------------------------------------------
void WrenchObserverNode::onImu(const sensor_msgs::ImuConstPtr& msg) {
  Sample s;
  s.stamp = msg->header.stamp;
  const auto& w = msg->angular_velocity;
  const auto& f = msg->linear_acceleration;
  const std::pair<const char*, double> fields[] = {
      {"angular_velocity.x", w.x}, {"angular_velocity.y", w.y}, {"angular_velocity.z", w.z},
      {"linear_acceleration.x", f.x}, {"linear_acceleration.y", f.y}, {"linear_acceleration.z", f.z}};
  s.valid = true;
  for (const auto& fl : fields) {
    if (!std::isfinite(fl.second)) {
      s.valid = false;
      s.why = std::string("imu.") + fl.first + " is not finite";
      break;
    }
  }
  s.omega_B = ros_conv::toEigen(w);
  s.specific_force_B = ros_conv::toEigen(f);
  imu_.insert(s);
  if (pending_ && s.stamp == pending_stamp_) resolve(false);
}

void WrenchObserverNode::onMeasured(const aerial_phri::RotorSpeedsConstPtr& msg) {
  Sample s;
  s.stamp = msg->header.stamp;
  const std::string why = ros_conv::checkRotorSpeeds(*msg, observer_->estimator().model().n());
  s.valid = why.empty();
  if (s.valid) s.rotor_speeds = ros_conv::fromRotorSpeedsMsg(*msg);
  else s.why = "motor_speed/measured." + why;
  measured_.insert(s);
  if (pending_ && s.stamp == pending_stamp_) resolve(false);
}

void WrenchObserverNode::onOdometry(const nav_msgs::OdometryConstPtr& msg) {
  const ros::Time stamp = msg->header.stamp;
  if (have_answer_ && stamp == answered_stamp_) {  // republished state: the same answer again
    untared_pub_.publish(answered_untared_);
    estimate_pub_.publish(answered_);
    return;
  }
  if (have_answer_ && stamp < answered_stamp_) return;  // older than what was answered
  if (pending_ && stamp == pending_stamp_) {  // republished while waiting: answer with what there is
    resolve(true);
    return;
  }
  if (pending_) resolve(true);  // a newer state: the older one is answered first, as well as it can
  pending_ = true;
  pending_stamp_ = stamp;
  pending_why_.clear();
  pending_state_ = ObserverMeasurement();
  pending_valid_ = fromOdometry(*msg, &pending_state_, &pending_why_);
  resolve(false);
}

// --- lockstep answer ---------------------------------------------------------------------------
const WrenchObserverNode::Sample* WrenchObserverNode::pick(const Stream& stream, const ros::Time& t,
                                                          bool force, bool* wait,
                                                          std::string* why) const {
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
  if (held && (t - held->stamp).toSec() <= stale_timeout_) return held;
  std::ostringstream os;
  os << stream.name << " stale: ";
  if (held) os << "newest sample " << (t - held->stamp).toSec() << " s old";
  else os << "no sample yet";
  os << " (> " << stale_timeout_ << " s)";
  *why = os.str();
  return nullptr;
}

WrenchObserverNode::Resolve WrenchObserverNode::resolve(bool force) {
  const ros::Time t = pending_stamp_;
  std::string why;
  const Sample* rotors = nullptr;
  const Sample* imu = nullptr;
  if (pending_valid_) {
    bool wait_r = false, wait_i = false;
    rotors = pick(measured_, t, force, &wait_r, &why);
    if (rotors && use_imu_) imu = pick(imu_, t, force, &wait_i, &why);
    if (wait_r || wait_i) return Resolve::kWait;
  } else {
    why = pending_why_;
  }
  pending_ = false;
  {  // live changes due at this period boundary (docs/live_tuning.md)
    std::lock_guard<std::mutex> lock(tuning_mutex_);
    std::string note;
    if (tuning_->takeDue(static_cast<int64_t>(t.toNSec()), &note)) {
      const std::string error = observer_->setGains(tuning_->current());
      if (error.empty())
        ROS_INFO("wrench_observer (%s): live change applied at t = %.3f s: %s", frame_.c_str(), t.toSec(),
                 note.c_str());
      else
        ROS_ERROR("wrench_observer (%s): live change not applied at t = %.3f s: %s", frame_.c_str(),
                  t.toSec(), error.c_str());
    }
  }
  const bool usable = pending_valid_ && rotors && (!use_imu_ || imu);
  if (!usable) {
    // One throttle per cause, so that one cause never hides another's first message.
    if (!pending_valid_)
      AERIAL_PHRI_WARN_THROTTLE(1.0, "wrench_observer (%s): %s at t = %.3f s; estimate zero",
                                frame_.c_str(), why.c_str(), t.toSec());
    else if (why.find(" stale: ") != std::string::npos)
      AERIAL_PHRI_WARN_THROTTLE(1.0, "wrench_observer (%s): %s at t = %.3f s; estimate zero",
                                frame_.c_str(), why.c_str(), t.toSec());
    else
      AERIAL_PHRI_WARN_THROTTLE(1.0, "wrench_observer (%s): %s at t = %.3f s; estimate zero",
                                frame_.c_str(), why.c_str(), t.toSec());
    answer(t, BodyWrench(), observer_->bias());  // no push known; the model error still is
    return Resolve::kAnswered;
  }
  ObserverMeasurement m = pending_state_;
  m.rotor_speeds = rotors->rotor_speeds;
  if (imu) {
    m.omega_B = imu->omega_B;  // the gyro (the same rate as odometry's in the simulator)
    m.specific_force_B = imu->specific_force_B;
  }
  double dt = have_update_ ? (t - update_stamp_).toSec() : 0.0;
  if (have_update_ && dt > stale_timeout_) {
    // Good input after a gap: restart the estimator (its increments would span the gap).
    ROS_INFO("wrench_observer (%s): input good again at t = %.3f s after %.3f s; estimator restarts, "
             "residual and bias held", frame_.c_str(), t.toSec(), dt);
    observer_->resetEstimator();
    dt = 0.0;
  }
  if (!observer_->update(m, dt)) {
    AERIAL_PHRI_WARN_THROTTLE(1.0, "wrench_observer (%s): %s at t = %.3f s; estimate zero",
                              frame_.c_str(), observer_->rejectReason().c_str(), t.toSec());
    answer(t, BodyWrench(), observer_->bias());
    return Resolve::kAnswered;
  }
  have_update_ = true;
  update_stamp_ = t;
  if (!observer_->tare().abortReason().empty())
    ROS_WARN("wrench_observer (%s): at t = %.3f s: %s", frame_.c_str(), t.toSec(),
             observer_->tare().abortReason().c_str());
  if (observer_->taredNow()) {
    ROS_INFO("wrench_observer (%s): %s tare at t = %.3f s: bias force_B %s N, torque_B %s N m",
             frame_.c_str(), observer_->tare().lastOrigin().c_str(), t.toSec(),
             vecStr(observer_->bias().force_B).c_str(), vecStr(observer_->bias().torque_B).c_str());
    // Latched, once per tare (not per state: it is constant in world / body).
    geometry_msgs::WrenchStampedPtr b(new geometry_msgs::WrenchStamped);
    b->header.stamp = t;
    b->header.frame_id = frame_;
    b->wrench = ros_conv::toWrenchMsg(observer_->bias());
    bias_pub_.publish(b);
  }
  answer(t, observer_->wrench(), observer_->raw());
  return Resolve::kAnswered;
}

void WrenchObserverNode::answer(const ros::Time& t, const BodyWrench& w, const BodyWrench& untared) {
  auto stamped = [&](const BodyWrench& x) {
    geometry_msgs::WrenchStampedPtr m(new geometry_msgs::WrenchStamped);
    m->header.stamp = t;
    m->header.frame_id = frame_;
    m->wrench = ros_conv::toWrenchMsg(x);
    return m;
  };
  // The untared one first: whoever reads it has it when the answer completes the barrier.
  answered_untared_ = stamped(untared);
  untared_pub_.publish(answered_untared_);
  answered_ = stamped(w);
  estimate_pub_.publish(answered_);
  answered_stamp_ = t;
  have_answer_ = true;
}

bool WrenchObserverNode::onTare(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  const std::string refused = observer_->requestTare();
  std::ostringstream os;
  if (!refused.empty()) {
    os << "tare refused at t = " << std::fixed << std::setprecision(3) << update_stamp_.toSec()
       << " s: " << refused;
    if (refused.find(topics::kTareForce) == std::string::npos)
      os << " (" << topics::kTareForce << " tares unconditionally)";
    res.success = false;
    res.message = os.str();
    ROS_WARN("wrench_observer (%s): %s", frame_.c_str(), res.message.c_str());
    return true;
  }
  os << "averaging the raw estimate over the next " << params_.tare.window
     << " s (sim time) while steady; the bias is removed then and published on " << topics::kWrenchBias;
  res.success = true;
  res.message = os.str();
  ROS_INFO("wrench_observer (%s): tare requested: %s", frame_.c_str(), res.message.c_str());
  return true;
}

bool WrenchObserverNode::onTareForce(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  observer_->forceTare();
  std::ostringstream os;
  os << "forced tare: averaging the raw estimate over the next " << params_.tare.window
     << " s (sim time) whatever the motion; the bias is removed then and published on "
     << topics::kWrenchBias;
  res.success = true;
  res.message = os.str();
  ROS_WARN("wrench_observer (%s): %s", frame_.c_str(), res.message.c_str());
  return true;
}

}  // namespace aerial_phri
