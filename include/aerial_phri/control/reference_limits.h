#pragma once
/**
 * @file reference_limits.h
 * @brief The envelope every reference must respect before a controller flies it (hardening
 *        issue, item 4): a workspace box, a speed and an acceleration bound and, for
 *        fully-actuated vehicles, a tilt bound. A reference outside is rejected with the field
 *        named; the caller keeps the last accepted one (hold).
 *
 * API shape of wrench_controller.h: ReferenceLimitsParams::validate() names the parameter;
 * setFullyActuated() -> accept(point) -> rejectReason() / counters.
 */
#include <cstdint>
#include <string>

#include <Eigen/Dense>

#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {

struct ReferenceLimitsParams {
  /// `reference_limits/workspace_min`, `workspace_max`: the box the reference position must stay
  /// in, m, world (ENU). Each component in [-1e4, 1e4], min < max.
  Eigen::Vector3d workspace_min_W = Eigen::Vector3d(-50.0, -50.0, -1.0);
  Eigen::Vector3d workspace_max_W = Eigen::Vector3d(50.0, 50.0, 50.0);
  /// `reference_limits/max_speed`: bound on |v_W| of the reference, m/s, (0, 100].
  double max_speed = 5.0;
  /// `reference_limits/max_acceleration`: bound on |a_W| of the reference, m/s^2, (0, 1000].
  double max_acceleration = 20.0;
  /// `reference_limits/max_tilt`: bound on the angle between the reference's body z and world z,
  /// rad, (0, pi]; checked only for fully-actuated vehicles (a quadrotor ignores the reference's
  /// roll and pitch anyway).
  double max_tilt = 0.6;

  /// Empty if valid, else e.g. "`reference_limits/max_speed` must be in (0, 100], got -1".
  std::string validate() const;
};

class ReferenceLimits {
 public:
  /// Throws std::invalid_argument with validate()'s message if `params` is invalid.
  explicit ReferenceLimits(const ReferenceLimitsParams& params = ReferenceLimitsParams());

  /// Enables the tilt check (fully-actuated vehicle). Default false.
  void setFullyActuated(bool fully_actuated) { fully_actuated_ = fully_actuated; }

  /// True if `point` is inside every limit. Otherwise false, and rejectReason() names the field,
  /// e.g. "reference.p_W[0] = 1000 m is outside the workspace [-50, 50] m". Non-finite members
  /// are rejected as well.
  bool accept(const TrajectoryPoint& point);

  const std::string& rejectReason() const { return reject_reason_; }
  uint64_t accepted() const { return accepted_; }
  uint64_t rejected() const { return rejected_; }
  const ReferenceLimitsParams& params() const { return params_; }
  /// Live tuning (docs/live_tuning.md): new limits from the next accept() on (counters kept);
  /// "" or validate()'s message (the old limits kept).
  std::string setParams(const ReferenceLimitsParams& params) {
    const std::string error = params.validate();
    if (error.empty()) params_ = params;
    return error;
  }

 private:
  bool reject(const std::string& why);

  ReferenceLimitsParams params_;
  bool fully_actuated_ = false;
  std::string reject_reason_;
  uint64_t accepted_ = 0, rejected_ = 0;
};

}  // namespace aerial_phri
