#pragma once
/**
 * @file stamp.h
 * @brief Stamps of the core participants: int64 ns of the run's clock (ROS time or sim time),
 *        and the one way a participant turns a stamp difference into seconds.
 *
 * A node computes every dt as (ros::Time(a) - ros::Time(b)).toSec() = sec + 1e-9 nsec with nsec
 * in [0, 1e9): not 1e-9 * ns, which rounds differently. The core participants use durationSec()
 * so a node, the batch runner and Python compute the same bits.
 */
#include <cmath>
#include <cstdint>

namespace aerial_phri {
namespace lockstep {

/// (ros::Time(a) - ros::Time(b)).toSec() for a - b = ns: sec + 1e-9 nsec, nsec in [0, 1e9).
inline double durationSec(int64_t ns) {
  int64_t sec = ns / 1000000000, nsec = ns % 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
}

/// ros::Duration(d).toSec() (roscpp_core DurationBase::fromSec: floor, then round the ns).
inline double durationRoundTrip(double d) {
  int64_t sec = static_cast<int64_t>(std::floor(d));
  int64_t nsec = static_cast<int64_t>(std::round((d - static_cast<double>(sec)) * 1e9));
  sec += nsec / 1000000000;
  nsec %= 1000000000;
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
}

/// ns of a ros::Time-like (sec, nsec) pair: the node's conversion at the boundary.
inline int64_t stampNs(uint32_t sec, uint32_t nsec) {
  return static_cast<int64_t>(sec) * 1000000000 + static_cast<int64_t>(nsec);
}

}  // namespace lockstep
}  // namespace aerial_phri
