#pragma once
/**
 * @file virtual_environment_server.h
 * @brief The `virtual_environment` node's class: the vehicle's handle pose (from `odometry`) ->
 *        `haptic/wrench_desired` through the core VirtualEnvironment
 *        (include/aerial_phri/interaction/virtual_environment.h). Converts, calls the core,
 *        publishes.
 *
 * Why the odometry and not `hand/pose`: the hand holds the handle, so the handle pose is the
 * hand's pose (the grip's deflection is millimetres), it is what a real vehicle measures (motion
 * capture of the vehicle, not of the hand) and it makes the node a plain lockstep participant:
 * it answers each state t_k with `haptic/wrench_desired` stamped t_k, computed from that state
 * alone (handle position p + R P, velocity v + R (omega x P), angular velocity R omega, world), so
 * the controller uses the answer to t_{k-1} for t_k (one period of delay). A republished t_k is
 * answered again with the same message. Declare it in the simulator's participants as optional
 * (`{name: virtual_environment, topic: haptic/wrench_desired, node: <manager or node>}`).
 *
 * Published: `haptic/wrench_desired` (geometry_msgs/WrenchStamped): the wrench the vehicle shall
 * exert ON THE HAND, at the handle point, frame `world` (force N, couple N m).
 *
 * Parameters (private; config/<vehicle>_haptic_<env>.yaml): ~handle_point [x, y, z] (m, body, from the CoM:
 * the same point as the controller's ~haptic_handle_point and the simulator's hand/handle_point),
 * ~virtual_environment/{walls: [{point, normal, stiffness, damping}], spring: {anchor_position,
 * anchor_rpy, stiffness, damping, rotational_stiffness, rotational_damping}, viscous: {damping,
 * rotational_damping}, max_force, max_torque} (virtual_environment_params.h). Unknown or
 * invalid keys stop the node with the full parameter name.
 *
 * Bad input: odometry that fails ros_conv::fromOdometryMsg or is not in `world` is answered with
 * a zero wrench (the lockstep does not stall) and a throttled warning naming the field; the core
 * rejecting an input (named) does the same.
 */
#include <memory>
#include <string>

#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "aerial_phri/interaction/virtual_environment.h"
#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

/// Reads ~virtual_environment (a dictionary, see the file comment) into params; throws
/// std::runtime_error naming the full parameter (e.g. `/hex/virtual_environment/virtual_environment/walls[0]/stiffness`).
VirtualEnvironmentParams loadVirtualEnvironmentParams(const ros::NodeHandle& pnh, const std::string& key);

class VirtualEnvironmentServer {
 public:
  /// nh: vehicle namespace (topics), pnh: private parameters. Throws std::runtime_error naming
  /// the parameter if a setting is invalid.
  VirtualEnvironmentServer(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onOdometry(const nav_msgs::OdometryConstPtr& msg);
  void answer(const ros::Time& stamp, const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_W);

  std::unique_ptr<VirtualEnvironment> env_;
  Eigen::Vector3d handle_point_B_ = Eigen::Vector3d::Zero();
  std::string world_frame_ = "world";
  double warn_period_ = 1.0;
  LockstepSubscriber odometry_sub_;  // lockstep topics (lockstep_topic.h)
  LockstepPublisher<geometry_msgs::WrenchStamped> wrench_pub_;
  bool have_answer_ = false;
  ros::Time answered_stamp_;
  geometry_msgs::WrenchStamped answered_;
  bool contact_logged_ = false;
  uint64_t rejected_ = 0;
};

}  // namespace aerial_phri
