#pragma once
/**
 * @file trajectory_player.h
 * @brief The `trajectory` node's class: plays a timeline (config/timeline_*.yaml) into
 *        reference/nominal, one message per lockstep state, stamped with that state's t_k.
 *
 * A lockstep participant (docs/conventions.md): on each `odometry` stamped t_k it publishes the reference
 * for timeline time t_k - t_0 (t_0 = the first state's stamp), so a run does not depend on message
 * timing; a repeated t_k is answered again with the same point. Timeline actions (takeoff, land)
 * call the controller's Trigger services before the state's answer, so they take effect at a
 * defined state. After end_time the last pose is held.
 *
 * It answers only states the simulator published: with ~state_source set, odometry from any
 * other publisher is ignored and counted; a state stamped ahead of ros::Time::now() (after
 * waiting for /clock as the controller does, multirotor_controller_clock.h) or with a non-finite
 * pose is ignored, so no
 * single message moves its time forward. A state stamped more than ~time_jump_tolerance before
 * the last one while the clock went back too (a restarted simulator or bag) restarts the
 * timeline from that state; other older states are ignored.
 *
 * Envelope (trajectory/envelope_stretcher.h): with a vehicle description (~urdf, else
 * robot_description, ros/vehicle_model_param.h) of a fully-actuated vehicle, every segment is
 * checked at load against the rotor-limit wrench envelope at its reference attitude and a segment
 * whose peak demand exceeds ~envelope_share is stretched (logged: segment, nominal and new
 * duration; the lines are also left in ~envelope/stretches, a list of strings, and
 * ~envelope/checked tells whether the check ran); a reference the
 * vehicle can never fly stops the node with the event named. No description, or a quadrotor
 * (whose law tilts instead of following the attitude): not checked, said once at start.
 *
 * Parameters: ~timeline (string, path of the YAML file, required), ~frame_id (default world),
 * ~urdf (string, optional), ~envelope_share ((0, 1], default 0.8), ~envelope_stretch (bool,
 * default true; false: check and warn only), ~envelope_max_stretch (> 1, default 10),
 * ~state_source (string, default empty: any publisher), ~future_stamp_tolerance (s, [0, 1],
 * default 0), ~clock_wait (s wall, [0, 5], default 0.5), ~future_clock_wait (s wall, [0, 1],
 * default 0.02), ~max_state_step (s, (0, 1], default 0.005), ~time_jump_tolerance (s, (0, 100],
 * default 0.5).
 */
#include <cstdint>
#include <memory>
#include <string>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include "aerial_phri/trajectory/trajectory_generator.h"
#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

class TrajectoryPlayer {
 public:
  /// nh: the vehicle namespace (topics), pnh: private parameters. Throws std::runtime_error
  /// naming the parameter if the timeline is missing or invalid.
  TrajectoryPlayer(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onOdometry(const ros::MessageEvent<nav_msgs::Odometry const>& event);
  void callTrigger(ros::ServiceClient& client, const char* what);
  /// The envelope check at load (see the file comment); throws std::runtime_error.
  void fitToEnvelope(ros::NodeHandle& nh, ros::NodeHandle& pnh);

  ros::NodeHandle nh_;
  LockstepSubscriber odometry_sub_;  // lockstep topics (lockstep_topic.h)
  LockstepPublisher<trajectory_msgs::MultiDOFJointTrajectory> reference_pub_;
  ros::ServiceClient takeoff_client_, land_client_;
  Timeline timeline_;
  std::unique_ptr<TrajectoryGenerator> generator_;  // built at the first state (start position)
  std::string frame_id_;
  ros::Time t0_, last_stamp_;
  bool answered_ = false;
  double last_t_ = -1.0;  // timeline time of the last answered state, s
  std::string state_source_;
  double future_stamp_tolerance_ = 0.0, clock_wait_ = 0.5, future_clock_wait_ = 0.02;
  double max_state_step_ = 0.005, time_jump_tolerance_ = 0.5;
  uint64_t foreign_ = 0, future_ = 0, invalid_ = 0, restarts_ = 0;
};

}  // namespace aerial_phri
