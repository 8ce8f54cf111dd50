#include "trajectory_player.h"

#include <cmath>
#include <stdexcept>

#include <std_srvs/Trigger.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include "aerial_phri/model/wrench_envelope.h"
#include "aerial_phri/ros/reference_conversions.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "aerial_phri/trajectory/envelope_stretcher.h"
#include "common/log_throttle.h"
#include "common/multirotor_controller_clock.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

TrajectoryPlayer::TrajectoryPlayer(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
  std::string path;
  if (!pnh.getParam("timeline", path) || path.empty())
    throw std::runtime_error("parameter `" + pnh.resolveName("timeline") +
                             "` (path of a timeline YAML file) is required");
  try {
    timeline_ = loadTimelineFile(path);
  } catch (const TimelineError& e) {
    throw std::runtime_error("parameter `" + pnh.resolveName("timeline") + "`: " + e.what());
  }
  pnh.param<std::string>("frame_id", frame_id_, "world");
  pnh.param<std::string>("state_source", state_source_, "");
  pnh.param("future_stamp_tolerance", future_stamp_tolerance_, future_stamp_tolerance_);
  pnh.param("clock_wait", clock_wait_, clock_wait_);
  pnh.param("future_clock_wait", future_clock_wait_, future_clock_wait_);
  pnh.param("max_state_step", max_state_step_, max_state_step_);
  pnh.param("time_jump_tolerance", time_jump_tolerance_, time_jump_tolerance_);
  auto range = [&pnh](const char* name, double v, double lo, double hi, bool open_lo) {
    if (std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi) return;
    throw std::runtime_error("parameter `" + pnh.resolveName(name) + "` must be in " +
                             (open_lo ? "(" : "[") + std::to_string(lo) + ", " +
                             std::to_string(hi) + "], got " + std::to_string(v));
  };
  range("future_stamp_tolerance", future_stamp_tolerance_, 0.0, 1.0, false);
  range("clock_wait", clock_wait_, 0.0, 5.0, false);
  range("future_clock_wait", future_clock_wait_, 0.0, 1.0, false);
  range("max_state_step", max_state_step_, 0.0, 1.0, true);
  range("time_jump_tolerance", time_jump_tolerance_, 0.0, 100.0, true);
  if (!state_source_.empty() && state_source_[0] != '/') state_source_ = "/" + state_source_;
  fitToEnvelope(nh_, pnh);
  reference_pub_ = LockstepPublisher<trajectory_msgs::MultiDOFJointTrajectory>(nh_, topics::kReferenceNominal, 10);
  takeoff_client_ = nh_.serviceClient<std_srvs::Trigger>(topics::kTakeoff);
  land_client_ = nh_.serviceClient<std_srvs::Trigger>(topics::kLand);
  // Not "tcpNoDelay" by accident: each lockstep period waits on this answer.
  odometry_sub_ = LockstepSubscriber::subscribe(
      nh_, topics::kOdometry, 10, &TrajectoryPlayer::onOdometry, this, ros::TransportHints().tcpNoDelay());
  if (state_source_.empty())
    ROS_INFO("trajectory: `%s` is empty: odometry from any publisher is answered",
             pnh.resolveName("state_source").c_str());
  ROS_INFO("trajectory: playing `%s` (%s, %.1f s, %zu events)", timeline_.name.c_str(),
           path.c_str(), timeline_.end_time, timeline_.events.size());
}

void TrajectoryPlayer::fitToEnvelope(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  EnvelopeStretchParams params;
  pnh.param("envelope_share", params.share, params.share);
  pnh.param("envelope_stretch", params.stretch, params.stretch);
  pnh.param("envelope_max_stretch", params.max_stretch, params.max_stretch);
  const std::string invalid = params.validate();
  if (!invalid.empty())  // "`envelope_share` must be ..." -> the full parameter name
    throw std::runtime_error("parameter `" + pnh.resolveName(invalid.substr(1, invalid.find('`', 1) - 1)) +
                             "`" + invalid.substr(invalid.find('`', 1) + 1));
  std::string urdf, found;
  pnh.getParam("urdf", urdf);
  if (urdf.empty() && !nh.searchParam("robot_description", found)) {
    ROS_INFO("trajectory: no `%s` and no robot_description: the timeline is not checked against "
             "the rotor envelope", pnh.resolveName("urdf").c_str());
    pnh.setParam("envelope/checked", false);
    return;
  }
  const VehicleParams vehicle = ros_conv::loadVehicleModelParam(nh, pnh);
  const WrenchEnvelope envelope(vehicle);
  if (!envelope.fullyActuated()) {
    ROS_INFO("trajectory: `%s` is not fully actuated (its law tilts to move and does not follow "
             "the reference attitude): the timeline is not checked against the rotor envelope",
             vehicle.name.c_str());
    pnh.setParam("envelope/checked", false);
    return;
  }
  std::vector<SegmentStretch> report;
  try {
    timeline_ = EnvelopeStretcher(envelope, params).fit(timeline_, &report);
  } catch (const TimelineError& e) {
    throw std::runtime_error("parameter `" + pnh.resolveName("timeline") + "`: " + e.what());
  }
  std::vector<std::string> lines;
  int stretched = 0, over = 0;
  for (const SegmentStretch& s : report) {
    const std::string line = s.describe(params.share);
    if (s.stretched) {
      ++stretched;
      lines.push_back(line);
      ROS_WARN("trajectory: envelope stretch: %s", line.c_str());
    } else if (s.peak > params.share) {
      ++over;
      lines.push_back(line);
      // A timeline that keeps its timing on purpose says so in its file: no warning for that.
      if (params.stretch)
        ROS_INFO("trajectory: envelope exceeded, kept (the timeline's envelope_stretch is "
                 "false): %s", line.c_str());
      else
        ROS_WARN("trajectory: envelope exceeded, not stretched (`%s` is false): %s",
                 pnh.resolveName("envelope_stretch").c_str(), line.c_str());
    } else {
      ROS_DEBUG("trajectory: envelope: %s", line.c_str());
    }
  }
  pnh.setParam("envelope/stretches", lines);
  pnh.setParam("envelope/checked", true);
  ROS_INFO("trajectory: %zu segments checked against `%s`'s rotor envelope (share %.2f): %d "
           "stretched, %d over the share; end_time %.3f s", report.size(), vehicle.name.c_str(),
           params.share, stretched, over, timeline_.end_time);
}

