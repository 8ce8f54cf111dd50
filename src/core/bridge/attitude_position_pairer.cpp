// ATTITUDE_QUATERNION + LOCAL_POSITION_NED paired by board time (see attitude_position_pairer.h).
#include "aerial_phri/bridge/attitude_position_pairer.h"

#include <cstdlib>
#include <iterator>

namespace aerial_phri {
namespace bridge {
namespace {
constexpr size_t kPositionDepth = 16;  // > any number of positions per attitude a board sends
constexpr int64_t kRebootMs = 1000;   // a board time this far back: the board restarted
int64_t diff(uint32_t a, uint32_t b) { return static_cast<int64_t>(a) - static_cast<int64_t>(b); }
}  // namespace

std::string AttitudePositionPairerParams::validate(const std::string& prefix) const {
  if (max_skew_ms < 1 || max_skew_ms > 1000) return prefix + "/max_skew must be in [0.001, 1] s";
  return "";
}

bool AttitudePositionPairer::tryPair(uint32_t time_ms, const AttitudeNed& attitude, Pair* out) {
  if (positions_.empty() || positions_.back().time_ms < time_ms) return false;  // undecided
  const Position* best = nullptr;
  for (const Position& p : positions_)
    if (!best || std::abs(diff(p.time_ms, time_ms)) < std::abs(diff(best->time_ms, time_ms))) best = &p;
  if (std::abs(diff(best->time_ms, time_ms)) > static_cast<int64_t>(p_.max_skew_ms)) {
    ++skew_dropped_;
    return false;
  }
  out->attitude = attitude;
  out->position = best->value;
  out->attitude_ms = time_ms;
  out->position_ms = best->time_ms;
  return true;
}

bool AttitudePositionPairer::addPosition(uint32_t time_ms, const LocalPositionNed& position, Pair* out) {
  if (!positions_.empty() && diff(time_ms, positions_.back().time_ms) < -kRebootMs) {
    positions_.clear();  // board reboot
    waiting_ = false;
  }
  // Keep the history sorted by board time (a late, older position is inserted in place).
  auto it = positions_.end();
  while (it != positions_.begin() && std::prev(it)->time_ms > time_ms) --it;
  positions_.insert(it, {time_ms, position});
  if (positions_.size() > kPositionDepth) positions_.pop_front();
  if (!waiting_) return false;
  if (tryPair(waiting_ms_, waiting_attitude_, out)) {
    waiting_ = false;
    return true;
  }
  if (!positions_.empty() && positions_.back().time_ms >= waiting_ms_) waiting_ = false;  // decided: dropped
  return false;
}

bool AttitudePositionPairer::addAttitude(uint32_t time_ms, const AttitudeNed& attitude, Pair* out) {
  if (!positions_.empty() && diff(time_ms, positions_.back().time_ms) < -kRebootMs) positions_.clear();  // reboot
  if (waiting_) ++superseded_;
  waiting_ = false;
  if (tryPair(time_ms, attitude, out)) return true;
  if (!positions_.empty() && positions_.back().time_ms >= time_ms) return false;  // decided: dropped
  waiting_ = true;
  waiting_ms_ = time_ms;
  waiting_attitude_ = attitude;
  return false;
}

}  // namespace bridge
}  // namespace aerial_phri
