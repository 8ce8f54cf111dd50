#pragma once
/**
 * @file admittance_shaper.h
 * @brief The `admittance` node: a thin ROS host of the core lockstep::AdmittanceParticipant
 *        (aerial_phri/lockstep/admittance_participant.h: input selection, nominal bounds,
 *        engagement, stale estimates, the answer; the same class the batch runner runs).
 *        Parameters -> AdmittanceSettings (readAdmittanceSettings over ~), messages <-> core,
 *        topics, the wall-clock wait, the ~compliant service, live tuning, logs.
 *
 * Lockstep: on `odometry` stamped t_k it publishes `reference` stamped t_k from reference/nominal
 * and wrench/estimate stamped t_{k-1}. While those are missing (AdmittanceParticipant::
 * inputsMissing) it waits, but never forever: at most ~estimate_wait of wall time, and a
 * republished t_k ends any wait. A republished t_k is answered again with the same message.
 * Inputs: reference/nominal, wrench/estimate, wrench/bias (latched; with ~wait_for_tare),
 * controller/state (latched).
 *
 * Parameters (private): urdf (path) or robot_description (fully actuated iff rank [F; H] = 6;
 * otherwise only x, y, z and yaw are shaped) and the keys of admittance_settings.h
 * (config/<vehicle>_admittance.yaml; flight.launch sets compliant, lockstep, wait_for_tare,
 * require_controller_state). Service: ~compliant (std_srvs/SetBool): true = comply, false =
 * stiff (the displacement decays smoothly to the nominal reference).
 *
 * Live tuning (docs/live_tuning.md): dynamic_reconfigure on ~ (cfg/Admittance.cfg: M_*, D_*, K_*
 * per axis, deadbands, limits, compliant, apply_at), e.g. `rosrun dynamic_reconfigure dynparam
 * set /hex/admittance K_x 20`. A refused value keeps the old one with a warning naming it; an
 * accepted change applies when the answer to the first state stamped >= apply_at is computed
 * (0: the next answer), so a lockstep run stays deterministic. D is kept when M or K change.
 */
#include <memory>
#include <mutex>
#include <string>

#include <aerial_phri/ControllerStatus.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <aerial_phri/AdmittanceConfig.h>

#include "aerial_phri/lockstep/admittance_participant.h"
#include "common/live_param_server.h"
#include "common/participant_event_log.h"
#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

using lockstep::AdmittanceLiveSettings;

class AdmittanceShaper {
 public:
  /// nh: vehicle namespace (topics, robot_description), pnh: private parameters. Throws
  /// std::runtime_error naming the parameter if a setting is invalid.
  AdmittanceShaper(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onOdometry(const nav_msgs::OdometryConstPtr& msg);
  void onNominal(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg);
  void onEstimate(const geometry_msgs::WrenchStampedConstPtr& msg);
  void onBias(const geometry_msgs::WrenchStampedConstPtr& msg);
  void onControllerState(const aerial_phri::ControllerStatusConstPtr& msg);
  void onWaitTimeout(const ros::WallTimerEvent&);
  bool onCompliant(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  /// Answers the pending state if its inputs are there (or `force`); caller holds mutex_.
  void tryAnswer(bool force);

  std::mutex mutex_;  // everything below: callbacks, the wait timer and the live-tuning server
  std::unique_ptr<lockstep::AdmittanceParticipant> participant_;
  std::unique_ptr<LiveParamServer<AdmittanceConfig, AdmittanceLiveSettings>> tuning_server_;
  ParticipantEventLog log_;
  std::string ns_;  // for messages
  LockstepSubscriber odometry_sub_, nominal_sub_, estimate_sub_;  // lockstep topics (lockstep_topic.h)
  ros::Subscriber bias_sub_, state_sub_;                          // latched
  LockstepPublisher<trajectory_msgs::MultiDOFJointTrajectory> reference_pub_;
  ros::ServiceServer compliant_srv_;
  ros::WallTimer wait_timer_;
  bool waiting_ = false;  // wait_timer_ armed for the pending state
  trajectory_msgs::MultiDOFJointTrajectory answered_msg_;  // the last answer (republished t_k)
  bool pending_ = false;
  ros::Time pending_stamp_;
  Eigen::Vector3d pending_p_W_ = Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Matrix3d pending_R_W_B_ = Eigen::Matrix3d::Constant(std::nan(""));
};

}  // namespace aerial_phri
