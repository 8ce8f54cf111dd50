#pragma once
/**
 * @file scripted_hand.h
 * @brief The scripted hand of haptic.launch (hand:=scripted, scripts/haptic_hand.py) for the batch
 *        runner: a lockstep participant whose answer to state t_k is a hand pose (world) or "holds
 *        nothing", which the hand coupling (sim::HandCoupling, in the ODE world as in
 *        multirotor_sim) applies from the physics step that starts at t_k.
 *
 * The arithmetic is haptic_hand.py's, operation by operation in the same order (its quaternion
 * product, its rotate(), its from_rpy(), its cosine blend, the stamp as rospy's to_sec()), so a
 * batch run and a ROS run give the same poses bit for bit (test/ros/batch/
 * batch_reproduces_ros_haptic.test). Change both together.
 */
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aerial_phri {
namespace batch {

/// haptic_hand.py ~hand_script (config/<vehicle>_haptic_<environment>.yaml) and ~handle_point.
struct HandScript {
  struct Waypoint {
    double t = 0.0;                                       ///< s sim
    Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();  ///< m, world, from the grab point
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       ///< rad, composed in world onto the grab attitude
  };
  double grab_time = 0.0;      ///< s sim: the hand takes the handle where it is
  double release_time = 1e9;   ///< s sim: the hand lets go (haptic_hand.py default 1e9)
  std::vector<Waypoint> waypoints;
  Eigen::Vector3d handle_point_B = Eigen::Vector3d::Zero();  ///< m, body, from the CoM
};

/// Reads `hand_script` of a haptic environment file as haptic_hand.py does; throws
/// std::runtime_error naming the file and key (the script's refusals).
HandScript loadHandScript(const std::string& file, const Eigen::Vector3d& handle_point_B);

/// The answer to one state.
struct HandAnswer {
  bool holding = false;  ///< false: frame `none` (kHandReleasedFrame), the hand holds nothing
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();                 ///< m, world
  Eigen::Quaterniond q_W = Eigen::Quaterniond::Identity();       ///< as published (not normalised)
};

class ScriptedHand {
 public:
  explicit ScriptedHand(const HandScript& script) : script_(script), grab_time_(script.grab_time) {}
  /// haptic_hand.py on_odom: the odometry of state t_ns as published (p_W, q_W_B).
  HandAnswer answer(int64_t t_ns, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W_B);

 private:
  void offset(double t, Eigen::Vector3d* off, Eigen::Vector3d* rpy) const;
  HandScript script_;
  double grab_time_;
  bool grabbed_ = false;
  Eigen::Vector3d grab_p_W_ = Eigen::Vector3d::Zero();
  double grab_q_[4] = {0, 0, 0, 1};  // (x, y, z, w) as the script holds it
};

}  // namespace batch
}  // namespace aerial_phri
