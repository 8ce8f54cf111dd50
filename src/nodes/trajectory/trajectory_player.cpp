#include "trajectory_player.h"

#include <stdexcept>

#include <std_srvs/Trigger.h>

#include "aerial_phri/ros/reference_conversions.h"
#include "aerial_phri/ros/ros_param_source.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "common/log_throttle.h"
#include "common/multirotor_controller_clock.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {
ros::Time rosTime(int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(ns));
  return t;
}
}  // namespace

TrajectoryPlayer::TrajectoryPlayer(ros::NodeHandle nh, ros::NodeHandle pnh)
    : settings_(lockstep::readTrajectorySettings(RosParamSource(pnh))) {
  if (settings_.timeline.empty())
    throw std::runtime_error("parameter `" + pnh.resolveName("timeline") +
                             "` (path of a timeline YAML file) is required");
  Timeline timeline;
  try {
    timeline = fitToEnvelope(loadTimelineFile(settings_.timeline), nh, pnh);
  } catch (const TimelineError& e) {
    throw std::runtime_error("parameter `" + pnh.resolveName("timeline") + "`: " + e.what());
  }
  player_.reset(new lockstep::TrajectoryParticipant(timeline, settings_.time_jump_tolerance));
  reference_pub_ = LockstepPublisher<trajectory_msgs::MultiDOFJointTrajectory>(nh, topics::kReferenceNominal, 10);
  takeoff_client_ = nh.serviceClient<std_srvs::Trigger>(topics::kTakeoff);
  land_client_ = nh.serviceClient<std_srvs::Trigger>(topics::kLand);
  // Not "tcpNoDelay" by accident: each lockstep period waits on this answer.
  odometry_sub_ = LockstepSubscriber::subscribe(
      nh, topics::kOdometry, 10, &TrajectoryPlayer::onOdometry, this, ros::TransportHints().tcpNoDelay());
  if (settings_.state_source.empty())
    ROS_INFO("trajectory: `%s` is empty: odometry from any publisher is answered",
             pnh.resolveName("state_source").c_str());
  ROS_INFO("trajectory: playing `%s` (%s, %.1f s, %zu events)", timeline.name.c_str(), settings_.timeline.c_str(),
           timeline.end_time, timeline.events.size());
}

Timeline TrajectoryPlayer::fitToEnvelope(const Timeline& timeline, ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  std::string found;
  std::unique_ptr<VehicleParams> vehicle;
  if (!settings_.urdf.empty() || nh.searchParam("robot_description", found))
    vehicle.reset(new VehicleParams(ros_conv::loadVehicleModelParam(nh, pnh)));
  else
    ROS_INFO("trajectory: no `%s` and no robot_description", pnh.resolveName("urdf").c_str());
  lockstep::ParticipantEvents events;
  lockstep::EnvelopeFitReport report;
  const Timeline fitted =
      lockstep::fitTimelineToEnvelope(timeline, vehicle.get(), settings_.envelope, &events, &report);
  log_.drain(events);
  if (report.checked) pnh.setParam("envelope/stretches", report.lines);
  pnh.setParam("envelope/checked", report.checked);
  return fitted;
}

void TrajectoryPlayer::callTrigger(ros::ServiceClient& client, const char* what, double t) {
  // Blocking on purpose: the state is answered only after the controller has taken the request,
  // so it takes effect at the next state whatever the message timing.
  if (!client.waitForExistence(ros::Duration(5.0))) {
    ROS_ERROR("trajectory: service `%s` not available; `%s` skipped", client.getService().c_str(), what);
    return;
  }
  std_srvs::Trigger srv;
  if (!client.call(srv) || !srv.response.success)
    ROS_WARN("trajectory: `%s` refused: %s", client.getService().c_str(), srv.response.message.c_str());
  else
    ROS_INFO("trajectory: %s at t = %.3f s", what, t);
}

void TrajectoryPlayer::onOdometry(const ros::MessageEvent<nav_msgs::Odometry const>& event) {
  const nav_msgs::Odometry& msg = *event.getMessage();
  const ros::Time stamp = msg.header.stamp;
  if (!settings_.state_source.empty() && event.getPublisherName() != settings_.state_source) {
    ++foreign_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "trajectory: foreign state: odometry from %s ignored "
                              "(~state_source is %s; %lu so far)", event.getPublisherName().c_str(),
                              settings_.state_source.c_str(), static_cast<unsigned long>(foreign_));
    return;
  }
  const auto& p = msg.pose.pose.position;
  const auto& q = msg.pose.pose.orientation;
  const lockstep::TrajectorySettings& s = settings_;
  lockstep::TrajectoryHostChecks host;
  host.clock_reaches = [&](int64_t t_ns) {
    const ros::Time t = rosTime(t_ns);
    return clockReaches(t, s.future_stamp_tolerance,
                        clockWaitFor(t, player_->started(), rosTime(player_->lastStampNs()), s.max_state_step,
                                     s.clock_wait, s.future_clock_wait));
  };
  host.clock_went_back = [&](int64_t last_ns) {
    return clockWentBack(rosTime(last_ns), s.time_jump_tolerance, s.future_clock_wait);
  };
  lockstep::TrajectoryAnswer answer;
  const bool answered = player_->answer(static_cast<int64_t>(stamp.toNSec()), Eigen::Vector3d(p.x, p.y, p.z),
                                        Eigen::Quaterniond(q.w, q.x, q.y, q.z), &answer, host);
  log_.drain(player_->events());
  if (!answered) return;
  for (TimelineAction a : answer.actions) {
    if (a == TimelineAction::kTakeoff) callTrigger(takeoff_client_, "takeoff", answer.t);
    if (a == TimelineAction::kLand) callTrigger(land_client_, "land", answer.t);
  }
  reference_pub_.publish(toReferenceMsg(answer.reference, stamp, s.frame_id));
}

}  // namespace aerial_phri
