#pragma once
/**
 * @file multirotor_sim.h
 * @brief The multirotor_sim node/nodelet: a thin ROS wrapper around sim::OdeWorld that speaks the
 *        topic contract and the lockstep protocol of docs/conventions.md.
 *
 * Parameters (private, `~`; config/sim.yaml documents each with unit, range and default):
 *   control_rate, physics_rate, lockstep, real_time_factor, lockstep_timeout, max_missed_answers, command_delay,
 *   command_timeout, command_timeout_speed, max_queued_commands, gravity, noise, noise_seed,
 *   ground/..., push/..., stop_after, stats_file, and
 *   vehicles: list of {name, urdf, initial_position, initial_rpy, initial_velocity,
 *             initial_rotor_speeds, participants: [{name, topic, node, required}], hand: {...}}
 *
 * Per vehicle namespace `<name>/` out: odometry, imu, motor_speed/measured, joint_states,
 * wrench/true (mean external wrench over the period [t_{k-1}, t_k)), hand/wrench (while the hand
 * is engaged), push/applied (aerial_phri/AppliedPush: each push as it is applied, stamped with the
 * sim time it acts from); in: motor_speed/command, push, hand/pose. Parameters set per vehicle:
 * <name>/push/limits/{max_force, max_torque, max_point, max_duration, contact_stroke} (its
 * limits, for tools such as push_teleop). Global: /clock, /tf, /sim/lockstep_timeouts and
 * /sim/rejected_messages (std_msgs/UInt64, latched: totals),
 * /sim/rejected_messages/by_topic (std_msgs/String, latched: YAML counts per vehicle/topic).
 *
 * Lockstep: for t_k publish /clock then every vehicle's state, wait until every active
 * participant has answered with header.stamp == t_k (a participant answering on
 * motor_speed/command delivers the rotor command with it), then step physics to t_{k+1}. A
 * message answers only if it passes validation first: from the declared publisher node (when
 * `node` is given), content valid (commands: n finite speeds >= 0), stamp exactly the open t_k
 * (a zero stamp is t = 0, never "now"). Anything else is counted, warned (throttled, named) and
 * never applied. All subscriptions sit on one callback queue serviced by the loop thread itself,
 * so an answer wakes the loop directly (no extra thread hop) and the world needs no lock.
 *
 * Paced lockstep (`~real_time_factor` > 0, lockstep only): after each completed barrier the loop
 * also waits until the wall clock reaches the state's due time at that factor (RealTimePacer):
 * under load it runs slower (re-anchored, no catch-up burst), prints the achieved factor every
 * 5 s of wall time and warns below 0.9 of the target; it never loses a state (still lockstep).
 * 0 = as fast as the participants answer.
 *
 * Executor (`~executor`: inline | threads; default inline in lockstep, threads in real time;
 * docs/executor.md): inline, the loop thread claims the process's InlineExecutor and, after
 * publishing t_k, runs the callbacks of the participant nodelets of its own manager itself
 * (inline_executor.h) until the barrier is complete: no thread wake-up per participant and hop.
 * Participants in other processes answer as before. threads: they run on their own threads.
 *
 * Files: multirotor_sim.cpp (set-up and the lockstep loop), multirotor_sim_params.cpp (parameter
 * parsing and validation), multirotor_sim_inputs.cpp (command, answer, push and hand callbacks),
 * multirotor_sim_messages.cpp (state messages, statistics).
 */
#include <array>
#include <cmath>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <aerial_phri/AppliedPush.h>
#include <aerial_phri/Push.h>
#include <aerial_phri/RotorSpeeds.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>

#include "aerial_phri/sim/lockstep_barrier.h"
#include "aerial_phri/sim/ode_world.h"
#include "aerial_phri/sim/real_time_pacer.h"
#include "aerial_phri/sim/rotor_command_queue.h"
#include "lockstep/lockstep_topic.h"
#include "multirotor_sim_any_stamped.h"
#include "publisher_watch.h"

namespace aerial_phri {

inline int64_t secondsToNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

/// hand/pose in this frame: the hand holds nothing from its stamp (how a lockstep hand answers
/// while it does not hold the handle; a person may send it to let go at once).
constexpr const char* kHandReleasedFrame = "none";

/// Inline executor, all answers from this process: /clock every this many periods (multirotor_sim_messages.cpp).
constexpr uint64_t kInlineClockEvery = 25;  // 20 Hz of sim time at 500 Hz control

class MultirotorSim {
 public:
  /// Reads and validates all parameters; throws std::runtime_error naming the parameter.
  MultirotorSim(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);

  /// Runs the loop until ros::ok() is false, stop() is called or stop_after is reached. Returns
  /// false if the run was stopped by a fault (a required participant stopped answering).
  bool run();
  void stop() { stop_ = true; }