void TrajectoryPlayer::callTrigger(ros::ServiceClient& client, const char* what) {
  // Blocking on purpose: the state is answered only after the controller has taken the request,
  // so it takes effect at the next state whatever the message timing.
  if (!client.waitForExistence(ros::Duration(5.0))) {
    ROS_ERROR("trajectory: service `%s` not available; `%s` skipped",
              client.getService().c_str(), what);
    return;
  }
  std_srvs::Trigger srv;
  if (!client.call(srv) || !srv.response.success)
    ROS_WARN("trajectory: `%s` refused: %s", client.getService().c_str(),
             srv.response.message.c_str());
  else
    ROS_INFO("trajectory: %s at t = %.3f s", what, last_t_);
}

void TrajectoryPlayer::onOdometry(const ros::MessageEvent<nav_msgs::Odometry const>& event) {
  const nav_msgs::Odometry& msg = *event.getMessage();
  const ros::Time stamp = msg.header.stamp;
  if (!state_source_.empty() && event.getPublisherName() != state_source_) {
    ++foreign_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "trajectory: foreign state: odometry from %s ignored "
                              "(~state_source is %s; %lu so far)", event.getPublisherName().c_str(),
                              state_source_.c_str(), static_cast<unsigned long>(foreign_));
    return;
  }
  const auto& p = msg.pose.pose.position;
  const auto& q = msg.pose.pose.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(q.w) ||
      !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
    ++invalid_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "trajectory: odometry.pose.pose is not finite: state ignored "
                              "(%lu so far)", static_cast<unsigned long>(invalid_));
    return;
  }
  if (answered_ && stamp == last_stamp_) {
    // A repeated t_k (the simulator republished after a timeout) is answered again, identically.
    reference_pub_.publish(toReferenceMsg(generator_->sample(last_t_), stamp, frame_id_));
    return;
  }
  if (!clockReaches(stamp, future_stamp_tolerance_,
                    clockWaitFor(stamp, answered_, last_stamp_, max_state_step_, clock_wait_,
                                 future_clock_wait_))) {
    ++future_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "trajectory: future state: odometry stamped %.6f s is ahead of "
                              "the clock (%.6f s): ignored (%lu so far)", stamp.toSec(),
                              ros::Time::now().toSec(), static_cast<unsigned long>(future_));
    return;
  }
  if (answered_ && stamp < last_stamp_) {
    if ((last_stamp_ - stamp).toSec() <= time_jump_tolerance_ ||
        !clockWentBack(last_stamp_, time_jump_tolerance_, future_clock_wait_))
      return;  // an old state: already answered
    ++restarts_;
    ROS_WARN("trajectory: time jumped back from %.3f s to %.3f s (more than "
             "~time_jump_tolerance %.3f s; a restarted simulator or bag): timeline restarted",
             last_stamp_.toSec(), stamp.toSec(), time_jump_tolerance_);
    generator_.reset();
    answered_ = false;
    last_t_ = -1.0;
  }
  if (!generator_) {
    if (timeline_.start_from_odometry) timeline_.start_position_W = Eigen::Vector3d(p.x, p.y, p.z);
    generator_.reset(new TrajectoryGenerator(timeline_));
    t0_ = stamp;
  }
  const double t = (stamp - t0_).toSec();
  answered_ = true;
  for (TimelineAction a : generator_->actionsBetween(last_t_, t)) {
    last_t_ = t;
    if (a == TimelineAction::kTakeoff) callTrigger(takeoff_client_, "takeoff");
    if (a == TimelineAction::kLand) callTrigger(land_client_, "land");
  }
  last_t_ = t;
  last_stamp_ = stamp;
  reference_pub_.publish(toReferenceMsg(generator_->sample(t), stamp, frame_id_));
}

}  // namespace aerial_phri
