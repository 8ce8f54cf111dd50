#pragma once
/**
 * @file observer_settings.h
 * @brief Every setting the wrench observer participant's behaviour uses (the observer node's
 *        private parameters, config/<vehicle>_observer.yaml plus what flight.launch sets with
 *        <param>), and the one reader both hosts call: the node through RosParamSource(pnh), the
 *        batch runner through a YamlParamSource of the same files. No setting is parsed twice.
 */
#include <string>

#include "aerial_phri/common/param_source.h"
#include "aerial_phri/estimation/wrench_observer_params.h"

namespace aerial_phri {
namespace lockstep {

struct ObserverSettings {
  /// `mode` (required: momentum | acceleration), `momentum/gain`, `acceleration/cutoff_hz`,
  /// `tare/...` (wrench_observer_params.h).
  WrenchObserverParams params;
  /// `model_mass_scale`, `model_inertia_scale`: the controller's model relative to the URDF, in
  /// (0, 10] (the observer must see the vehicle the controller sees: scaledModel()).
  double model_mass_scale = 1.0;
  double model_inertia_scale = 1.0;
  /// `stale_timeout`: s of sim time an input sample may be older than the state it serves
  /// (held meanwhile); beyond that the estimate is zero and the estimator restarts when good
  /// input returns, in (0, 10].
  double stale_timeout = 0.05;

  /// The observer's model error needs the accelerometer only in acceleration mode.
  bool usesImu() const { return params.mode == "acceleration"; }
  /// Empty if valid, else one line naming the key and the number.
  std::string validate() const;
};

/// Reads every key above from `src` (a missing key keeps the default; `mode` must be present);
/// throws std::runtime_error naming src.where() and the key for a wrong type or invalid value.
ObserverSettings readObserverSettings(const ParamSource& src);

}  // namespace lockstep
}  // namespace aerial_phri
