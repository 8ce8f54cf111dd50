#pragma once
/**
 * @file multirotor_controller.h
 * @brief The multirotor_controller node: a thin ROS host of lockstep::ControllerParticipant
 *        (include/aerial_phri/lockstep/controller_participant.h: modes, buffers, validation,
 *        failsafes, descent, loss of control, geofence, haptic mode -- every behaviour rule). The
 *        node converts messages, keeps the lockstep transport, publishes, serves, logs.
 *
 * Lockstep transport: on each `odometry` stamped t_k it publishes `motor_speed/command` (and
 * `command/attitude_thrust`) stamped t_k. For a source that is a lockstep participant
 * (~reference_lockstep, ~estimate_lockstep, ~haptic_lockstep) it waits for that source's answer to
 * t_{k-1}, but never forever: a republished t_k (the simulator's timeout), a newer state
 * (real-time mode) or a source silent for longer than its timeout ends the wait, and a source
 * that missed once is not awaited again until it catches up. A repeated t_k is answered again
 * with the same command. Disarmed it answers zeros.
 *
 * Time: only states from ~state_source (if set) count; a state stamped ahead of ros::Time::now()
 * (after waiting for /clock, which travels on another connection: up to ~clock_wait for the next
 * state, ~future_clock_wait for one further ahead; common/multirotor_controller_clock.h) is ignored
 * and counted, so no single message moves the controller's time forward. A state stamped more
 * than ~time_jump_tolerance before the last one while the clock went back too (a restarted
 * simulator or bag) resets the participant and the transport. Older states are ignored.
 * Free-running (~lockstep false: real time, hardware-like) nothing waits for /clock: the newest
 * state is acted on as it arrives; a state older than ~max_state_age on arrival is stale and
 * ignored, one more than ~future_state_tolerance ahead is from a foreign clock and ignored; the
 * participant's timeouts are at least ~realtime_min_timeout. Optional ~realtime_priority
 * (SCHED_FIFO on the thread of the state callbacks) and ~lock_memory (mlockall), applied when
 * permitted, a named warning when not.
 *
 * A ROS-time timer (sim time under use_sim_time, the wall clock on a real vehicle) drives the
 * participant's blind failsafe (tick()); in lockstep the clock cannot run without states, so the
 * timer never publishes into the barrier. Odometry in the wrong frames and foreign or future
 * inputs are rejected here with a throttled warning naming the field; the participant's events
 * are logged throttled per condition.
 */
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <aerial_phri/RotorSpeeds.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_srvs/Trigger.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include "aerial_phri/lockstep/controller_participant.h"
#include "common/log_throttle.h"
#include "controller_live_tuning.h"
#include "lockstep/lockstep_topic.h"
#include "multirotor_controller_params.h"

