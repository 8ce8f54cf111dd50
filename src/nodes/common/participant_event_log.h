#pragma once
/**
 * @file participant_event_log.h
 * @brief A node's log of its core participant's events (aerial_phri/lockstep/participant_events.h):
 *        info / warn / error as ROS_INFO / WARN / ERROR ("<prefix>: <text>" when a prefix is set),
 *        the throttled ones at most once per period of wall time per key (log_throttle.h: the
 *        first always prints), a key's period settable (setPeriod).
 */
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <ros/console.h>

#include "aerial_phri/lockstep/participant_events.h"
#include "common/log_throttle.h"

namespace aerial_phri {

class ParticipantEventLog {
 public:
  explicit ParticipantEventLog(double period_s = 1.0) : period_s_(period_s) {}
  /// Put before every message ("admittance /hex"), e.g. the node and its vehicle.
  void setPrefix(std::string prefix) { prefix_ = std::move(prefix); }
  /// The throttle period of one key, s of wall time (others: the constructor's).
  void setPeriod(const std::string& key, double period_s) { periods_[key] = period_s; }
  /// Logs and clears everything in `events`.
  void drain(lockstep::ParticipantEvents& events) {
    if (events.empty()) return;
    for (const lockstep::ParticipantEvent& e : events.take()) {
      uint64_t suppressed = 0;
      if (e.throttle && !throttle(e.key).allow(period(e.key), &suppressed)) continue;
      const std::string line = prefix_.empty() ? e.text : prefix_ + ": " + e.text;
      const char* text = line.c_str();
      switch (e.level) {
        case lockstep::ParticipantEvent::Level::kInfo:
          if (suppressed) ROS_INFO("(%lu similar messages suppressed)", static_cast<unsigned long>(suppressed));
          ROS_INFO("%s", text);
          break;
        case lockstep::ParticipantEvent::Level::kWarn:
          if (suppressed) ROS_WARN("(%lu similar messages suppressed)", static_cast<unsigned long>(suppressed));
          ROS_WARN("%s", text);
          break;
        case lockstep::ParticipantEvent::Level::kError:
          if (suppressed) ROS_ERROR("(%lu similar messages suppressed)", static_cast<unsigned long>(suppressed));
          ROS_ERROR("%s", text);
          break;
      }
    }
  }

 private:
  LogThrottle& throttle(const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::unique_ptr<LogThrottle>& t = throttles_[key];
    if (!t) t.reset(new LogThrottle());
    return *t;
  }
  double period(const std::string& key) const {
    auto it = periods_.find(key);
    return it == periods_.end() ? period_s_ : it->second;
  }
  double period_s_;
  std::string prefix_;
  std::map<std::string, double> periods_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<LogThrottle>> throttles_;
};

}  // namespace aerial_phri
