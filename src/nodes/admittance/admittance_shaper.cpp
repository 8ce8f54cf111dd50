#include "admittance_shaper.h"

#include "aerial_phri/model/controllability.h"
#include "aerial_phri/ros/conversions.h"
#include "aerial_phri/ros/reference_conversions.h"
#include "aerial_phri/ros/ros_param_source.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "common/log_throttle.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {
int64_t ns(const ros::Time& t) { return static_cast<int64_t>(t.toNSec()); }
}  // namespace

AdmittanceShaper::AdmittanceShaper(ros::NodeHandle nh, ros::NodeHandle pnh) : ns_(nh.getNamespace()) {
  lockstep::AdmittanceSettings settings = lockstep::readAdmittanceSettings(RosParamSource(pnh));
  // Fully actuated iff rank [F; H] = 6 (the URDF, as the controller): else x, y, z and yaw only.
  settings.params.shape_roll_pitch = analyzeControllability(ros_conv::loadVehicleModelParam(nh, pnh)).fully_actuated;
  participant_.reset(new lockstep::AdmittanceParticipant(settings));
  log_.setPrefix("admittance " + ns_);
  log_.setPeriod("no_controller_state", 5.0);

  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  reference_pub_ = LockstepPublisher<trajectory_msgs::MultiDOFJointTrajectory>(nh, topics::kReference, 10);
  nominal_sub_ = LockstepSubscriber::subscribe(nh, topics::kReferenceNominal, 20, &AdmittanceShaper::onNominal,
                                               this, hints);
  estimate_sub_ = LockstepSubscriber::subscribe(nh, topics::kWrenchEstimate, 20, &AdmittanceShaper::onEstimate,
                                                this, hints);
  odometry_sub_ = LockstepSubscriber::subscribe(nh, topics::kOdometry, 10, &AdmittanceShaper::onOdometry, this,
                                                hints);
  if (settings.engagement.wait_for_tare)
    bias_sub_ = nh.subscribe(topics::kWrenchBias, 2, &AdmittanceShaper::onBias, this, hints);
  state_sub_ = nh.subscribe(topics::kControllerState, 10, &AdmittanceShaper::onControllerState, this, hints);
  compliant_srv_ = pnh.advertiseService("compliant", &AdmittanceShaper::onCompliant, this);
  tuning_server_.reset(new LiveParamServer<AdmittanceConfig, AdmittanceLiveSettings>(
      pnh, &participant_->liveTuning(), &mutex_, "admittance " + ns_));
  wait_timer_ = nh.createWallTimer(ros::WallDuration(settings.estimate_wait), &AdmittanceShaper::onWaitTimeout,
                                   this, true, false);
  ROS_INFO("admittance %s: %s", ns_.c_str(), settings.describe().c_str());
  if (!settings.params.shape_roll_pitch)
    ROS_WARN("admittance %s: the vehicle is underactuated (rank [F; H] < 6): roll and pitch torques are ignored, "
             "only x, y, z and yaw are shaped", ns_.c_str());
}

bool AdmittanceShaper::onCompliant(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Through the live settings (applied at the next period boundary, as a dynamic_reconfigure
  // `compliant` change), so the two ways of switching never disagree.
  participant_->liveTuning().request({}, {{"compliant", static_cast<bool>(req.data)}}, 0);
  tuning_server_->publishUpdate();
  res.success = true;
  res.message = req.data ? "compliant" : "stiff (the displacement decays to the nominal reference)";
  ROS_INFO("admittance %s: %s", ns_.c_str(), res.message.c_str());
  return true;
}

// --- inputs: message -> core ----------------------------------------------------------------------------
void AdmittanceShaper::onNominal(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  TrajectoryPoint point;
  std::string error;
  if (fromReferenceMsg(*msg, &point, &error)) participant_->nominal(ns(msg->header.stamp), point);
  else participant_->nominalRejected(error);
  log_.drain(participant_->events());
  if (pending_) tryAnswer(false);
}

void AdmittanceShaper::onEstimate(const geometry_msgs::WrenchStampedConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  BodyWrench w;
  w.force_B = ros_conv::toEigen(msg->wrench.force);
  w.torque_B = ros_conv::toEigen(msg->wrench.torque);
  participant_->estimate(ns(msg->header.stamp), w, msg->header.frame_id);
  log_.drain(participant_->events());
  if (pending_) tryAnswer(false);
}

void AdmittanceShaper::onBias(const geometry_msgs::WrenchStampedConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  participant_->bias(ns(msg->header.stamp));
  log_.drain(participant_->events());
}

void AdmittanceShaper::onControllerState(const aerial_phri::ControllerStatusConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  ControllerMode mode = ControllerMode::kOther;
  if (controllerModeFromName(msg->mode, &mode)) participant_->controllerMode(ns(msg->header.stamp), mode);
  else participant_->controllerModeUnknown(ns(msg->header.stamp), msg->mode);
  log_.drain(participant_->events());
}

void AdmittanceShaper::onOdometry(const nav_msgs::OdometryConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time stamp = msg->header.stamp;
  if (participant_->hasAnswer() && ns(stamp) == participant_->answeredStamp()) {  // republished: same answer
    reference_pub_.publish(answered_msg_);
    return;
  }
  if (participant_->hasAnswer() && ns(stamp) < participant_->answeredStamp()) return;
  if (pending_ && stamp == pending_stamp_) {  // the simulator republished t_k: stop waiting
    tryAnswer(true);
    return;
  }
  const Eigen::Quaterniond q = ros_conv::toEigen(msg->pose.pose.orientation);
  // An unusable attitude or position (NaN): the participant keeps the last one, with a warning.
  pending_R_W_B_ = q.coeffs().allFinite() && std::abs(q.norm() - 1.0) < 1e-2
                       ? q.normalized().toRotationMatrix()
                       : Eigen::Matrix3d::Constant(std::nan(""));
  pending_p_W_ = ros_conv::toEigen(msg->pose.pose.position);
  pending_ = true;
  pending_stamp_ = stamp;
  tryAnswer(false);
}

// --- the answer: core -> message ------------------------------------------------------------------------
void AdmittanceShaper::onWaitTimeout(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!pending_) return;
  AERIAL_PHRI_WARN_THROTTLE(1.0, "admittance %s: no wrench/estimate or reference/nominal for t = %.3f s within "
                            "%.2f s (wall): answering t = %.3f s without it (a missing estimate is zero)",
                            ns_.c_str(), 1e-9 * participant_->answeredStamp(), participant_->settings().estimate_wait,
                            pending_stamp_.toSec());
  tryAnswer(true);
}

void AdmittanceShaper::tryAnswer(bool force) {
  if (!pending_) return;
  if (!force && participant_->inputsMissing()) {
    if (!waiting_) {  // a one-shot timer keeps `started` after it fired: stop, then start
      waiting_ = true;
      wait_timer_.stop();
      wait_timer_.start();
    }
    return;
  }
  waiting_ = false;
  wait_timer_.stop();
  answered_msg_ = toReferenceMsg(participant_->answer(ns(pending_stamp_), pending_p_W_, pending_R_W_B_),
                                 pending_stamp_, "world");
  pending_ = false;
  log_.drain(participant_->events());
  reference_pub_.publish(answered_msg_);
}

}  // namespace aerial_phri
