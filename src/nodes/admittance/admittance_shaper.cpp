#include "admittance_shaper.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <vector>

#include "aerial_phri/model/controllability.h"
#include "aerial_phri/lockstep/input_limits.h"
#include "aerial_phri/model/model_error.h"
#include "aerial_phri/model/urdf_loader.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "aerial_phri/ros/reference_conversions.h"
#include "common/log_throttle.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {

constexpr size_t kDepth = lockstep::kAdmittanceInputDepth;  // periods of nominal / estimate kept
// A nominal reference beyond these is absurd (a broken source), m and m/s.
constexpr double kMaxPosition = lockstep::kNominalMaxPosition, kMaxSpeed = lockstep::kNominalMaxSpeed;

// One parameter as a list of numbers; throws naming the full parameter.
std::vector<double> numbers(const ros::NodeHandle& pnh, const std::string& key) {
  XmlRpc::XmlRpcValue v;
  pnh.getParam(key, v);
  auto number = [&](XmlRpc::XmlRpcValue& x) -> double {
    if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(x);
    if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(x);
    throw std::runtime_error("parameter `" + pnh.resolveName(key) + "` must be numbers");
  };
  std::vector<double> out;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < v.size(); ++i) out.push_back(number(v[i]));
  } else {
    out.push_back(number(v));
  }
  return out;
}

}  // namespace

AdmittanceShaper::AdmittanceShaper(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
  ns_ = nh.getNamespace();
  // --- admittance parameters: config/<vehicle>_admittance.yaml ------------------------------
  AdmittanceParams params;
  std::map<std::string, std::vector<double>> values;
  for (const char* key : {"mass", "stiffness", "damping", "damping_ratio", "force_deadband",
                          "torque_deadband", "max_displacement", "max_velocity", "max_force",
                          "max_torque"})
    if (pnh.hasParam(key)) values[key] = numbers(pnh, key);
  std::string error = params.fromMap(values);
  if (error.empty()) error = params.validate();
  if (!error.empty()) throw std::runtime_error(error + " (parameters under " + pnh.getNamespace() + ")");

  pnh.param("compliant", compliant_, true);
  pnh.param("estimate_timeout", estimate_timeout_, 0.05);
  pnh.param("estimate_wait", estimate_wait_, 0.25);
  pnh.param("lockstep", lockstep_, true);
  // --- engagement: armed, airborne, tared (admittance_engagement.h) --------------------------
  AdmittanceEngagementParams engage;
  pnh.param("engage_after", engage.engage_after, engage.engage_after);
  pnh.param("wait_for_tare", engage.wait_for_tare, engage.wait_for_tare);
  pnh.param("require_controller_state", engage.require_controller_state, engage.require_controller_state);
  pnh.param("airborne_height", engage.airborne_height, engage.airborne_height);
  if (pnh.hasParam("ground_height")) engage.ground_height = numbers(pnh, "ground_height").at(0);
  error = engage.validate();
  if (!error.empty()) throw std::runtime_error(error + " (parameters under " + pnh.getNamespace() + ")");
  engagement_.reset(new AdmittanceEngagement(engage));
  if (!std::isfinite(estimate_timeout_) || estimate_timeout_ <= 0.0 || estimate_timeout_ > 1.0)
    throw std::runtime_error("`" + pnh.resolveName("estimate_timeout") + "` must be in (0, 1] s");
  if (!std::isfinite(estimate_wait_) || estimate_wait_ <= 0.0 || estimate_wait_ > 5.0)
    throw std::runtime_error("`" + pnh.resolveName("estimate_wait") + "` must be in (0, 5] s");

  // --- vehicle: fully actuated iff rank [F; H] = 6 (the URDF, as the controller) ------------
  const VehicleParams vehicle = ros_conv::loadVehicleModelParam(nh, pnh);
  fully_actuated_ = analyzeControllability(vehicle).fully_actuated;
  params.shape_roll_pitch = fully_actuated_;
  admittance_.reset(new Admittance(params));
  admittance_->setCompliant(false);  // until engage_after

  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  reference_pub_ = LockstepPublisher<trajectory_msgs::MultiDOFJointTrajectory>(nh_, topics::kReference, 10);
  nominal_sub_ = LockstepSubscriber::subscribe(
      nh_, topics::kReferenceNominal, 20, &AdmittanceShaper::onNominal, this, hints);
  estimate_sub_ = LockstepSubscriber::subscribe(
      nh_, topics::kWrenchEstimate, 20, &AdmittanceShaper::onEstimate, this, hints);
  odometry_sub_ = LockstepSubscriber::subscribe(
      nh_, topics::kOdometry, 10, &AdmittanceShaper::onOdometry, this, hints);
  if (engage.wait_for_tare)
    bias_sub_ = nh_.subscribe(topics::kWrenchBias, 2, &AdmittanceShaper::onBias, this, hints);
  state_sub_ = nh_.subscribe(topics::kControllerState, 10, &AdmittanceShaper::onControllerState, this, hints);
  compliant_srv_ = pnh.advertiseService("compliant", &AdmittanceShaper::onCompliant, this);
  AdmittanceLiveSettings live;
  live.params = admittance_->params();
  live.compliant = compliant_;
  tuning_.reset(new LiveTuning<AdmittanceLiveSettings>(
      "admittance", live,
      [](AdmittanceLiveSettings& s, const std::string& key, int index) { return s.params.member(key, index); },
      [](AdmittanceLiveSettings& s, const std::string& name) { return name == "compliant" ? &s.compliant : nullptr; }));
  tuning_server_.reset(new LiveParamServer<AdmittanceConfig, AdmittanceLiveSettings>(
      pnh, tuning_.get(), &mutex_, "admittance " + ns_));
  wait_timer_ = nh_.createWallTimer(ros::WallDuration(estimate_wait_), &AdmittanceShaper::onWaitTimeout,
                                    this, true, false);
  const auto z = params.dampingRatio();
  char ground[64] = "learnt while disarmed";
  if (!std::isnan(engage.ground_height)) std::snprintf(ground, sizeof(ground), "%.3f m", engage.ground_height);
  ROS_INFO("admittance %s: %s, K = [%.3g %.3g %.3g | %.3g %.3g %.3g], zeta = [%.2f %.2f %.2f | "
           "%.2f %.2f %.2f], start %s; engages while %s, airborne (%.3g m above the ground "
           "reference, %s)%s, from t0 + %.1f s", ns_.c_str(),
           fully_actuated_ ? "fully actuated (6 axes)" : "underactuated (x, y, z, yaw)",
           params.stiffness(0), params.stiffness(1), params.stiffness(2), params.stiffness(3),
           params.stiffness(4), params.stiffness(5), z(0), z(1), z(2), z(3), z(4), z(5),
           compliant_ ? "compliant" : "stiff",
           engage.require_controller_state ? "the controller is armed (controller/state)"
                                           : "the controller is armed (or none publishes controller/state)",
           engage.airborne_height, ground,
           engage.wait_for_tare ? ", after the observer's tare (wrench/bias)" : "", engage.engage_after);
  if (!fully_actuated_)
    ROS_WARN("admittance %s: the vehicle is underactuated (rank [F; H] < 6): roll and pitch "
             "torques are ignored, only x, y, z and yaw are shaped", ns_.c_str());
}

