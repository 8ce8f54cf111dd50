#pragma once
/**
 * @file multirotor_controller.h
 * @brief The multirotor_controller node's class: any law behind WrenchController plus the shared
 *        Allocator, a lifecycle (disarmed -> armed -> landing / failsafe / blind -> disarmed), and
 *        the lockstep protocol of docs/conventions.md. It converts, calls the core, publishes.
 *
 * Lockstep: on each `odometry` stamped t_k it publishes `motor_speed/command` (and
 * `command/attitude_thrust`) stamped t_k, computed from that state, the newest `reference`
 * stamped before t_k and, with ~disturbance_feedback, the newest `wrench/estimate` stamped before
 * t_k. For a source that is a lockstep participant (~reference_lockstep, ~estimate_lockstep) it
 * waits for that source's answer to t_{k-1}, but never forever: a republished t_k (the
 * simulator's timeout), a newer state (real-time mode) or a source silent for longer than its
 * timeout ends the wait, and a source that missed once is not awaited again until it catches up.
 * A repeated t_k is answered again with the same command (dt = 0). Disarmed it answers zeros.
 *
 * Time: only states from ~state_source (if set) count; a state stamped ahead of ros::Time::now()
 * (after waiting for /clock, which travels on another connection: up to ~clock_wait for the next
 * state, ~future_clock_wait for one further ahead; multirotor_controller_clock.h) is ignored and
 * counted, so no single message moves the controller's time forward. A state stamped more than
 * ~time_jump_tolerance before the last one while the clock went back too (a restarted simulator
 * or bag) resets the law, the stamps and the buffers. Older states are ignored.
 * Free-running (~lockstep false: real time, hardware-like) nothing waits for /clock: the newest
 * state is acted on as it arrives; a state older than ~max_state_age on arrival (vs
 * ros::Time::now()) is stale and ignored, one stamped more than ~future_state_tolerance ahead of
 * it is a future state (foreign clock) and ignored; the watchdog timeouts are at least
 * ~realtime_min_timeout (a 50 ms hiccup is ridden through). Optional ~realtime_priority
 * (SCHED_FIFO on the thread that runs the state callbacks) and ~lock_memory (mlockall), applied
 * when permitted, a named warning when not.
 *
 * Loss of control (LossOfControlMonitor, `~loss_of_control/...`): tilt, body rate, impact or
 * sustained allocation saturation beyond its limit for its time -> rotors off, mode `crashed`
 * (disarmed; only an explicit takeoff re-arms), ROS_ERROR naming the trigger and its numbers.
 * Geofence (Geofence, `~geofence/...`, the reference workspace + margin): leaving it -> mode
 * `geofence`, hold at the fence (position clamped into the workspace, level), after
 * `~geofence/dwell` land (mode `landing`). Both publish on controller/status and controller/state.
 *
 * Watchdogs (stamps, so lockstep runs stay deterministic; a ROS-time timer -- sim time under
 * use_sim_time, the wall clock on a real vehicle -- for what no message reveals):
 *  - reference older than ~reference_timeout: hold its position, level attitude, its yaw;
 *    named warning; flies the reference again when a fresh one arrives;
 *  - odometry stale, IMU fresh (~stale_odometry_timeout): the IMU drives the loop: attitude and
 *    rate from the IMU, velocity and position dead-reckoned from the accelerometer since the last
 *    odometry, level attitude, descent at ~descent_speed, motors off at touchdown;
 *  - odometry and IMU both stale (timer): the blind failsafe: the trim torque learnt in flight and
 *    ~blind_thrust_fraction of the last thrust (a descent of about (1 - fraction) g) for
 *    ~blind_duration, then motors off; if odometry returns it lands with the failsafe descent.
 *    In lockstep the clock cannot run without states, so the timer never publishes into the
 *    barrier.
 *
 * Non-finite or out-of-envelope inputs (ReferenceLimits), odometry in the wrong frames and
 * absurd estimates are rejected with a throttled warning naming the field.
 */
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <aerial_phri/ControllerStatus.h>
#include <aerial_phri/RotorSpeeds.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_srvs/Trigger.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include "aerial_phri/control/allocator.h"
#include "aerial_phri/control/disturbance_feedback.h"
#include "aerial_phri/control/geofence.h"
#include "aerial_phri/control/loss_of_control_monitor.h"
#include "aerial_phri/control/reference_limits.h"
#include "aerial_phri/control/wrench_controller.h"
#include "aerial_phri/interaction/hand_hold_detector.h"
#include "aerial_phri/interaction/haptic_renderer.h"
#include "aerial_phri/lockstep/input_limits.h"
#include "aerial_phri/lockstep/stamped_buffer.h"
#include "aerial_phri/trajectory/trajectory_point.h"
#include "controller_live_tuning.h"
#include "lockstep/lockstep_topic.h"
#include "multirotor_controller_params.h"

