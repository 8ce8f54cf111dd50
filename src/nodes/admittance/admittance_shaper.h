#pragma once
/**
 * @file admittance_shaper.h
 * @brief The `admittance` node's class: reference/nominal + wrench/estimate -> reference through
 *        the core Admittance (include/aerial_phri/interaction/admittance.h). It converts, calls
 *        the core, publishes; a lockstep participant (docs/conventions.md) answering on `reference`.
 *
 * Lockstep: on `odometry` stamped t_k it publishes `reference` stamped t_k, computed from
 * reference/nominal stamped t_{k-1} and wrench/estimate stamped t_{k-1} (never a newer one), the
 * displacement advanced by dt = t_k - t_{k-1} with that wrench held. If one of them has not
 * arrived yet it waits for it (as MultirotorController's pending_ logic), but never forever: the
 * observer is optional and may be dropped or killed. It waits for the estimate only while the
 * estimate stream is in step (the estimate for the previous state came), at most ~estimate_wait
 * of wall time, and a republished t_k ends any wait. A missing estimate, or one older than
 * ~estimate_timeout (sim time), is zero: the vehicle flies the nominal reference. A republished t_k
 * is answered again with the same message.
 *
 * Bad input: a non-finite, absurd (> admittance/max_force, max_torque) or foreign-frame estimate
 * counts as zero; a bad nominal reference is skipped (the last good one is kept); each with a
 * wall-throttled warning naming the field.
 *
 * Engagement (include/aerial_phri/interaction/admittance_engagement.h, shared with the batch
 * runner): it shapes only while the controller is armed (the newest `controller/state` stamped
 * before t_k: published by the controller inside its step before its command, or inside the
 * takeoff / land service while the trajectory player waits, so it is in this node's queue before
 * the state it applies to), the vehicle airborne (odometry height above the ground reference)
 * and the observer tared. Otherwise the reference returns to the nominal one: the displacement
 * decays smoothly while airborne, and is reset on the ground while the controller does not fly
 * `reference`. Each change is logged with its reason.
 *
 * Parameters (private): the admittance keys of config/<vehicle>_admittance.yaml (mass,
 * stiffness, damping | damping_ratio, force_deadband, torque_deadband, max_displacement,
 * max_velocity, max_force, max_torque: admittance_params.h), ~compliant (bool, start mode,
 * default true), ~engage_after (s of sim time from the first state during which it stays
 * stiff; default 0), ~wait_for_tare (stay stiff until the observer has tared, i.e. published
 * wrench/bias: a model error is a false wrench until then; default false),
 * ~require_controller_state (default true: not engaged until a controller publishes
 * controller/state, with a named warning while it waits; false: fly as if armed while none
 * came), ~airborne_height (m above the ground reference, default 0.1), ~ground_height (m, world
 * z of the body origin at rest on the ground; default unset: learnt while disarmed),
 * ~estimate_timeout (s sim, default 0.05),
 * ~estimate_wait (s wall, default 0.25), ~lockstep (default true; false when the simulator is
 * paced to the wall clock: never wait, use the newest inputs stamped before t_k), ~urdf (path) or robot_description: fully actuated iff
 * rank [F; H] = 6; otherwise only x, y, z and yaw are shaped.
 * Service: ~compliant (std_srvs/SetBool): true = comply, false = stiff (the displacement decays
 * smoothly to the nominal reference).
 *
 * Live tuning (docs/live_tuning.md): dynamic_reconfigure on ~ (cfg/Admittance.cfg: M_*, D_*, K_*
 * per axis, deadbands, limits, compliant, apply_at), e.g. `rosrun dynamic_reconfigure dynparam
 * set /hex/admittance K_x 20`. A refused value keeps the old one with a warning naming it; an
 * accepted change applies when the answer to the first state stamped >= apply_at is computed
 * (0: the next answer), so a lockstep run stays deterministic. D is kept when M or K change.
 */
#include <deque>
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

#include "aerial_phri/common/live_tuning.h"
#include "aerial_phri/interaction/admittance.h"
#include "aerial_phri/interaction/admittance_engagement.h"
#include "aerial_phri/trajectory/trajectory_point.h"
#include "common/live_param_server.h"
#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