void AdmittanceShaper::applyTuning(const ros::Time& stamp) {
  std::string note;
  if (!tuning_->takeDue(static_cast<int64_t>(stamp.toNSec()), &note)) return;
  const AdmittanceLiveSettings& s = tuning_->current();
  const std::string error = admittance_->setParams(s.params);
  if (!error.empty()) {  // validated on request: cannot happen, but never apply half
    ROS_ERROR("admittance %s: live change not applied at t = %.3f s: %s", ns_.c_str(), stamp.toSec(), error.c_str());
    return;
  }
  compliant_ = s.compliant;
  ROS_INFO("admittance %s: live change applied at t = %.3f s: %s", ns_.c_str(), stamp.toSec(), note.c_str());
}

bool AdmittanceShaper::onCompliant(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Through the live settings (applied at the next period boundary, as a dynamic_reconfigure
  // `compliant` change), so the two ways of switching never disagree.
  tuning_->request({}, {{"compliant", static_cast<bool>(req.data)}}, 0);
  tuning_server_->publishUpdate();
  res.success = true;
  res.message = req.data ? "compliant" : "stiff (the displacement decays to the nominal reference)";
  ROS_INFO("admittance %s: %s", ns_.c_str(), res.message.c_str());
  return true;
}

const AdmittanceShaper::Nominal* AdmittanceShaper::nominalAt(const ros::Time& stamp) const {
  for (auto it = nominals_.rbegin(); it != nominals_.rend(); ++it)
    if (it->stamp == stamp) return &*it;
  return nullptr;
}

const AdmittanceShaper::Nominal* AdmittanceShaper::nominalBefore(const ros::Time& stamp) const {
  for (auto it = nominals_.rbegin(); it != nominals_.rend(); ++it)
    if (it->stamp <= stamp) return &*it;
  return nullptr;
}

const AdmittanceShaper::Estimate* AdmittanceShaper::estimateAt(const ros::Time& stamp) const {
  for (auto it = estimates_.rbegin(); it != estimates_.rend(); ++it)
    if (it->stamp == stamp) return &*it;
  return nullptr;
}

const AdmittanceShaper::Estimate* AdmittanceShaper::estimateBefore(const ros::Time& stamp) const {
  for (auto it = estimates_.rbegin(); it != estimates_.rend(); ++it)
    if (it->stamp <= stamp) return &*it;
  return nullptr;
}

void AdmittanceShaper::onNominal(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  Nominal n;
  std::string error;
  if (!fromReferenceMsg(*msg, &n.point, &error)) {
    AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: reference/nominal rejected: %s; keeping the last one",
                              ns_.c_str(), error.c_str());
    return;
  }
  if (n.point.p_W.norm() > kMaxPosition || n.point.v_W.norm() > kMaxSpeed) {
    AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: reference/nominal rejected: |p_W| %.3g m or |v_W| "
                              "%.3g m/s is absurd; keeping the last one", ns_.c_str(),
                              n.point.p_W.norm(), n.point.v_W.norm());
    return;
  }
  n.stamp = msg->header.stamp;
  if (!nominals_.empty() && n.stamp < nominals_.back().stamp) return;  // out of order
  if (!nominals_.empty() && n.stamp == nominals_.back().stamp) nominals_.pop_back();
  nominals_.push_back(n);
  while (nominals_.size() > kDepth) nominals_.pop_front();
  if (pending_) tryAnswer(false);
}