namespace aerial_phri {

class MultirotorController {
 public:
  /// nh: vehicle namespace (topics, robot_description), pnh: private parameters. Throws
  /// std::runtime_error naming the parameter for invalid settings, gains or vehicle model.
  MultirotorController(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  /// An input that may be a lockstep participant (reference source, wrench observer, environment).
  struct Input {
    const char* name = "";
    bool lockstep = false;
    bool have = false;     // ever received
    ros::Time newest;      // stamp of the newest accepted message
    bool late = false;     // missed an answer: not awaited until it catches up
    double timeout = 0.1;  // s: silent for longer than this: not awaited
  };
  enum class StampVerdict { kOk, kFuture, kOld, kJumpBack };
  using Participant = lockstep::ControllerParticipant;

  void onOdometry(const ros::MessageEvent<nav_msgs::Odometry const>& event);
  void onImu(const ros::MessageEvent<sensor_msgs::Imu const>& event);
  void onReference(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg);
  void onNominal(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg);
  void onEstimate(const geometry_msgs::WrenchStampedConstPtr& msg);
  void onWatchdog(const ros::TimerEvent& event);
  bool onTakeoff(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onLand(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  // Haptic mode glue (multirotor_controller_haptic.cpp): start-up checks and message conversion.
  void setupHaptic(ros::NodeHandle& pnh);
  void checkForceModeLimit(ros::NodeHandle& pnh, const HapticRendererParams& hp);
  void onHapticWrench(const ros::MessageEvent<geometry_msgs::WrenchStamped const>& event);
  void onHapticImu(const sensor_msgs::ImuConstPtr& msg);

  /// False (and counted, warned) if ~state_source is set and `publisher` is someone else.
  bool fromStateSource(const std::string& publisher, const char* topic);
  StampVerdict checkStateStamp(const ros::Time& stamp, const char* topic);
  /// Waits (wall, clockWaitFor) until ros::Time::now() >= stamp - ~future_stamp_tolerance; false
  /// (warned, naming `what`) if it does not.
  bool clockReached(const ros::Time& stamp, const char* what = nullptr) const;
  bool clockWentBackFrom(const ros::Time& before) const;
  void resetAfterTimeJump(const ros::Time& from, const ros::Time& to);
  /// The participant took (or rejected, yet answered with) an input stamped `stamp`.
  void inputArrived(Input* in, const ros::Time& stamp, Participant::Input how);

  bool mustWaitFor(const Input& in, const ros::Time& stamp) const;
  bool mustWait(const ros::Time& stamp) const;
  void markMissingLate(const char* why);
  void tryPending();

  /// The participant's answer to the odometry state `stamp`, published.
  void step(const ros::Time& stamp, const ControlState& x);
  /// Publishes `omega` stamped `stamp` and remembers it as the answer to that state.
  void answer(const ros::Time& stamp, const Eigen::VectorXd& omega);
  void publishCommand(const ros::Time& stamp, const Eigen::VectorXd& omega);
  /// Logs the participant's events and publishes its mode changes (before the command).
  void flush();
  void applyRealtimeSettings();
  void applyMemoryLock();
  void recordLatency(const ros::Time& stamp, const ros::WallTime& wall_in);
  void reportLatency();

  ros::NodeHandle nh_, pnh_;
  MultirotorControllerParams params_;
  std::unique_ptr<Participant> core_;
  std::unique_ptr<ControllerLiveTuning> tuning_;  // dynamic_reconfigure (docs/live_tuning.md)
  std::map<std::string, std::unique_ptr<LogThrottle>> throttles_;  // per event key
  std::string base_frame_;  // "<ns>/base_link"
  LockstepSubscriber odometry_sub_, imu_sub_, reference_sub_, nominal_sub_, estimate_sub_, haptic_sub_,
      haptic_imu_sub_;  // lockstep_topic.h
  LockstepPublisher<aerial_phri::RotorSpeeds> command_pub_;  // the lockstep answer
  ros::Publisher status_pub_, state_pub_, attitude_pub_, haptic_mask_pub_;
  ros::ServiceServer takeoff_srv_, land_srv_;
  ros::Timer watchdog_;
  Input reference_in_, estimate_in_, haptic_in_;
  // Lockstep bookkeeping.
  bool have_answer_ = false;
  ros::Time answered_stamp_;
  Eigen::VectorXd answered_command_;
  bool pending_ = false;  // odometry waiting for the lockstep inputs' answers to t_{k-1}
  ros::Time pending_stamp_;
  ControlState pending_state_;
  bool have_state_ = false;  // newest accepted odometry or IMU stamp
  ros::Time state_stamp_;
  bool have_imu_ = false;
  ros::Time imu_stamp_;
  // Ignored messages, by reason (printed with the warnings).
  uint64_t foreign_states_ = 0, future_states_ = 0, old_states_ = 0, frame_rejects_ = 0, stale_states_ = 0;
  uint64_t haptic_foreign_ = 0;
  // Free-running latency window (s) and ~realtime_priority / ~lock_memory.
  bool realtime_applied_ = false;
  std::vector<double> reaction_s_, age_s_;
  uint64_t stats_states_ = 0;
  ros::WallTime stats_start_;
};

}  // namespace aerial_phri