namespace aerial_phri {

class MultirotorController {
 public:
  /// kCrashed: loss of control (LossOfControlMonitor): rotors off, disarmed until an explicit
  /// takeoff. kGeofence: left the fence (Geofence): hold at the fence, then kLanding.
  enum class Mode { kDisarmed, kArmed, kLanding, kFailsafe, kBlind, kCrashed, kGeofence };

  /// nh: vehicle namespace (topics, robot_description), pnh: private parameters. Throws
  /// std::runtime_error naming the parameter for invalid settings, gains or vehicle model.
  MultirotorController(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  struct Reference {
    ros::Time stamp;
    TrajectoryPoint point;
  };
  struct Estimate {
    ros::Time stamp;
    Eigen::Vector3d force_B = Eigen::Vector3d::Zero();   // N, on the vehicle, at the CoM, body
    Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();  // N m, body
  };
  /// An input that may be a lockstep participant (reference source, wrench observer).
  struct Input {
    const char* name = "";
    bool lockstep = false;
    bool have = false;     // ever received
    ros::Time newest;      // stamp of the newest accepted message
    bool late = false;     // missed an answer: not awaited until it catches up
    double timeout = 0.1;  // s: silent for longer than this: not awaited
  };
  enum class StampVerdict { kOk, kFuture, kOld, kJumpBack };

  void onOdometry(const ros::MessageEvent<nav_msgs::Odometry const>& event);
  void onImu(const ros::MessageEvent<sensor_msgs::Imu const>& event);
  void onReference(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg);
  /// reference/nominal, kept only for ~nominal_fallback (validated as the reference is).
  void onNominal(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg);
  /// Inserts a reference stamped `stamp` by the lockstep input rules; false if dropped (out of order).
  bool insertReference(lockstep::StampedBuffer<TrajectoryPoint>* buffer, const ros::Time& stamp,
                       const TrajectoryPoint& point);
  void onEstimate(const geometry_msgs::WrenchStampedConstPtr& msg);
  // Haptic mode (multirotor_controller_haptic.cpp).
  void setupHaptic(ros::NodeHandle& pnh);
  /// Force mode: the environment's stiffness and damping within the linearised stability limit
  /// (force_mode_stability.h); throws naming the parameter.
  void checkForceModeLimit(ros::NodeHandle& pnh, const HapticRendererParams& hp);
  void onHapticWrench(const ros::MessageEvent<geometry_msgs::WrenchStamped const>& event);
  /// In haptic mode from ~haptic_start: loosens `point` to the measured pose and sets the law's
  /// compensation to render the haptic/wrench_desired stamped before `stamp` (zero if stale/bad).
  void applyHaptic(const ros::Time& stamp, const ControlState& x, TrajectoryPoint* point);
  void onWatchdog(const ros::TimerEvent& event);
  bool onTakeoff(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onLand(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);

  /// False (and counted, warned) if ~state_source is set and `publisher` is someone else.
  bool fromStateSource(const std::string& publisher, const char* topic);
  /// Classifies a state stamp against the clock and the newest state (see the file comment).
  StampVerdict checkStateStamp(const ros::Time& stamp, const char* topic);
  /// Waits (wall, clockWaitFor) until ros::Time::now() >= stamp - ~future_stamp_tolerance.
  bool clockReached(const ros::Time& stamp) const;
  /// Waits up to ~future_clock_wait (wall) until ros::Time::now() < before - ~time_jump_tolerance.
  bool clockWentBackFrom(const ros::Time& before) const;
  void resetAfterTimeJump(const ros::Time& from, const ros::Time& to);

  /// True if state `stamp` must wait for `in`'s answer to the last answered state.
  bool mustWaitFor(const Input& in, const ros::Time& stamp) const;
  bool mustWait(const ros::Time& stamp) const;
  /// The wait for the pending state ends without the answers: the missing inputs become late.
  void markMissingLate(const char* why);
  void tryPending();

  /// Computes and publishes the command for the state stamped `stamp`.
  void step(const ros::Time& stamp, const ControlState& x);
  /// The reference for state `stamp` (ReferenceLimits-accepted; stale -> hold; none -> here).
  TrajectoryPoint referenceFor(const ros::Time& stamp, const ControlState& x);
  /// The disturbance compensation for state `stamp` (zero if missing, stale or disabled).
  void applyDisturbanceFeedback(const ros::Time& stamp, const ControlState& x, double dt);
  /// Publishes `omega` stamped `stamp` and remembers it as the answer to that state.
  void answer(const ros::Time& stamp, const Eigen::VectorXd& omega);
  void publishCommand(const ros::Time& stamp, const Eigen::VectorXd& omega);
  /// Level attitude at the entry heading, descending from the entry position at descent_speed.
  TrajectoryPoint descentReference(const ros::Time& stamp) const;
  void enterDescent(Mode mode, const ros::Time& stamp, const ControlState& x, const char* why);
  void enterBlind(const ros::Time& now);
  void setMode(Mode mode, const std::string& why);
  Eigen::VectorXd holdCommand() const;
  /// True while the rotors are commanded (not disarmed, not crashed).
  bool armedMode() const { return mode_ != Mode::kDisarmed && mode_ != Mode::kCrashed; }
  /// Loss of control and geofence after the allocation for state `stamp` (dt since the last
  /// step): true if the step must answer zeros (crashed).
  bool checkSafety(const ros::Time& stamp, const ControlState& x, const TrajectoryPoint& point,
                   double dt);
  /// The geofence hold: the fence's hold position, level, the heading at the breach.
  TrajectoryPoint geofenceReference() const;
  /// ~realtime_priority: SCHED_FIFO for the thread that runs the first state callback.
  void applyRealtimeSettings();
  /// ~lock_memory: mlockall, at start-up (process-wide).
  void applyMemoryLock();
  /// Free-running: latency figures of each answered odometry; every 10 s (wall) a ROS_INFO and
  /// ~stats/... params (bench/realtime_latency.py reads them).
  void recordLatency(const ros::Time& stamp, const ros::WallTime& wall_in);
  void reportLatency();
  bool odometryStale(const ros::Time& stamp) const;

  ros::NodeHandle nh_;
  MultirotorControllerParams params_;
  VehicleParams model_;  // the controller's (possibly scaled) model
  std::unique_ptr<WrenchController> law_;
  std::unique_ptr<Allocator> allocator_;
  std::unique_ptr<ReferenceLimits> limits_;
  std::unique_ptr<ControllerLiveTuning> tuning_;  // dynamic_reconfigure (docs/live_tuning.md)
  std::unique_ptr<LossOfControlMonitor> monitor_;
  std::unique_ptr<Geofence> geofence_;
  double geofence_yaw_ = 0.0;      // rad: heading held at the fence
  bool realtime_applied_ = false;  // ~realtime_priority / ~lock_memory tried
  ros::NodeHandle pnh_;            // private: ~stats/...
  std::vector<double> reaction_s_, age_s_;  // free-running latency window, s
  uint64_t stats_states_ = 0;
  ros::WallTime stats_start_;
  LockstepSubscriber odometry_sub_, imu_sub_, reference_sub_, estimate_sub_;  // lockstep_topic.h
  // Haptic mode: the renderer, its input buffer (wrench on the hand; world or body frame).
  struct HapticWrench {
    ros::Time stamp;
    bool world = true;  // false: body frame
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  };
  std::unique_ptr<HapticRenderer> haptic_;
  LockstepSubscriber haptic_sub_;
  ros::Publisher haptic_mask_pub_;
  std::deque<HapticWrench> haptic_wrenches_;  // newest last
  Input haptic_in_;
  bool haptic_engaged_ = false, haptic_stale_ = false;
  // Is the hand holding? The accelerometer feels the hand's reaction (multirotor_controller_haptic.cpp).
  void onHapticImu(const sensor_msgs::ImuConstPtr& msg);
  LockstepSubscriber haptic_imu_sub_;
  std::deque<std::pair<ros::Time, Eigen::Vector3d>> haptic_imu_;  // specific force, m/s^2, body
  HandHoldDetector haptic_hold_;  // held / let go, with a dwell (~haptic_release_dwell)
  bool have_hand_force_ = false;
  Eigen::Vector3d hand_force_B_ = Eigen::Vector3d::Zero();     // N, on the vehicle, low-passed
  Eigen::Vector3d last_rendered_B_ = Eigen::Vector3d::Zero();  // N, force asked of the rotors last step
  Eigen::Vector3d haptic_hold_p_W_ = Eigen::Vector3d::Zero();  // released: hover here, level
  double haptic_hold_yaw_ = 0.0;
  std::string haptic_source_;  // ~haptic_source: the only publisher accepted (empty: any)
  uint64_t haptic_foreign_ = 0;
  ros::Time haptic_imu_stamp_;  // the IMU sample the hand force estimate last used
  Eigen::Vector3d rotor_force_lag_B_ = Eigen::Vector3d::Zero();  // N: the law's force through the motor lag
  LockstepPublisher<aerial_phri::RotorSpeeds> command_pub_;  // the lockstep answer (lockstep_topic.h)
  ros::Publisher status_pub_, state_pub_, attitude_pub_;  // state_pub_: controller/state (stamped)
  ros::ServiceServer takeoff_srv_, land_srv_;
  ros::Timer watchdog_;
  std::string base_frame_;  // "<ns>/base_link"
  double estimate_max_force_ = 0.0, estimate_max_torque_ = 0.0;

  Mode mode_ = Mode::kDisarmed;
  // Accepted references and reference/nominal (~nominal_fallback), a few periods deep; the
  // time-jump tolerance is set from ~time_jump_tolerance at start-up.
  static constexpr size_t kReferenceDepth = lockstep::kControllerInputDepth;
  lockstep::StampedBuffer<TrajectoryPoint> references_{kReferenceDepth}, nominals_{kReferenceDepth};
  LockstepSubscriber nominal_sub_;    // not awaited (see ~nominal_fallback)
  bool flying_nominal_ = false;       // reference stale, reference/nominal fresh: flying it
  std::deque<Estimate> estimates_;    // newest last
  Input reference_in_, estimate_in_;
  bool reference_stale_ = false;  // holding because the reference is stale
  bool estimate_stale_ = false;
  // Shaping state of the compensation (force world, torque body).
  DisturbanceFeedback feedback_;  // shapes wrench/estimate (~disturbance_feedback_shaping/)
  // Lockstep bookkeeping.
  bool have_answer_ = false;
  ros::Time answered_stamp_;
  Eigen::VectorXd answered_command_;
  bool have_step_ = false;
  ros::Time step_stamp_;  // last stamp the law was updated with (dt = t_k - this)
  Eigen::VectorXd last_safe_command_;
  bool pending_ = false;  // odometry waiting for the lockstep inputs' answers to t_{k-1}
  ros::Time pending_stamp_;
  ControlState pending_state_;
  // Latest measurements.
  bool have_state_ = false;  // newest accepted odometry or IMU stamp
  ros::Time state_stamp_;
  bool have_odometry_ = false;
  ros::Time odometry_stamp_;
  ControlState odometry_state_;
  bool have_imu_ = false;
  ros::Time imu_stamp_;
  // Ignored messages, by reason (printed with the warnings).
  uint64_t foreign_states_ = 0, future_states_ = 0, old_states_ = 0, frame_rejects_ = 0;
  uint64_t stale_states_ = 0;  // free-running: older than ~max_state_age on arrival
  uint64_t time_jumps_ = 0;
  // Dead reckoning from the IMU in the failsafe: m and m/s, world.
  Eigen::Vector3d p_est_W_ = Eigen::Vector3d::Zero(), v_est_W_ = Eigen::Vector3d::Zero();
  // Descent (land, failsafe): where and when it started.
  ros::Time descent_start_;
  Eigen::Vector3d descent_origin_W_ = Eigen::Vector3d::Zero();
  double descent_yaw_ = 0.0;
  // Blind failsafe: when it started, what it commands.
  ros::Time blind_start_;
  Eigen::VectorXd blind_command_;
  double blind_thrust_ = 0.0;  // N, body z
  double blind_yaw_ = 0.0;
  // Hover thrust learnt while armed (low-pass of the law's body-z force, N): what the rotors
  // must produce against the true weight, whatever the model's mass error.
  double hover_thrust_ = 0.0;
  bool have_hover_thrust_ = false;
  // ... and the trim torque (N m, body): what the rotors produce in steady flight against
  // everything the model does not know (rotor tolerances, CoM offset), held in the blind failsafe.
  Eigen::Vector3d hover_torque_B_ = Eigen::Vector3d::Zero();
};

}  // namespace aerial_phri
