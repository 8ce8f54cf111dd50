// multirotor_controller: the takeoff / land services, the watchdog timer that drives the
// participant's blind failsafe, free-running latency figures and the real-time settings.
#include "multirotor_controller.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <thread>
#include <utility>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

namespace aerial_phri {

bool MultirotorController::onTakeoff(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  const lockstep::ControllerReply r = core_->takeoff();
  flush();
  res.success = r.success;
  res.message = r.message;
  return true;
}

bool MultirotorController::onLand(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  const lockstep::ControllerReply r = core_->land();
  flush();
  res.success = r.success;
  res.message = r.message;
  return true;
}

void MultirotorController::onWatchdog(const ros::TimerEvent&) {
  if (!params_.lockstep) reportLatency();
  const ros::Time now = ros::Time::now();
  Eigen::VectorXd omega;
  const bool due = core_->tick(static_cast<int64_t>(now.toNSec()), &omega);
  flush();
  // Not an answer to a state (none came): the barrier never sees it (multirotor_controller.h).
  if (due) publishCommand(now, omega);
}

void MultirotorController::applyMemoryLock() {
  // No page fault on the control path: every page now and later stays in RAM (process-wide).
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
    ROS_INFO("multirotor_controller: ~lock_memory: memory locked (mlockall)");
  else
    ROS_WARN("multirotor_controller: ~lock_memory: mlockall failed: %s (%s): memory not locked "
             "(needs CAP_IPC_LOCK or `ulimit -l unlimited`)", std::strerror(errno),
             errno == EPERM || errno == ENOMEM ? "not permitted" : "error");
}

void MultirotorController::applyRealtimeSettings() {
  realtime_applied_ = true;
  if (params_.realtime_priority > 0) {
    // The thread that runs the state callbacks (the node's spinner; a nodelet manager's worker).
    sched_param sp{};
    sp.sched_priority = params_.realtime_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0)
      ROS_INFO("multirotor_controller: ~realtime_priority: control thread SCHED_FIFO priority %d",
               params_.realtime_priority);
    else
      ROS_WARN("multirotor_controller: ~realtime_priority %d: pthread_setschedparam(SCHED_FIFO) "
               "failed: %s (%s): normal priority (needs CAP_SYS_NICE or an rtprio limit, e.g. "
               "`ulimit -r 99`)", params_.realtime_priority, std::strerror(rc),
               rc == EPERM ? "EPERM, not permitted" : "error");
  }
}

void MultirotorController::recordLatency(const ros::Time& stamp, const ros::WallTime& wall_in) {
  // Free-running only (wall-clock figures never enter a lockstep run): the reaction (odometry
  // callback entry -> command published, wall) and the state's age on arrival (ROS time).
  ++stats_states_;
  if (reaction_s_.size() < 100000) {
    reaction_s_.push_back((ros::WallTime::now() - wall_in).toSec());
    age_s_.push_back((ros::Time::now() - stamp).toSec());
  }
}

void MultirotorController::reportLatency() {
  const ros::WallTime now = ros::WallTime::now();
  if (stats_start_.isZero()) stats_start_ = now;
  if ((now - stats_start_).toSec() < 10.0 || reaction_s_.empty()) return;
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
  };
  const double r50 = pct(reaction_s_, 0.5), r99 = pct(reaction_s_, 0.99), rmax = pct(reaction_s_, 1.0);
  const double a50 = pct(age_s_, 0.5), a99 = pct(age_s_, 0.99), amax = pct(age_s_, 1.0);
  ROS_INFO("multirotor_controller: free-running, last %.1f s: %lu states answered; state -> "
           "command (callback to publish) p50 %.3f ms, p99 %.3f ms, max %.3f ms; state age on "
           "arrival p50 %.3f ms, p99 %.3f ms, max %.3f ms; %lu stale, %lu future states in total",
           (now - stats_start_).toSec(), static_cast<unsigned long>(stats_states_), 1e3 * r50,
           1e3 * r99, 1e3 * rmax, 1e3 * a50, 1e3 * a99, 1e3 * amax,
           static_cast<unsigned long>(stale_states_), static_cast<unsigned long>(future_states_));
  // For bench/realtime_latency.py: ~stats/... (ms, counts) of the last window. On a thread of its
  // own: a parameter call is a round trip to the master (a Python process, slow under load),
  // which must never hold up the control path (seen: 0.2 s without commands).
  const std::vector<std::pair<std::string, double>> values = {
      {"window_s", (now - stats_start_).toSec()}, {"states", static_cast<double>(stats_states_)},
      {"reaction_p50_ms", 1e3 * r50}, {"reaction_p99_ms", 1e3 * r99}, {"reaction_max_ms", 1e3 * rmax},
      {"age_p50_ms", 1e3 * a50}, {"age_p99_ms", 1e3 * a99}, {"age_max_ms", 1e3 * amax}};
  ros::NodeHandle pnh = pnh_;
  std::thread([pnh, values]() mutable {
    for (const auto& kv : values) pnh.setParam("stats/" + kv.first, kv.second);
  }).detach();
  stats_start_ = now;
  stats_states_ = 0;
  reaction_s_.clear();
  age_s_.clear();
}

}  // namespace aerial_phri