/// What dynamic_reconfigure changes on the admittance (live_tuning.h).
struct AdmittanceLiveSettings {
  AdmittanceParams params;
  bool compliant = true;
  std::string validate() const { return params.validate(); }
};

class AdmittanceShaper {
 public:
  /// nh: vehicle namespace (topics, robot_description), pnh: private parameters. Throws
  /// std::runtime_error naming the parameter if a setting is invalid.
  AdmittanceShaper(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  struct Nominal {
    ros::Time stamp;
    TrajectoryPoint point;
  };
  struct Estimate {
    ros::Time stamp;
    bool valid = false;  // false: rejected (NaN, absurd, frame): counts as zero
    Eigen::Vector3d force_B = Eigen::Vector3d::Zero(), torque_B = Eigen::Vector3d::Zero();
  };

  void onOdometry(const nav_msgs::OdometryConstPtr& msg);
  void onNominal(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg);
  void onEstimate(const geometry_msgs::WrenchStampedConstPtr& msg);
  void onBias(const geometry_msgs::WrenchStampedConstPtr& msg);
  void onControllerState(const aerial_phri::ControllerStatusConstPtr& msg);
  void onWaitTimeout(const ros::WallTimerEvent&);
  bool onCompliant(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);

  /// Answers the pending state if its inputs are there (or `force`); caller holds mutex_.
  void tryAnswer(bool force);
  void answer(const ros::Time& stamp, const trajectory_msgs::MultiDOFJointTrajectory& msg);
  const Nominal* nominalAt(const ros::Time& stamp) const;      // exact stamp
  const Nominal* nominalBefore(const ros::Time& stamp) const;  // newest <= stamp
  const Estimate* estimateAt(const ros::Time& stamp) const;
  const Estimate* estimateBefore(const ros::Time& stamp) const;
  ControllerMode controllerModeBefore(const ros::Time& stamp) const;  // newest stamped < stamp
  /// Feeds the engagement rule for the answer to `stamp` and applies it; logs its changes.
  void engage(const ros::Time& stamp, const ros::Time& prev);
  /// Applies the live changes due at `stamp` (a period boundary); caller holds mutex_.
  void applyTuning(const ros::Time& stamp);

  std::mutex mutex_;
  ros::NodeHandle nh_;
  std::unique_ptr<Admittance> admittance_;
  std::unique_ptr<AdmittanceEngagement> engagement_;
  double estimate_timeout_ = 0.05, estimate_wait_ = 0.25;
  bool compliant_ = true;  // the commanded mode (service / ~compliant)
  bool lockstep_ = true;   // false (real time): never wait, use the newest inputs before t_k
  bool fully_actuated_ = true;
  std::string ns_;  // for messages
  std::unique_ptr<LiveTuning<AdmittanceLiveSettings>> tuning_;
  std::unique_ptr<LiveParamServer<AdmittanceConfig, AdmittanceLiveSettings>> tuning_server_;

  LockstepSubscriber odometry_sub_, nominal_sub_, estimate_sub_;  // lockstep topics (lockstep_topic.h)
  ros::Subscriber bias_sub_;                                        // latched
  ros::Subscriber state_sub_;                                       // controller/state, latched
  struct Status {
    ros::Time stamp;
    ControllerMode mode;
  };
  std::deque<Status> statuses_;  // newest last
  bool have_bias_ = false;
  ros::Time bias_stamp_;
  LockstepPublisher<trajectory_msgs::MultiDOFJointTrajectory> reference_pub_;
  ros::ServiceServer compliant_srv_;
  ros::WallTimer wait_timer_;
  bool waiting_ = false;  // wait_timer_ armed for the pending state

  std::deque<Nominal> nominals_;    // newest last
  std::deque<Estimate> estimates_;  // newest last
  bool estimate_in_step_ = false;   // the estimate for the previous answered state came

  bool have_first_ = false;
  ros::Time first_stamp_;
  bool have_answer_ = false;
  ros::Time answered_stamp_;
  trajectory_msgs::MultiDOFJointTrajectory answered_msg_;
  Eigen::Matrix3d R_prev_W_B_ = Eigen::Matrix3d::Identity();  // attitude at answered_stamp_
  bool pending_ = false;
  ros::Time pending_stamp_;
  Eigen::Matrix3d pending_R_W_B_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pending_p_W_ = Eigen::Vector3d::Zero();
};

}  // namespace aerial_phri
