#pragma once
/**
 * @file stamped_buffer.h
 * @brief The few newest stamped inputs of a lockstep participant (references, estimates, haptic
 *        wrenches), with the rules every participant applies to them.
 *
 * A participant answering state t_k uses the newest input stamped strictly before t_k (the
 * source's answer to t_{k-1}, never a newer one: docs/conventions.md, "Lockstep"), so it keeps a
 * few periods of each input. The rules, the same for every input and every host (node, batch
 * runner):
 * - depth: the oldest entries are dropped beyond `depth`;
 * - same stamp: the newer message replaces the older (a source that corrected its answer);
 * - out of order (older than the newest): dropped, unless it is older by more than
 *   `jump_tolerance_ns` and the host confirms the clock went back (a restarted source after a
 *   time jump): then the buffer restarts from it;
 * - reset(): forget everything (the host's own time-jump handling).
 * Stamps are ns of the run's clock (ROS time or sim time), signed so a difference is exact.
 */
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <stdexcept>

namespace aerial_phri {
namespace lockstep {

template <class T>
class StampedBuffer {
 public:
  struct Entry {
    int64_t stamp_ns;
    T value;
  };
  enum class Insertion { kAppended, kReplaced, kDroppedOutOfOrder, kRestarted };

  /// depth >= 1 entries; jump_tolerance_ns >= 0: how much older than the newest an entry must be
  /// to be a time jump candidate.
  explicit StampedBuffer(size_t depth, int64_t jump_tolerance_ns = 0)
      : depth_(depth), jump_tolerance_ns_(jump_tolerance_ns) {
    if (depth == 0) throw std::invalid_argument("StampedBuffer: depth must be at least 1");
    if (jump_tolerance_ns < 0) throw std::invalid_argument("StampedBuffer: jump_tolerance_ns must be >= 0");
  }

  /// Inserts by the rules above. `clock_went_back(newest_ns)` is asked only for an entry older than
  /// the newest by more than the tolerance; without it, such an entry is dropped.
  Insertion insert(int64_t stamp_ns, const T& value,
                   const std::function<bool(int64_t newest_ns)>& clock_went_back = {}) {
    Insertion how = Insertion::kAppended;
    if (!entries_.empty()) {
      const int64_t newest = entries_.back().stamp_ns;
      if (stamp_ns == newest) {
        entries_.back().value = value;
        return Insertion::kReplaced;
      }
      if (stamp_ns < newest) {
        if (newest - stamp_ns <= jump_tolerance_ns_ || !clock_went_back || !clock_went_back(newest))
          return Insertion::kDroppedOutOfOrder;
        entries_.clear();
        how = Insertion::kRestarted;
      }
    }
    entries_.push_back(Entry{stamp_ns, value});
    while (entries_.size() > depth_) entries_.pop_front();
    return how;
  }

  /// The newest entry stamped strictly before t_ns, or null (none yet, or all as new or newer).
  const Entry* newestBefore(int64_t t_ns) const {
    for (auto it = entries_.rbegin(); it != entries_.rend(); ++it)
      if (it->stamp_ns < t_ns) return &*it;
    return nullptr;
  }
  const Entry* newest() const { return entries_.empty() ? nullptr : &entries_.back(); }
  bool empty() const { return entries_.empty(); }
  size_t size() const { return entries_.size(); }
  size_t depth() const { return depth_; }
  void reset() { entries_.clear(); }

 private:
  size_t depth_;
  int64_t jump_tolerance_ns_;
  std::deque<Entry> entries_;  // oldest first, stamps strictly increasing
};

}  // namespace lockstep
}  // namespace aerial_phri
