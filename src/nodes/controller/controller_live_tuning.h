#pragma once
/**
 * @file controller_live_tuning.h
 * @brief Live tuning of the controller (docs/live_tuning.md): dynamic_reconfigure on the
 *        controller's private namespace serving the active law's gains (cfg/Controller<Law>.cfg,
 *        names <group>_<name>_<axis> of config/<vehicle>_<law>.yaml, e.g. position_kp_x) and the
 *        reference limits (reference_max_speed, reference_max_acceleration, reference_max_tilt;
 *        the workspace box is start-up only: the geofence shares it). A refused value keeps the
 *        old one with a named warning; accepted changes apply in the controller's step for the
 *        first state stamped >= apply_at, the law's state (integrators, adaptive gains) kept.
 *        Kept apart from MultirotorController so the node stays thin.
 */
#include <memory>
#include <mutex>
#include <string>

#include <ros/ros.h>

#include "aerial_phri/common/live_tuning.h"
#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/control/reference_limits.h"
#include "aerial_phri/control/wrench_controller.h"

namespace aerial_phri {

/// What dynamic_reconfigure changes on the controller.
struct ControllerLiveSettings {
  std::string law;
  GainMap gains;  ///< every key of the law
  ReferenceLimitsParams limits;
  /// The law's gains validation (the YAML's), then the limits'.
  std::string validate() const;
  /// The member behind `key` (a gain key "position/kp" or a reference_limits key) at `index`.
  double* member(const std::string& key, int index);
};

class ControllerLiveTuning {
 public:
  /// pnh: the controller's private handle; law: the active law (its current gains are served).
  ControllerLiveTuning(ros::NodeHandle pnh, const std::string& law_name, const WrenchController& law,
                       const ReferenceLimitsParams& limits);
  ~ControllerLiveTuning();
  /// The controller's step for the state stamped `stamp`: applies the changes due (a period
  /// boundary) to the law and the reference limits.
  void applyDue(const ros::Time& stamp, WrenchController* law, ReferenceLimits* limits);

 private:
  std::mutex mutex_;
  std::unique_ptr<LiveTuning<ControllerLiveSettings>> tuning_;
  std::shared_ptr<void> server_;  // LiveParamServer<Controller<Law>Config, ...>
};

}  // namespace aerial_phri
