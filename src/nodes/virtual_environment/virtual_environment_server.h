#pragma once
/**
 * @file virtual_environment_server.h
 * @brief The `virtual_environment` node's class: each `odometry` state t_k -> `haptic/wrench_desired`
 *        stamped t_k through the core lockstep::VirtualEnvironmentParticipant
 *        (aerial_phri/lockstep/virtual_environment_participant.h: the handle pose from the state,
 *        the environment's wrench on the hand, repeated and old states, rejections).
 *
 * What the node adds: parameters -> lockstep::VirtualEnvironmentSettings
 * (readVirtualEnvironmentSettings, the reader the batch runner uses; keys in
 * virtual_environment_settings.h), odometry -> core state (ros_conv::fromOdometryMsg, and the
 * frame must be ~world_frame: else a zero wrench is answered, naming the field), the lockstep
 * topics and the logs. Declare it in the simulator's participants as optional
 * (`{name: virtual_environment, topic: haptic/wrench_desired, node: <manager or node>}`).
 *
 * Published: `haptic/wrench_desired` (geometry_msgs/WrenchStamped): the wrench the vehicle shall
 * exert ON THE HAND, at the handle point, frame ~world_frame (force N, couple N m).
 */
#include <memory>

#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "aerial_phri/lockstep/virtual_environment_participant.h"
#include "common/participant_event_log.h"
#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

class VirtualEnvironmentServer {
 public:
  /// nh: vehicle namespace (topics), pnh: private parameters. Throws std::runtime_error naming
  /// the parameter if a setting is invalid.
  VirtualEnvironmentServer(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onOdometry(const nav_msgs::OdometryConstPtr& msg);

  std::unique_ptr<lockstep::VirtualEnvironmentParticipant> server_;
  std::unique_ptr<ParticipantEventLog> log_;
  LockstepSubscriber odometry_sub_;  // lockstep topics (lockstep_topic.h)
  LockstepPublisher<geometry_msgs::WrenchStamped> wrench_pub_;
  geometry_msgs::WrenchStamped msg_;
};

}  // namespace aerial_phri
