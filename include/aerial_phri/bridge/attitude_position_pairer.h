#pragma once
/**
 * @file attitude_position_pairer.h
 * @brief Pairs ATTITUDE_QUATERNION with LOCAL_POSITION_NED by board time (time_boot_ms), for
 *        boards that stream the two instead of ODOMETRY, whatever order they arrive in.
 *
 * Pairing by arrival (the last position received before the attitude) gives a board that sends
 * the attitude first a position one cycle old. Here an attitude sampled at board time t_a is
 * published with the position whose board time is closest to t_a, as soon as that is decided:
 * when a position with time >= t_a is known (the arrival that completes the pair, either order).
 * Boards that stamp both messages of a cycle alike (the emulator, custom firmware) are paired
 * exactly with no added delay; boards that stamp them with their own sample times (PX4: the
 * attitude and the position estimate are separate topics) wait for the next position at most.
 * A pair whose times differ by more than max_skew_ms is dropped (counted), and an attitude still
 * waiting when a newer one arrives is superseded (counted): the newest state wins.
 * Board times in milliseconds (MAVLink time_boot_ms); a board time going back by more than 1 s
 * (a board reboot) clears the history.
 */
#include <cstdint>
#include <deque>
#include <string>

#include "aerial_phri/bridge/board_codec.h"

namespace aerial_phri {
namespace bridge {

struct AttitudePositionPairerParams {
  uint32_t max_skew_ms = 20;  ///< largest |t_attitude - t_position| paired, ms
  std::string validate(const std::string& prefix) const;
};

class AttitudePositionPairer {
 public:
  struct Pair {
    AttitudeNed attitude;
    LocalPositionNed position;
    uint32_t attitude_ms = 0, position_ms = 0;
  };

  explicit AttitudePositionPairer(const AttitudePositionPairerParams& params) : p_(params) {}

  /// A position arrived; true (and *out) if it completes the waiting attitude's pair.
  bool addPosition(uint32_t time_ms, const LocalPositionNed& position, Pair* out);
  /// An attitude arrived; true (and *out) if a position decides its pair already.
  bool addAttitude(uint32_t time_ms, const AttitudeNed& attitude, Pair* out);

  uint64_t skewDropped() const { return skew_dropped_; }
  uint64_t superseded() const { return superseded_; }

 private:
  struct Position {
    uint32_t time_ms;
    LocalPositionNed value;
  };
  /// Pairs the attitude with the closest known position, if one at or after it is known.
  bool tryPair(uint32_t time_ms, const AttitudeNed& attitude, Pair* out);

  AttitudePositionPairerParams p_;
  std::deque<Position> positions_;  // arrival order, board time non-decreasing
  bool waiting_ = false;
  uint32_t waiting_ms_ = 0;
  AttitudeNed waiting_attitude_;
  uint64_t skew_dropped_ = 0, superseded_ = 0;
};

}  // namespace bridge
}  // namespace aerial_phri
