#pragma once
/**
 * @file board_clock.h
 * @brief Maps a flight board's timestamps (time_usec / time_boot_ms) to the host's ROS time, so
 *        messages the board sampled together (ODOMETRY and HIGHRES_IMU of one cycle) carry one
 *        stamp, as the simulator's do, and stamps do not jitter with the link latency.
 *
 * stamp = board_time + offset. The offset is the smallest (host_now - board_time) seen (the
 * least-delayed message is the best estimate of the clock difference), so a stamp is never ahead
 * of the host clock at its arrival: a consumer never sees a future stamp. It only decreases (by the
 * start-up latency jitter, once it has seen a fast message), except that it is re-synchronised (a
 * jump, counted) when a message disagrees with it by more than `resync_threshold` (a board reboot,
 * drift of the two clocks).
 *
 * The arithmetic is in integer nanoseconds, so "never ahead" holds exactly: in double seconds a
 * board time of 2^63 us (9.2e12 s, ulp 2 ms) rounded stamps up to 1.4 ms past the host clock.
 * Board times above kMaxBoardUsec (285 years: boot time or UNIX time, both far below) are refused
 * (toHostNs returns false): no board sends them, and they would overflow the nanosecond range.
 * Board time in microseconds; host time in nanoseconds (int64, as ros::Time::toNSec).
 */
#include <cstdint>
#include <string>

namespace aerial_phri {
namespace bridge {

struct BoardClockParams {
  double resync_threshold = 0.1;  ///< s
  std::string validate(const std::string& prefix) const;
};

class BoardClock {
 public:
  /// Largest board time accepted, us (9e15 us = 285 years; x 1000 stays inside int64 ns).
  static constexpr uint64_t kMaxBoardUsec = 9000000000000000ull;

  explicit BoardClock(const BoardClockParams& params);

  /// Host time (ns, never above host_now_ns) for a board time (us) received at host time
  /// host_now_ns (ns, >= 0). False (and *host_ns untouched, the clock unchanged) for a board time
  /// above kMaxBoardUsec or a negative host time.
  bool toHostNs(uint64_t board_usec, int64_t host_now_ns, int64_t* host_ns);

  uint64_t resyncs() const { return resyncs_; }
  /// Current offset host - board, s.
  double offset() const { return 1e-9 * static_cast<double>(offset_ns_); }
  bool synced() const { return count_ > 0; }

 private:
  BoardClockParams p_;
  int64_t resync_threshold_ns_ = 0;
  int64_t offset_ns_ = 0;
  int64_t count_ = 0;
  uint64_t resyncs_ = 0;
};

}  // namespace bridge
}  // namespace aerial_phri
