// multirotor_sim: set-up of publishers and subscriptions, and the lockstep loop (docs/conventions.md
// "Timing and lockstep"). Parameters: multirotor_sim_params.cpp; callbacks:
// multirotor_sim_inputs.cpp; messages and statistics: multirotor_sim_messages.cpp.
#include "multirotor_sim.h"

#include <time.h>

#include <algorithm>
#include <string>
#include <thread>

#include <std_msgs/String.h>
#include <std_msgs/UInt64.h>

#include "lockstep/inline_executor.h"
#include "common/log_throttle.h"

namespace aerial_phri {

namespace {
// Inline: the longest the loop blocks on its own queue before it looks at the participant
// nodelets' queues again (they get messages from other processes, service calls, timers).
const ros::WallDuration kInlinePoll(0.0005);
}  // namespace

}  // namespace aerial_phri

namespace ros {
// roscpp's queue of its own subscriptions (/clock with use_sim_time), serviced by its internal
// thread. Exported by libroscpp (src/libros/init.cpp) but not declared in an installed header.
CallbackQueuePtr getInternalCallbackQueue();
}  // namespace ros

namespace aerial_phri {
namespace {

// Inline: the longest the loop waits for roscpp to apply the /clock it just published.
constexpr double kClockWaitS = 0.05;

double cpuSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

MultirotorSim::MultirotorSim(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  own_node_ = ros::this_node::getName();
  nh_.setCallbackQueue(&queue_);
  pnh_.setCallbackQueue(&queue_);
  readParams();
  world_ = std::make_unique<sim::OdeWorld>(world_params_);
  for (const auto& c : configs_) world_->addVehicle(c);
  setupIo();
}

void MultirotorSim::setupIo() {
  io_.resize(configs_.size());
  for (size_t i = 0; i < configs_.size(); ++i) {
    VehicleIo& io = io_[i];
    const sim::SimVehicleConfig& c = configs_[i];
    io.name = c.name;
    io.commands = sim::RotorCommandQueue(static_cast<size_t>(max_queued_commands_), command_timeout_ns_);
    ros::NodeHandle vnh(nh_, c.name);
    // <ns>/base_link of the resolved vehicle namespace (without its leading /), as the controller and
    // the observer derive theirs: under ROS_NAMESPACE=lab the vehicle hex is lab/hex/base_link.
    io.frame = vnh.getNamespace().substr(vnh.getNamespace().find_first_not_of('/')) + "/base_link";
    io.odom = LockstepPublisher<nav_msgs::Odometry>(vnh, "odometry", 10);
    io.imu = LockstepPublisher<sensor_msgs::Imu>(vnh, "imu", 10);
    io.measured = LockstepPublisher<aerial_phri::RotorSpeeds>(vnh, "motor_speed/measured", 10);
    io.joints = LockstepPublisher<sensor_msgs::JointState>(vnh, "joint_states", 10);
    io.wrench = LockstepPublisher<geometry_msgs::WrenchStamped>(vnh, "wrench/true", 10);
    io.hand_wrench = LockstepPublisher<geometry_msgs::WrenchStamped>(vnh, "hand/wrench", 10);
    const int vi = static_cast<int>(i);
    io.reject_push = rejectIndex(c.name + "/push");
    io.reject_hand = rejectIndex(c.name + "/hand/pose");
    io.push = vnh.subscribe<aerial_phri::Push>(
        "push", 20,
        boost::function<void(const ros::MessageEvent<aerial_phri::Push const>&)>(
            [this, vi](const ros::MessageEvent<aerial_phri::Push const>& e) { onPush(vi, e); }),
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    world_->pushes(vi).setContactStroke(push_limits_[i].contact_stroke);
    // What acts, and from when (plots shade it; push_teleop shows it), and the limits a tool
    // bounds its pushes by.
    io.push_applied = vnh.advertise<aerial_phri::AppliedPush>("push/applied", 100);
    const sim::PushLimits& pl = push_limits_[i];
    vnh.setParam("push/limits/max_force", pl.max_force);
    vnh.setParam("push/limits/max_torque", pl.max_torque);
    vnh.setParam("push/limits/max_point", pl.max_point);
    vnh.setParam("push/limits/max_duration", pl.max_duration);
    vnh.setParam("push/limits/contact_stroke", pl.contact_stroke);
    io.hand_pose = vnh.subscribe<geometry_msgs::PoseStamped>(
        "hand/pose", 20, [this, vi](const geometry_msgs::PoseStampedConstPtr& m) { onHandPose(vi, m); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    io.noise = std::make_unique<sim::SensorNoise>(c.noise, i);
    for (const Rotor& r : c.params.rotors) io.joint_names.push_back(r.joint);
  }
  using CommandEvent = ros::MessageEvent<aerial_phri::RotorSpeeds const>;
  using AnswerEvent = ros::MessageEvent<AnyStamped const>;
  auto subscribeCommand = [this](ros::NodeHandle& vnh, int pi) {
    return LockstepSubscriber::subscribe<aerial_phri::RotorSpeeds>(
        vnh, "motor_speed/command", 10,
        boost::function<void(const CommandEvent&)>([this, pi](const CommandEvent& e) { onCommand(pi, e); }),
        ros::TransportHints().tcpNoDelay());
  };
  for (size_t k = 0; k < participants_.size(); ++k) {
    Participant& p = participants_[k];
    ros::NodeHandle vnh(nh_, configs_[p.vehicle].name);
    const int pi = static_cast<int>(k);
    p.reject_index = rejectIndex(configs_[p.vehicle].name + "/" + p.topic);
    if (p.topic == "motor_speed/command") {
      io_[p.vehicle].has_command_participant = true;
      p.sub = subscribeCommand(vnh, pi);
    } else if (p.topic == "hand/pose") {  // the hand's answer is its pose (onHandAnswer)
      io_[p.vehicle].hand_participant = pi;
      using HandEvent = ros::MessageEvent<geometry_msgs::PoseStamped const>;
      p.sub = LockstepSubscriber::subscribe<geometry_msgs::PoseStamped>(
          vnh, p.topic, 10, boost::function<void(const HandEvent&)>([this, pi](const HandEvent& e) { onHandAnswer(pi, e); }),
          ros::TransportHints().tcpNoDelay());
    } else {
      p.sub = LockstepSubscriber::subscribe<AnyStamped>(
          vnh, p.topic, 10, boost::function<void(const AnswerEvent&)>([this, pi](const AnswerEvent& e) { onAnyAnswer(pi, e); }),
          ros::TransportHints().tcpNoDelay());
    }
  }
  // Vehicles without a command participant still take (validated) commands from anyone
  // (real-time use, rostopic pub).
  for (size_t i = 0; i < io_.size(); ++i) {
    if (io_[i].has_command_participant) continue;
    ros::NodeHandle vnh(nh_, configs_[i].name);
    Participant p;
    p.name = "(anyone)";
    p.topic = "motor_speed/command";
    p.vehicle = static_cast<int>(i);
    p.barrier_index = -1;  // not awaited
    p.reject_index = rejectIndex(configs_[i].name + "/" + p.topic);
    const int pi = static_cast<int>(participants_.size());
    participants_.push_back(p);
    participants_.back().sub = subscribeCommand(vnh, pi);
  }
  ros::NodeHandle root("/");
  root.setCallbackQueue(&queue_);
  clock_pub_ = root.advertise<rosgraph_msgs::Clock>("/clock", 10);
  timeouts_pub_ = root.advertise<std_msgs::UInt64>("/sim/lockstep_timeouts", 1, true);
  rejected_pub_ = root.advertise<std_msgs::UInt64>("/sim/rejected_messages", 1, true);
  rejected_by_topic_pub_ = root.advertise<std_msgs::String>("/sim/rejected_messages/by_topic", 1, true);
  tf_pub_ = root.advertise<tf2_msgs::TFMessage>("/tf", 100);
  std_msgs::UInt64 zero;
  timeouts_pub_.publish(zero);
  publishRejected();
}

void MultirotorSim::serviceFor(ros::WallDuration max_wait) {
  if (!inline_claimed_) {
    queue_.callAvailable(max_wait);
    return;
  }
  InlineExecutor& ex = InlineExecutor::instance();
  if (lockstep_ && barrier_.stamp() >= 0) syncClock(barrier_.stamp());
  int ran = ex.serviceAvailable();
  if (!queue_.isEmpty()) {
    queue_.callAvailable();
    ++ran;
  }
  if (ran == 0 && max_wait > ros::WallDuration(0)) queue_.callAvailable(std::min(max_wait, kInlinePoll));
}

void MultirotorSim::syncClock(int64_t t) {
  // roscpp applies /clock on its internal thread (use_sim_time); participants run here would wait
  // for that thread to wake up (multirotor_controller_clock.h). In a period without /clock the
  // loop sets the process clock itself. In a period with /clock it has roscpp's own callback apply
  // it: set here directly, it would later be set back to that value by the late internal thread
  // while a later state is being answered.
  if (!ros::Time::isSimTime()) return;
  const ros::Time stamp = ros::Time().fromNSec(static_cast<uint64_t>(t));
  if (ros::Time::now() >= stamp) return;
  if (clock_published_) {
    ++clock_waits_;
    const ros::WallTime wait_start = ros::WallTime::now(), until = wait_start + ros::WallDuration(kClockWaitS);
    // Apply it here rather than wait for that thread to wake up (it may already have taken it:
    // then it is applying it now and the wait below is short).
    ros::getInternalCallbackQueue()->callAvailable();
    while (ros::Time::now() < stamp && ros::WallTime::now() < until && ros::ok()) std::this_thread::yield();
    clock_wait_s_ += (ros::WallTime::now() - wait_start).toSec();
    if (ros::Time::now() >= stamp) return;
  }
  ros::Time::setNow(stamp);
  ++clock_sets_;
}

int MultirotorSim::rejectIndex(const std::string& key) {
  for (size_t i = 0; i < rejects_.size(); ++i)
    if (rejects_[i].key == key) return static_cast<int>(i);
  rejects_.push_back(RejectCount{key, {}});
  return static_cast<int>(rejects_.size()) - 1;
}

void MultirotorSim::stepPeriod() {
  world_->resetExternalMean();  // wrench/true of t_{k+1}: mean over [t_k, t_{k+1})
  for (int k = 0; k < steps_per_period_; ++k) {
    const int64_t t = world_->timeNs();
    for (size_t i = 0; i < io_.size(); ++i) {
      VehicleIo& io = io_[i];
      if (io.commands.popDue(t, &omega_due_)) {
        world_->setRotorCommand(static_cast<int>(i), omega_due_);
      } else if (!io.command_timed_out && io.commands.timedOut(t)) {
        io.command_timed_out = true;
        const int n = configs_[i].params.n();
        world_->setRotorCommand(static_cast<int>(i), Eigen::VectorXd::Constant(n, command_timeout_speed_));
        AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/motor_speed/command: no valid command for %.3f s "
                                  "(~command_timeout) at t = %.3f s: rotors to %g rad/s (~command_timeout_speed)",
                                  io.name.c_str(), 1e-9 * command_timeout_ns_, 1e-9 * t, command_timeout_speed_);
      }
    }
    world_->step();
  }
}

bool MultirotorSim::onTimeout(int64_t t) {
  ++timeouts_;
  std_msgs::UInt64 c;
  c.data = timeouts_;
  timeouts_pub_.publish(c);
  barrier_.recordTimeout();
  std::string missing;
  for (const Participant& p : participants_)
    if (p.barrier_index >= 0 && !barrier_.answered(p.barrier_index) && !barrier_.dropped(p.barrier_index))
      missing += " " + io_[p.vehicle].name + "/" + p.name + " (" + p.topic + ")";
  AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: lockstep timeout %lu at t = %.3f s, no answer from:%s",
                            static_cast<unsigned long>(timeouts_), 1e-9 * t, missing.c_str());
  for (const Participant& p : participants_) {
    const int b = p.barrier_index;
    if (b < 0 || barrier_.dropped(b) || barrier_.missed(b) < max_missed_answers_ || !p.required) continue;
    ROS_ERROR("multirotor_sim: lockstep participant %s/%s (%s) missed %d answers: stopping (t = %.3f s)",
              io_[p.vehicle].name.c_str(), p.name.c_str(), p.topic.c_str(), barrier_.missed(b), 1e-9 * t);
    return false;
  }
  for (const Participant& p : participants_) {
    const int b = p.barrier_index;
    if (b < 0 || barrier_.dropped(b) || barrier_.missed(b) < max_missed_answers_) continue;
    ROS_WARN("multirotor_sim: optional lockstep participant %s/%s (%s) missed %d answers: dropped at t = %.3f s, the "
             "run goes on without it (its later messages are ignored)",
             io_[p.vehicle].name.c_str(), p.name.c_str(), p.topic.c_str(), barrier_.missed(b), 1e-9 * t);
    barrier_.drop(b);
  }
  return true;
}

void MultirotorSim::waitForPace(int64_t t) {
  // Still lockstep: every state was answered before this wait, so a slow machine only makes the
  // run slower, never loses a state (the participants' clock waits do not matter either: the
  // state they answer next is published only after this wait, with its /clock).
  const double start = ros::SteadyTime::now().toSec();
  const double due = pacer_->due(t, start);
  double now = start;
  while (now < due && ros::ok() && !stop_) {
    serviceFor(ros::WallDuration(std::min(due - now, 0.05)));
    now = ros::SteadyTime::now().toSec();
  }
  pace_wait_s_ += now - start;
  double factor = 0.0;
  if (!pacer_->report(t, now, &factor)) return;
  const double target = pacer_->params().target;
  if (pacer_->slow(factor))
    ROS_WARN("multirotor_sim: real-time factor %.2f (target %.2f, ~real_time_factor) is below %.0f %% of the target: "
             "the machine cannot keep up, the run goes slower than real time (paced lockstep: no state is lost, "
             "%lu re-anchors so far)", factor, target, 100.0 * pacer_->params().warn_below,
             static_cast<unsigned long>(pacer_->reanchors()));
  else
    ROS_INFO("multirotor_sim: real-time factor %.2f (target %.2f)", factor, target);
}

bool MultirotorSim::waitForParticipants() {
  ros::WallTime last_log = ros::WallTime::now();
  buildState();
  while (ros::ok() && !stop_) {
    std::string missing;
    for (const Participant& p : participants_) {
      if (p.barrier_index < 0 || !lockstep_) continue;
      if (p.sub.getNumPublishers() == 0) missing += " " + io_[p.vehicle].name + "/" + p.topic + " (" + p.name + ")";
    }
    for (size_t i = 0; i < io_.size(); ++i) {
      bool has = false;
      for (const Participant& p : participants_) has |= (p.vehicle == static_cast<int>(i) && p.barrier_index >= 0);
      if (lockstep_ && has && io_[i].odom.getNumSubscribers() == 0) missing += " subscriber of " + io_[i].name + "/odometry";
    }
    if (missing.empty()) break;
    if ((ros::WallTime::now() - last_log).toSec() > 2.0) {
      ROS_INFO("multirotor_sim: waiting for participants:%s", missing.c_str());
      last_log = ros::WallTime::now();
    }
    clock_pub_.publish(clock_msg_);
    serviceFor(ros::WallDuration(0.01));
  }
  // Let the connection handshakes finish both ways before the first state goes out.
  const ros::WallTime settle = ros::WallTime::now() + ros::WallDuration(lockstep_ && barrier_.size() ? 0.3 : 0.0);
  while (ros::ok() && !stop_ && ros::WallTime::now() < settle) serviceFor(ros::WallDuration(0.01));
  const std::string mode = !lockstep_ ? "free-running real time"
                           : pacer_ ? "paced lockstep (real-time factor " + std::to_string(real_time_factor_).substr(0, 5) + ")"
                                    : "lockstep (as fast as possible)";
  ROS_INFO("multirotor_sim: %zu vehicle(s), %d awaited participant(s), %s, control %.0f Hz, physics %.0f Hz, "
           "executor %s", io_.size(), barrier_.size(), mode.c_str(), control_rate_,
           control_rate_ * steps_per_period_,
           inline_claimed_ ? ("inline (" + std::to_string(InlineExecutor::instance().size()) +
                              " participant nodelet(s) of this process)").c_str()
                           : "threads");
  return ros::ok() && !stop_;
}

bool MultirotorSim::run() {
  if (executor_inline_) {
    inline_claimed_ = InlineExecutor::instance().claim("multirotor_sim " + pnh_.getNamespace());
    if (!inline_claimed_)
      ROS_WARN("multirotor_sim %s: ~executor inline: another simulator of this process runs its participants "
               "inline; this one uses threads", pnh_.getNamespace().c_str());
  }
  // However the loop ends, the participants go back to their own threads (services keep working).
  struct Release {
    bool& claimed;
    ~Release() {
      if (claimed) InlineExecutor::instance().release();
      claimed = false;
    }
  } release{inline_claimed_};
  if (!waitForParticipants()) return true;
  inline_members_ = inline_claimed_ && InlineExecutor::instance().size() > 0;
  const ros::WallTime wall_start = ros::WallTime::now();
  const double thread_cpu_start = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
  const double process_cpu_start = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
  const int64_t t_start = world_->timeNs();
  answer_latency_s_.reserve(1 << 16);
  if (pacer_) pacer_->start(ros::SteadyTime::now().toSec(), t_start);
  bool ok = true, finished = false;
  while (ros::ok() && !stop_) {
    const int64_t t = world_->timeNs();
    if (lockstep_) barrier_.open(t);
    const ros::WallTime build_start = ros::WallTime::now();
    buildState();
    build_s_ += (ros::WallTime::now() - build_start).toSec();
    const ros::WallTime publish_start = ros::WallTime::now();
    publishState();
    publish_s_ += (ros::WallTime::now() - publish_start).toSec();
    if (lockstep_ && barrier_.active() > 0) {
      const ros::WallTime published = odom_published_;
      ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s_);
      while (!barrier_.complete() && ros::ok() && !stop_) {
        const ros::WallTime now = ros::WallTime::now();
        if (now >= deadline) {
          if (!onTimeout(t)) {
            ok = false;
            break;
          }
          if (barrier_.complete()) break;  // the only missing participants were dropped
          publishState();  // the same messages again; participants answer idempotently
          deadline = ros::WallTime::now() + ros::WallDuration(timeout_s_);
          continue;
        }
        serviceFor(std::min(deadline - now, ros::WallDuration(0.05)));
      }
      if (!ok || stop_ || !ros::ok()) break;
      if (answer_latency_s_.size() < answer_latency_s_.capacity())
        answer_latency_s_.push_back((ros::WallTime::now() - published).toSec());
    } else if (lockstep_) {
      serviceFor(ros::WallDuration(0));
    } else {
      const ros::WallTime due = wall_start + ros::WallDuration(1e-9 * static_cast<double>(t + period_ns_ - t_start));
      for (ros::WallTime now = ros::WallTime::now(); now < due && ros::ok() && !stop_; now = ros::WallTime::now())
        queue_.callAvailable(due - now);
    }
    if (pacer_) waitForPace(t + period_ns_);
    if (rejected_dirty_) publishRejected();
    const ros::WallTime step_start = ros::WallTime::now();
    stepPeriod();
    step_s_ += (ros::WallTime::now() - step_start).toSec();
    reportPushEvents();
    ++periods_;
    if (stop_after_ > 0.0 && 1e-9 * static_cast<double>(world_->timeNs() - t_start) >= stop_after_ - 1e-12) {
      finished = true;
      break;
    }
  }
  if (rejected_dirty_) publishRejected();
  thread_cpu_s_ = cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - thread_cpu_start;
  process_cpu_s_ = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - process_cpu_start;
  if (!ok || finished) writeStats((ros::WallTime::now() - wall_start).toSec());
  return ok;
}

}  // namespace aerial_phri