void AdmittanceShaper::onEstimate(const geometry_msgs::WrenchStampedConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  Estimate e;
  e.stamp = msg->header.stamp;
  const auto& f = msg->wrench.force;
  const auto& t = msg->wrench.torque;
  e.force_B = Eigen::Vector3d(f.x, f.y, f.z);
  e.torque_B = Eigen::Vector3d(t.x, t.y, t.z);
  const std::string& frame = msg->header.frame_id;
  const std::string suffix = "base_link";
  e.valid = true;
  const char* names[6] = {"force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"};
  const double values[6] = {f.x, f.y, f.z, t.x, t.y, t.z};
  for (int i = 0; i < 6 && e.valid; ++i) {
    if (!std::isfinite(values[i])) {
      AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: wrench/estimate.wrench.%s is not finite; "
                                "counted as zero (the nominal reference is flown)", ns_.c_str(), names[i]);
      e.valid = false;
    }
  }
  if (e.valid && !frame.empty() &&
      (frame.size() < suffix.size() || frame.compare(frame.size() - suffix.size(), suffix.size(), suffix) != 0)) {
    AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: wrench/estimate.header.frame_id `%s` is not the "
                              "body frame (<ns>/base_link); counted as zero", ns_.c_str(), frame.c_str());
    e.valid = false;
  }
  // |force| > admittance/max_force is checked where the estimate is used (tryAnswer): the limit
  // is live, and a change applies at a period boundary, not at an estimate's arrival.
  if (!e.valid) {
    e.force_B.setZero();
    e.torque_B.setZero();
  }
  if (!estimates_.empty() && e.stamp < estimates_.back().stamp) return;  // out of order
  if (!estimates_.empty() && e.stamp == estimates_.back().stamp) estimates_.pop_back();
  estimates_.push_back(e);
  while (estimates_.size() > kDepth) estimates_.pop_front();
  // The observer answers in step again (e.g. after a restart): wait for it from now on.
  if (have_answer_ && e.stamp >= answered_stamp_) estimate_in_step_ = true;
  if (pending_) tryAnswer(false);
}

void AdmittanceShaper::onBias(const geometry_msgs::WrenchStampedConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (have_bias_) return;
  have_bias_ = true;
  bias_stamp_ = msg->header.stamp;
  ROS_INFO("admittance %s: the observer tared at t = %.3f s", ns_.c_str(), bias_stamp_.toSec());
}