 private:
  /// Why a message was not applied (counted per vehicle and topic).
  enum Reject { kForeign = 0, kInvalid, kStamp, kDropped, kRejectKinds };
  struct RejectCount {
    std::string key;  // "<vehicle>/<topic>"
    std::array<uint64_t, kRejectKinds> count{};
  };
  struct Participant {
    std::string name, topic;
    std::string node;      // publisher node name as MessageEvent::getPublisherName(); "" = anyone
    bool required = true;
    int vehicle = 0;
    int barrier_index = -1;  // -1: not awaited (the "(anyone)" command subscription)
    int reject_index = 0;
    int64_t last_answer_ns = -1;  // stamp of the last counted answer (later copies: duplicates)
    LockstepSubscriber sub;
  };
  struct VehicleIo {
    std::string name, frame;  // frame: "<name>/base_link"
    // The state: lockstep topics (lockstep_topic.h), handed to this process's participants directly.
    LockstepPublisher<nav_msgs::Odometry> odom;
    LockstepPublisher<sensor_msgs::Imu> imu;
    LockstepPublisher<aerial_phri::RotorSpeeds> measured;
    LockstepPublisher<sensor_msgs::JointState> joints;
    LockstepPublisher<geometry_msgs::WrenchStamped> wrench, hand_wrench;
    ros::Subscriber push, hand_pose;
    ros::Publisher push_applied;  // push/applied: what acts, and from when (AppliedPush.msg)
    sim::RotorCommandQueue commands;
    bool command_timed_out = false;
    std::unique_ptr<sim::SensorNoise> noise;
    std::vector<std::string> joint_names;
    bool has_command_participant = false;
    int reject_push = 0, reject_hand = 0;
    int hand_participant = -1;  // index of the participant answering on hand/pose, -1: none
  };
  struct StateMsgs {
    nav_msgs::OdometryConstPtr odom;
    sensor_msgs::ImuConstPtr imu;
    aerial_phri::RotorSpeedsConstPtr measured;
    sensor_msgs::JointStateConstPtr joints;
    geometry_msgs::WrenchStampedConstPtr wrench, hand;
  };

  // multirotor_sim_params.cpp
  void readParams();
  // multirotor_sim.cpp
  void setupIo();
  bool waitForParticipants();
  void stepPeriod();
  /// Runs callbacks for at most max_wait of wall time: inline, the participant nodelets' and our
  /// own available ones without blocking, and only if none was there, blocks on our own queue (at
  /// most kInlinePoll, so the members are looked at again soon); threads: our own queue.
  void serviceFor(ros::WallDuration max_wait);
  /// Inline: ros::Time::now() is at least the open t_k before participants run here (roscpp
  /// applies /clock on its internal thread; participants wait for it, multirotor_controller_clock.h).
  void syncClock(int64_t t);
  /// Handles a lockstep timeout: counts misses, stops (required) or drops (optional) a
  /// participant that missed max_missed_answers in a row. Returns false if the run must stop.
  bool onTimeout(int64_t t);
  /// Paced lockstep: services callbacks until the wall clock reaches the due time of state t
  /// (RealTimePacer), then reports the achieved factor when a window closed.
  void waitForPace(int64_t t);
  int rejectIndex(const std::string& key);
  // multirotor_sim_inputs.cpp
  void onCommand(int participant, const ros::MessageEvent<aerial_phri::RotorSpeeds const>& ev);
  void onAnyAnswer(int participant, const ros::MessageEvent<AnyStamped const>& ev);
  /// Common checks of an answer after its content was validated: publisher node, dropped,
  /// stamp == open t_k. Returns 1 if it answers (counted), 0 if it is a duplicate of an answer
  /// already counted (ignored silently), -1 if rejected (counted and warned).
  int checkAnswer(Participant& p, const std::string& publisher, int64_t stamp_ns);
  /// A push from the publisher node of `ev` (its source: it replaces only that source's push).
  void onPush(int vehicle, const ros::MessageEvent<aerial_phri::Push const>& ev);
  /// Watches `source`, the publisher of a held push on vehicle vi's push topic (push_watch_).
  void watchPushSource(int vehicle, const std::string& source);
  /// A held push lasts while its publisher runs: the source of a held push is watched (push_watch_);
  /// once gone, its held pushes end at the sim time of the open period (PushSchedule::letGo). Runs
  /// on the loop thread (posted to queue_ by the watch's thread).
  void onPublisherGone(const std::string& topic, const std::string& node, const std::string& why);
  /// Tells the user about pushes that stopped acting (beyond the contact stroke), after a period.
  void reportPushEvents();
  /// Publishes on <vehicle>/push/applied (AppliedPush.msg).
  void publishApplied(int vehicle, const std::string& source, const char* event, const std::string& frame,
                      const aerial_phri::Push* push, int64_t from_ns, int64_t end_ns);
  void onHandPose(int vehicle, const geometry_msgs::PoseStampedConstPtr& msg);
  /// The hand participant's answer (its pose); see onHandPose for anyone else's.
  void onHandAnswer(int participant, const ros::MessageEvent<geometry_msgs::PoseStamped const>& ev);
  /// Validates a hand pose (counted and warned if bad): nullptr if it is good; *released: it is the
  /// "holds nothing" pose (frame kHandReleasedFrame).
  const char* checkHandPose(int vehicle, const geometry_msgs::PoseStamped& msg, bool* released);
  /// Outside lockstep: a pose applies from max(stamp, now) (zero: now); stamped more than a period
  /// ahead of sim time (the wall clock?), now, with a warning. Returns true (kept for a future rule).
  bool handApplyTime(int vehicle, const ros::Time& stamp, const std::string& publisher, int64_t* apply_ns);
  /// Buffers it in the vehicle's hand coupling, applied from apply_ns (sim::HandCoupling).
  void applyHandPose(int vehicle, const geometry_msgs::PoseStamped& msg, bool released, int64_t apply_ns);
  void reject(int index, Reject why);
  int64_t stampToNs(const ros::Time& t) const;
  // multirotor_sim_messages.cpp
  /// Builds the messages for the current t_k (noise drawn once per t_k); publishState() sends
  /// them, again unchanged on a timeout republish.
  void buildState();
  void publishState();
  void publishRejected();
  std::string rejectedYaml() const;
  void writeStats(double wall_s);

