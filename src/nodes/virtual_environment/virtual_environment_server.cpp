#include "virtual_environment_server.h"

#include "aerial_phri/ros/conversions.h"
#include "aerial_phri/ros/ros_param_source.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

VirtualEnvironmentServer::VirtualEnvironmentServer(ros::NodeHandle nh, ros::NodeHandle pnh) {
  const lockstep::VirtualEnvironmentSettings s = lockstep::readVirtualEnvironmentSettings(RosParamSource(pnh));
  server_.reset(new lockstep::VirtualEnvironmentParticipant(s));
  log_.reset(new ParticipantEventLog(s.warn_throttle_period));
  msg_.header.frame_id = s.world_frame;
  wrench_pub_ = LockstepPublisher<geometry_msgs::WrenchStamped>(nh, topics::kHapticWrenchDesired, 10);
  odometry_sub_ = LockstepSubscriber::subscribe(
      nh, topics::kOdometry, 10, &VirtualEnvironmentServer::onOdometry, this, ros::TransportHints().tcpNoDelay());
  const VirtualEnvironmentParams& p = s.environment;
  ROS_INFO("virtual_environment: %zu wall(s), spring %s, viscous %.2f N s/m; handle point (%.3f, %.3f, "
           "%.3f) m body; publishing %s", p.walls.size(), p.spring_enabled ? "on" : "off", p.viscous_damping,
           s.handle_point_B.x(), s.handle_point_B.y(), s.handle_point_B.z(), wrench_pub_.getTopic().c_str());
}

void VirtualEnvironmentServer::onOdometry(const nav_msgs::OdometryConstPtr& msg) {
  const int64_t stamp = static_cast<int64_t>(msg->header.stamp.toNSec());
  lockstep::HandleState x;
  lockstep::VirtualEnvironmentAnswer answer;
  std::string why;
  bool answered = false;
  if (!ros_conv::fromOdometryMsg(*msg, &x.p_W, &x.R_W_B, &x.v_B, &x.omega_B, &why))  // names the field
    answered = server_->answerUnreadable(stamp, why, &answer);
  else if (msg->header.frame_id != server_->settings().world_frame)
    answered = server_->answerUnreadable(stamp, "odometry header.frame_id '" + msg->header.frame_id + "' is not '" +
                                                    server_->settings().world_frame + "'", &answer);
  else
    answered = server_->answer(stamp, x, &answer);
  log_->drain(server_->events());
  if (!answered) return;
  msg_.header.stamp = msg->header.stamp;
  msg_.wrench.force = ros_conv::toVector3Msg(answer.force_W);
  msg_.wrench.torque = ros_conv::toVector3Msg(answer.torque_W);
  wrench_pub_.publish(msg_);
}

}  // namespace aerial_phri