void AdmittanceShaper::onControllerState(const aerial_phri::ControllerStatusConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  Status st{msg->header.stamp, ControllerMode::kOther};
  if (!controllerModeFromName(msg->mode, &st.mode))
    AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: controller/state.mode `%s` is not a known mode "
                              "(disarmed, armed, landing, failsafe, blind_failsafe, crashed, "
                              "geofence): taken as not flying `reference` (not engaged)",
                              ns_.c_str(), msg->mode.c_str());
  if (!statuses_.empty() && st.stamp < statuses_.back().stamp) {
    ROS_WARN("admittance %s: controller/state stamped %.3f s after one stamped %.3f s (a restarted "
             "clock or controller): the older states are forgotten", ns_.c_str(), st.stamp.toSec(),
             statuses_.back().stamp.toSec());
    statuses_.clear();
  }
  if (!statuses_.empty() && st.stamp == statuses_.back().stamp) statuses_.pop_back();  // the newest wins
  statuses_.push_back(st);
  while (statuses_.size() > kDepth) statuses_.pop_front();
}

ControllerMode AdmittanceShaper::controllerModeBefore(const ros::Time& stamp) const {
  for (auto it = statuses_.rbegin(); it != statuses_.rend(); ++it)
    if (it->stamp < stamp) return it->mode;
  return ControllerMode::kNone;
}

void AdmittanceShaper::engage(const ros::Time& stamp, const ros::Time& prev) {
  AdmittanceEngagement& e = *engagement_;
  e.setControllerMode(controllerModeBefore(stamp));
  e.setTared(have_bias_ && prev >= bias_stamp_);
  const double since_first = (stamp - first_stamp_).toSec();
  e.setState(since_first, pending_p_W_.z());
  e.setWrenchActive(admittance_->wrenchAboveDeadband());
  e.update();
  if (e.changed() || e.reasonChanged() || e.resetStarted()) {
    const Eigen::Vector3d d = admittance_->displacement_W();
    if (e.engaged())
      ROS_INFO("admittance %s: engaged at t = %.3f s (%s; controller armed, %.3f m above the "
               "ground reference)", ns_.c_str(), stamp.toSec(), compliant_ ? "compliant" : "stiff",
               e.heightAboveGround());
    else if (e.action() == AdmittanceEngagement::Action::kReset)
      ROS_INFO("admittance %s: not engaged at t = %.3f s (%s): reset to the nominal reference "
               "(displacement was [%.3f %.3f %.3f] m)", ns_.c_str(), stamp.toSec(), e.reason().c_str(),
               d.x(), d.y(), d.z());
    else
      ROS_INFO("admittance %s: not engaged at t = %.3f s (%s): the displacement [%.3f %.3f %.3f] m "
               "decays to the nominal reference", ns_.c_str(), stamp.toSec(), e.reason().c_str(),
               d.x(), d.y(), d.z());
  }
  if (e.params().require_controller_state && statuses_.empty() && since_first > 2.0)
    AERIAL_PHRI_WARN_THROTTLE(5.0, "admittance %s: no controller/state (aerial_phri/ControllerStatus) "
                              "for %.1f s of sim time and ~require_controller_state is true: not "
                              "engaged, flying reference/nominal (start the controller, or set "
                              "~require_controller_state false to run without one)", ns_.c_str(),
                              since_first);
  e.apply(compliant_, admittance_.get());
}

void AdmittanceShaper::onWaitTimeout(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!pending_) return;
  AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: no wrench/estimate or reference/nominal for t = "
                            "%.3f s within %.2f s (wall): answering t = %.3f s without it "
                            "(a missing estimate is zero)", ns_.c_str(), answered_stamp_.toSec(),
                            estimate_wait_, pending_stamp_.toSec());
  tryAnswer(true);
}

void AdmittanceShaper::onOdometry(const nav_msgs::OdometryConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time stamp = msg->header.stamp;
  if (have_answer_ && stamp == answered_stamp_) {  // republished state: the same answer again
    reference_pub_.publish(answered_msg_);
    return;
  }
  if (have_answer_ && stamp < answered_stamp_) return;
  if (pending_ && stamp == pending_stamp_) {  // the simulator republished t_k: stop waiting
    tryAnswer(true);
    return;
  }
  const auto& q = msg->pose.pose.orientation;
  const auto& p = msg->pose.pose.position;
  const Eigen::Quaterniond quat(q.w, q.x, q.y, q.z);
  if (quat.coeffs().allFinite() && std::abs(quat.norm() - 1.0) < 1e-2) {
    pending_R_W_B_ = quat.normalized().toRotationMatrix();
  } else {
    AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: odometry.pose.pose.orientation unusable; using "
                              "the last attitude", ns_.c_str());
    pending_R_W_B_ = R_prev_W_B_;
  }
  if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
    pending_p_W_ = Eigen::Vector3d(p.x, p.y, p.z);
  pending_ = true;
  pending_stamp_ = stamp;
  tryAnswer(false);
}

