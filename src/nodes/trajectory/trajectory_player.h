#pragma once
/**
 * @file trajectory_player.h
 * @brief The `trajectory` node's class: plays a timeline (config/timeline_*.yaml) into
 *        reference/nominal, one message per lockstep state, stamped with that state's t_k, through
 *        the core lockstep::TrajectoryParticipant (aerial_phri/lockstep/trajectory_participant.h:
 *        t_0 from the first state, the start from odometry, the timeline's takeoff / land at their
 *        times, the hold after end_time, repeated and old states, time jumps).
 *
 * What the node adds: parameters -> lockstep::TrajectorySettings (readTrajectorySettings, the same
 * reader as the batch runner), the vehicle description for the envelope fit (~urdf, else
 * robot_description; lockstep::fitTimelineToEnvelope, whose report is left in ~envelope/checked
 * and ~envelope/stretches), message <-> core conversion, the clock checks only ROS has (a state
 * stamped ahead of ros::Time::now() after waiting for /clock, multirotor_controller_clock.h; did
 * the clock go back), ~state_source (odometry from any other publisher is ignored and counted),
 * the controller's Trigger services, called (blocking) before the state's answer so an action
 * takes effect at a defined state, and the logs.
 *
 * Parameters: see trajectory_settings.h (~timeline required). A bad parameter or a timeline the
 * vehicle can never fly stops the node naming the parameter (and the event).
 */
#include <cstdint>
#include <memory>
#include <string>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include "aerial_phri/lockstep/trajectory_participant.h"
#include "aerial_phri/lockstep/trajectory_settings.h"
#include "common/participant_event_log.h"
#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

class TrajectoryPlayer {
 public:
  /// nh: the vehicle namespace (topics), pnh: private parameters. Throws std::runtime_error
  /// naming the parameter if the timeline is missing or invalid.
  TrajectoryPlayer(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onOdometry(const ros::MessageEvent<nav_msgs::Odometry const>& event);
  void callTrigger(ros::ServiceClient& client, const char* what, double t);
  /// The envelope fit at load with the node's vehicle description; throws std::runtime_error.
  Timeline fitToEnvelope(const Timeline& timeline, ros::NodeHandle& nh, ros::NodeHandle& pnh);

  lockstep::TrajectorySettings settings_;
  std::unique_ptr<lockstep::TrajectoryParticipant> player_;
  ParticipantEventLog log_;
  LockstepSubscriber odometry_sub_;  // lockstep topics (lockstep_topic.h)
  LockstepPublisher<trajectory_msgs::MultiDOFJointTrajectory> reference_pub_;
  ros::ServiceClient takeoff_client_, land_client_;
  uint64_t foreign_ = 0;
};

}  // namespace aerial_phri
