#pragma once
/**
 * @file log_throttle.h
 * @brief Throttled ROS warnings on the *wall* clock that always print their first occurrence.
 *
 * roscpp's ROS_WARN_THROTTLE throttles on ros::Time, which is sim time under use_sim_time: it
 * starts at t = 0, so nothing prints during the first simulated second (a rejection at 0.204 s
 * appeared at 1.0 s), and a fast lockstep run prints far more than once a wall second. These
 * macros keep one wall-clock stamp per call site instead:
 *
 *   AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/push rejected: %s", ns, why);
 *
 * The first call at a site prints immediately; later calls print at most once per `period_s`
 * of wall time (steady clock), with the number of suppressed messages appended.
 */
#include <atomic>
#include <chrono>
#include <cstdint>

#include <ros/console.h>

namespace aerial_phri {

/// One call site's throttle state (lock-free: a nodelet manager may call it from several threads).
class LogThrottle {
 public:
  /// True if the caller shall print now; *suppressed receives how many calls were skipped since
  /// the last print.
  bool allow(double period_s, uint64_t* suppressed) {
    const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::steady_clock::now().time_since_epoch())
                            .count();
    int64_t last = last_ns_.load(std::memory_order_relaxed);
    const int64_t period_ns = static_cast<int64_t>(period_s * 1e9);
    if (last != kNever && now - last < period_ns) {
      skipped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    if (!last_ns_.compare_exchange_strong(last, now)) {  // another thread printed just now
      skipped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    *suppressed = skipped_.exchange(0);
    return true;
  }

 private:
  static constexpr int64_t kNever = INT64_MIN;
  std::atomic<int64_t> last_ns_{kNever};
  std::atomic<uint64_t> skipped_{0};
};

}  // namespace aerial_phri

#define AERIAL_PHRI_LOG_THROTTLE_IMPL(LEVEL, period_s, ...)                                  \
  do {                                                                                      \
    static ::aerial_phri::LogThrottle aerial_phri_throttle_;                                \
    uint64_t aerial_phri_suppressed_ = 0;                                                   \
    if (aerial_phri_throttle_.allow((period_s), &aerial_phri_suppressed_)) {                \
      if (aerial_phri_suppressed_ > 0)                                                      \
        ROS_##LEVEL("(%lu similar messages suppressed)",                                    \
                    static_cast<unsigned long>(aerial_phri_suppressed_));                   \
      ROS_##LEVEL(__VA_ARGS__);                                                             \
    }                                                                                       \
  } while (0)

/// Wall-clock throttled warning; the first occurrence always prints.
#define AERIAL_PHRI_WARN_THROTTLE(period_s, ...) AERIAL_PHRI_LOG_THROTTLE_IMPL(WARN, period_s, __VA_ARGS__)
/// Wall-clock throttled error; the first occurrence always prints.
#define AERIAL_PHRI_ERROR_THROTTLE(period_s, ...) AERIAL_PHRI_LOG_THROTTLE_IMPL(ERROR, period_s, __VA_ARGS__)