void AdmittanceShaper::tryAnswer(bool force) {
  if (!pending_) return;
  const ros::Time stamp = pending_stamp_;
  if (!have_answer_) {
    // The first state: no input stamped before it. Hold the current pose (the controller has
    // no reference before t_0 either); the displacement starts at zero.
    TrajectoryPoint hold;
    hold.p_W = pending_p_W_;
    hold.R_W_B = pending_R_W_B_;
    have_first_ = true;
    first_stamp_ = stamp;
    estimate_in_step_ = false;
    answer(stamp, toReferenceMsg(hold, stamp, "world"));
    return;
  }
  const ros::Time prev = answered_stamp_;
  const Nominal* nominal = nominalAt(prev);
  const Estimate* estimate = estimateAt(prev);
  const bool wait_nominal = !nominal;
  const bool wait_estimate = !estimate && estimate_in_step_;
  if (!force && lockstep_ && (wait_nominal || wait_estimate)) {
    if (!waiting_) {  // a one-shot timer keeps `started` after it fired: stop, then start
      waiting_ = true;
      wait_timer_.stop();
      wait_timer_.start();
    }
    return;
  }
  waiting_ = false;
  wait_timer_.stop();
  applyTuning(stamp);  // live changes due at this period boundary (docs/live_tuning.md)
  // Keep the last good one (real time: the newest stamped before t_k).
  if (!nominal) nominal = nominalBefore(lockstep_ ? prev : stamp - ros::Duration(0, 1));
  if (!estimate) {
    if (lockstep_) estimate_in_step_ = false;  // the observer is late, dropped or dead: do not wait for it
    estimate = estimateBefore(lockstep_ ? prev : stamp - ros::Duration(0, 1));
    if (estimate && (prev - estimate->stamp).toSec() > estimate_timeout_) estimate = nullptr;
  } else {
    estimate_in_step_ = true;
  }

  if (nominal) admittance_->setNominal(nominal->point);
  const auto& p = admittance_->params();
  if (estimate && estimate->valid && (estimate->force_B.norm() > p.max_force || estimate->torque_B.norm() > p.max_torque)) {
    AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: wrench/estimate |force| %.3g N or |torque| %.3g N m "
                              "beyond admittance/max_force %.3g N, max_torque %.3g N m; counted as zero",
                              ns_.c_str(), estimate->force_B.norm(), estimate->torque_B.norm(), p.max_force,
                              p.max_torque);
    estimate = nullptr;
  }
  if (estimate && estimate->valid)
    admittance_->setWrench(estimate->force_B, estimate->torque_B, R_prev_W_B_);
  else
    admittance_->clearWrench();
  // Engaged only while armed, airborne and tared (and switched compliant), from a quiet
  // estimate on; otherwise back to the nominal reference (admittance_engagement.h).
  engage(stamp, prev);
  const double dt = (stamp - prev).toSec();
  if (!admittance_->update(dt)) {
    AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: %s; wrench counted as zero", ns_.c_str(),
                              admittance_->rejectReason().c_str());
    admittance_->clearWrench();
    if (!admittance_->update(dt)) {  // the nominal itself is unusable: the last answer again
      AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: %s; last reference kept", ns_.c_str(),
                                admittance_->rejectReason().c_str());
      auto msg = answered_msg_;
      msg.header.stamp = stamp;
      answer(stamp, msg);
      return;
    }
  }
  if (admittance_->rollPitchTorqueIgnored())
    ROS_WARN_ONCE("admittance %s: roll/pitch torque on an underactuated vehicle ignored (only x, "
                  "y, z and yaw are shaped)", ns_.c_str());
  if (!nominal) {  // no nominal reference ever: hold the pose of the first state
    auto msg = answered_msg_;
    msg.header.stamp = stamp;
    answer(stamp, msg);
    return;
  }
  answer(stamp, toReferenceMsg(admittance_->shaped(), stamp, "world"));
}

void AdmittanceShaper::answer(const ros::Time& stamp, const trajectory_msgs::MultiDOFJointTrajectory& msg) {
  reference_pub_.publish(msg);
  have_answer_ = true;
  answered_stamp_ = stamp;
  answered_msg_ = msg;
  R_prev_W_B_ = pending_R_W_B_;
  pending_ = false;
}

}  // namespace aerial_phri
