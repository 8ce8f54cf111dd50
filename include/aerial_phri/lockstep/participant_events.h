#pragma once
/**
 * @file participant_events.h
 * @brief What a core participant has to say (warnings, mode changes, refusals), for its host to
 *        log: a node as (throttled) ROS_INFO/WARN/ERROR, the batch runner counts or drops them,
 *        Python returns them. The core never prints.
 *
 * `key` names the condition (e.g. "reference_stale"), so a host can throttle one condition
 * without hiding another; `text` is the whole message, numbers and parameter names included.
 */
#include <string>
#include <utility>
#include <vector>

namespace aerial_phri {
namespace lockstep {

struct ParticipantEvent {
  enum class Level { kInfo, kWarn, kError };
  Level level = Level::kInfo;
  std::string key;   ///< the condition, stable (throttle key)
  std::string text;  ///< the message
  bool throttle = true;  ///< false: a one-off (mode change, refusal) the host must not throttle
};

/// A participant's outbox: filled while it handles an input or answers a state, drained by the host.
class ParticipantEvents {
 public:
  void info(std::string key, std::string text, bool throttle = false) {
    add(ParticipantEvent::Level::kInfo, std::move(key), std::move(text), throttle);
  }
  void warn(std::string key, std::string text, bool throttle = true) {
    add(ParticipantEvent::Level::kWarn, std::move(key), std::move(text), throttle);
  }
  void error(std::string key, std::string text, bool throttle = false) {
    add(ParticipantEvent::Level::kError, std::move(key), std::move(text), throttle);
  }
  /// Everything since the last take(), oldest first.
  std::vector<ParticipantEvent> take() {
    std::vector<ParticipantEvent> out;
    out.swap(events_);
    return out;
  }
  bool empty() const { return events_.empty(); }

 private:
  void add(ParticipantEvent::Level l, std::string key, std::string text, bool throttle) {
    // A host that never drains (a batch run) must not grow without bound: keep the newest.
    if (events_.size() >= kMaxPending) events_.erase(events_.begin());
    events_.push_back(ParticipantEvent{l, std::move(key), std::move(text), throttle});
  }
  static constexpr size_t kMaxPending = 256;
  std::vector<ParticipantEvent> events_;
};

}  // namespace lockstep
}  // namespace aerial_phri