  ros::NodeHandle nh_, pnh_;
  ros::CallbackQueue queue_;
  /// Watches the publishers of held pushes (declared after queue_: stops before it goes).
  std::unique_ptr<PublisherWatch> push_watch_;
  std::unique_ptr<sim::OdeWorld> world_;
  sim::WorldParams world_params_;
  /// Per vehicle: push limits and contact stroke (vehicles[i]/push/..., else derived from the
  /// vehicle with ~push/max_force_per_weight and ~push/max_torque_per_authority).
  std::vector<sim::PushLimits> push_limits_;
  std::vector<std::string> push_limits_where_;  // parameter prefix naming each vehicle's limits
  sim::PushLimitRatios push_ratios_;
  std::vector<double> push_warned_wall_;  // per vehicle: wall time of the last beyond-stroke warning
  std::vector<sim::SimVehicleConfig> configs_;
  std::vector<VehicleIo> io_;
  std::vector<Participant> participants_;
  sim::LockstepBarrier barrier_;
  std::vector<StateMsgs> state_msgs_;
  rosgraph_msgs::ClockPtr clock_msg_;
  tf2_msgs::TFMessageConstPtr tf_msg_;
  ros::Publisher clock_pub_, timeouts_pub_, tf_pub_, rejected_pub_, rejected_by_topic_pub_;

  double control_rate_ = 500.0;
  int64_t period_ns_ = 2000000;
  int steps_per_period_ = 2;
  bool lockstep_ = true;
  // Paced lockstep (~real_time_factor > 0): the loop also waits for the wall clock.
  double real_time_factor_ = 0.0;
  std::unique_ptr<sim::RealTimePacer> pacer_;
  double pace_wait_s_ = 0.0;  // wall time spent waiting for the pace
  bool executor_inline_ = false;  // ~executor asked for inline
  bool inline_claimed_ = false;   // ... and this loop thread holds the process's InlineExecutor
  // Inline, while every answer came from this process (its participants read the clock we set):
  // /clock goes out only every kInlineClockEvery periods, for tools and other processes.
  bool external_answers_ = false;
  bool inline_members_ = false;  // inline, and participant nodelets of this process joined (run start)
  bool clock_published_ = false;  // publishState() sent /clock for the open t_k
  std::string own_node_;
  double timeout_s_ = 1.0;
  int max_missed_answers_ = 3;
  int64_t command_delay_ns_ = 2000000;
  int64_t command_timeout_ns_ = 200000000;
  double command_timeout_speed_ = 0.0;
  int max_queued_commands_ = 1000;
  bool noise_ = true;
  double stop_after_ = 0.0;
  std::string stats_file_;
  uint64_t timeouts_ = 0;
  std::atomic<bool> stop_{false};

  Eigen::VectorXd omega_due_;  // scratch for the command due at a physics step
  std::vector<RejectCount> rejects_;
  uint64_t rejected_total_ = 0;
  bool rejected_dirty_ = false;

  // Benchmark statistics: wall time from publishing the first odometry of t_k to the last answer
  // (the lockstep round trip: state hop out, answer hop back).
  ros::WallTime odom_published_;
  std::vector<double> answer_latency_s_;
  uint64_t periods_ = 0;
  uint64_t clock_sets_ = 0;   // inline: periods the loop set the process clock itself
  uint64_t clock_waits_ = 0;  // inline: periods it waited for roscpp to apply our /clock
  double clock_wait_s_ = 0.0;  // ... and the wall time it waited
  double build_s_ = 0.0, step_s_ = 0.0;  // wall time building state messages / stepping physics
  double publish_s_ = 0.0;                // wall time publishing them (all subscribers, all transports)
  // CPU time over the run (load-independent figures): this loop thread (inline: it also runs the
  // manager's participants) and the whole process.
  double thread_cpu_s_ = 0.0, process_cpu_s_ = 0.0;
};

}  // namespace aerial_phri
