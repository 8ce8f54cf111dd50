#include "wrench_observer.h"

#include "aerial_phri/ros/conversions.h"
#include "aerial_phri/ros/ros_param_source.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {
int64_t ns(const ros::Time& t) { return static_cast<int64_t>(t.toNSec()); }
}  // namespace

WrenchObserverNode::WrenchObserverNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  const lockstep::ObserverSettings settings = lockstep::readObserverSettings(RosParamSource(pnh));
  participant_.reset(new lockstep::ObserverParticipant(ros_conv::loadVehicleModelParam(nh, pnh), settings));
  std::string vehicle_ns = nh.getNamespace();
  while (!vehicle_ns.empty() && vehicle_ns.front() == '/') vehicle_ns.erase(0, 1);
  frame_ = vehicle_ns.empty() ? "base_link" : vehicle_ns + "/base_link";
  log_.setPrefix("wrench_observer (" + frame_ + ")");

  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  estimate_pub_ = LockstepPublisher<geometry_msgs::WrenchStamped>(nh, topics::kWrenchEstimate, 1000);
  untared_pub_ = LockstepPublisher<geometry_msgs::WrenchStamped>(nh, topics::kWrenchEstimateUntared, 1000);
  bias_pub_ = nh.advertise<geometry_msgs::WrenchStamped>(topics::kWrenchBias, 1, true);
  // Deep queues: an observer that is not a declared participant must not drop states.
  measured_sub_ = LockstepSubscriber::subscribe(nh, topics::kMotorMeasured, 100, &WrenchObserverNode::onMeasured,
                                                this, hints);
  if (settings.usesImu())
    imu_sub_ = LockstepSubscriber::subscribe(nh, topics::kImu, 100, &WrenchObserverNode::onImu, this, hints);
  odometry_sub_ = LockstepSubscriber::subscribe(nh, topics::kOdometry, 100, &WrenchObserverNode::onOdometry, this,
                                                hints);
  tuning_server_.reset(new LiveParamServer<WrenchObserverConfig, WrenchObserverParams>(
      pnh, &participant_->liveTuning(), &mutex_, "wrench_observer (" + frame_ + ")"));
  tare_srv_ = nh.advertiseService(topics::kTare, &WrenchObserverNode::onTare, this);
  tare_force_srv_ = nh.advertiseService(topics::kTareForce, &WrenchObserverNode::onTareForce, this);
  const TareParams& t = settings.params.tare;
  ROS_INFO("wrench_observer: %s mode, model mass %.4f kg (x%.2f), inertia x%.2f, %s; tare %s after "
           "%.2f s steady hover over %.2f s, force bias held in %s, residual filtered in %s",
           settings.params.mode.c_str(), participant_->observer().estimator().model().mass,
           settings.model_mass_scale, settings.model_inertia_scale,
           settings.usesImu() ? "odometry + imu + motor_speed/measured" : "odometry + motor_speed/measured",
           t.automatic ? "automatic" : "on request only", t.hold_time, t.window, t.force_frame.c_str(),
           t.residualFrame().c_str());
}

// --- inputs: message -> core ---------------------------------------------------------------------------
void WrenchObserverNode::onImu(const sensor_msgs::ImuConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  participant_->imu(ns(msg->header.stamp), ros_conv::toEigen(msg->angular_velocity),
                    ros_conv::toEigen(msg->linear_acceleration));
  inputArrived(msg->header.stamp);
}

void WrenchObserverNode::onMeasured(const aerial_phri::RotorSpeedsConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string why = ros_conv::checkRotorSpeeds(*msg, participant_->observer().estimator().model().n());
  if (why.empty()) participant_->rotorSpeeds(ns(msg->header.stamp), ros_conv::fromRotorSpeedsMsg(*msg));
  else participant_->rotorSpeedsRejected(ns(msg->header.stamp), "motor_speed/measured." + why);
  inputArrived(msg->header.stamp);
}

void WrenchObserverNode::inputArrived(const ros::Time& stamp) {
  if (participant_->pending() && ns(stamp) == participant_->pendingStamp()) resolve(false);
}

void WrenchObserverNode::onOdometry(const nav_msgs::OdometryConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int64_t stamp = ns(msg->header.stamp);
  if (participant_->hasAnswer() && stamp == participant_->answeredStamp()) {  // republished: the same answer
    untared_pub_.publish(answered_untared_);
    estimate_pub_.publish(answered_);
    return;
  }
  if (participant_->hasAnswer() && stamp < participant_->answeredStamp()) return;  // older than answered
  if (participant_->pending() && stamp == participant_->pendingStamp()) {  // republished while waiting
    resolve(true);
    return;
  }
  if (participant_->pending()) resolve(true);  // a newer state: the older one first, as well as it can
  ObserverMeasurement m;
  std::string why;
  if (ros_conv::fromOdometryMsg(*msg, &m.p_W, &m.R_W_B, &m.v_B, &m.omega_B, &why)) participant_->odometry(stamp, m);
  else participant_->odometryRejected(stamp, why);
  resolve(false);
}

// --- the answer: core -> messages --------------------------------------------------------------------------
void WrenchObserverNode::resolve(bool force) {
  Answer a;
  const bool answered = participant_->resolve(force, &a);
  log_.drain(participant_->events());
  if (!answered) return;
  auto stamped = [&](const BodyWrench& x) {
    geometry_msgs::WrenchStampedPtr m(new geometry_msgs::WrenchStamped);
    m->header.stamp.fromNSec(static_cast<uint64_t>(a.stamp_ns));
    m->header.frame_id = frame_;
    m->wrench = ros_conv::toWrenchMsg(x);
    return m;
  };
  if (a.tared) bias_pub_.publish(stamped(a.bias));  // latched, once per tare
  // The untared one first: whoever reads it has it when the answer completes the barrier.
  answered_untared_ = stamped(a.untared);
  untared_pub_.publish(answered_untared_);
  answered_ = stamped(a.estimate);
  estimate_pub_.publish(answered_);
}

bool WrenchObserverNode::onTare(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const lockstep::ObserverParticipant::TareReply r = participant_->requestTare();
  res.success = r.success;
  res.message = r.message;
  if (r.success) ROS_INFO("wrench_observer (%s): tare requested: %s", frame_.c_str(), r.message.c_str());
  else ROS_WARN("wrench_observer (%s): %s", frame_.c_str(), r.message.c_str());
  return true;
}

bool WrenchObserverNode::onTareForce(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const lockstep::ObserverParticipant::TareReply r = participant_->forceTare();
  res.success = r.success;
  res.message = r.message;
  ROS_WARN("wrench_observer (%s): %s", frame_.c_str(), r.message.c_str());
  return true;
}

}  // namespace aerial_phri
