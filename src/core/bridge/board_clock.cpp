// Board time -> host time (see board_clock.h).
#include "aerial_phri/bridge/board_clock.h"

#include <cmath>
#include <cstdlib>

namespace aerial_phri {
namespace bridge {

std::string BoardClockParams::validate(const std::string& prefix) const {
  if (!std::isfinite(resync_threshold) || resync_threshold <= 0.0 || resync_threshold > 1e6)
    return prefix + "/resync_threshold must be in (0, 1e6] s";
  return "";
}

BoardClock::BoardClock(const BoardClockParams& params)
    : p_(params), resync_threshold_ns_(static_cast<int64_t>(std::llround(params.resync_threshold * 1e9))) {}

bool BoardClock::toHostNs(uint64_t board_usec, int64_t host_now_ns, int64_t* host_ns) {
  if (board_usec > kMaxBoardUsec || host_now_ns < 0) return false;
  const int64_t board_ns = static_cast<int64_t>(board_usec) * 1000;  // <= 9e18 < 2^63
  const int64_t candidate = host_now_ns - board_ns;                  // >= -9e18: no overflow
  // |candidate - offset| without overflow: both lie in [-9e18, 9.3e18].
  const bool far = count_ > 0 && (candidate > offset_ns_ ? static_cast<uint64_t>(candidate) - static_cast<uint64_t>(offset_ns_)
                                                        : static_cast<uint64_t>(offset_ns_) - static_cast<uint64_t>(candidate)) >
                                     static_cast<uint64_t>(resync_threshold_ns_);
  if (count_ == 0 || far) {
    if (count_ > 0) ++resyncs_;
    offset_ns_ = candidate;
    count_ = 1;
  } else {
    if (candidate < offset_ns_) offset_ns_ = candidate;
    ++count_;
  }
  *host_ns = board_ns + offset_ns_;  // <= board_ns + candidate = host_now_ns
  return true;
}

}  // namespace bridge
}  // namespace aerial_phri
