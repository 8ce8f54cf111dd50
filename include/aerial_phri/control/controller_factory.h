#pragma once
/**
 * @file controller_factory.h
 * @brief Builds any law by name from the controller's model of the vehicle and a GainMap.
 */
#include <memory>
#include <string>
#include <vector>

#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/control/wrench_controller.h"
#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {

/// "cascaded_pid", "geometric", "feedback_linearization", "super_twisting".
std::vector<std::string> controllerLawNames();

/**
 * Builds the law law_name for the controller's model (mass, inertia and rotors; scale mass and
 * inertia here to test model mismatch) with gains read from gains (keys relative to "<law>/";
 * absent keys keep the law's defaults). Returns nullptr and sets *error (if non-null) to a
 * one-line message naming the parameter, e.g. "`feedback_linearization/position/kp[2]` must be
 * > 0", "unknown law `pid`", or "feedback_linearization needs a fully-actuated vehicle:
 * allocation matrix has rank 4, need 6".
 */
std::unique_ptr<WrenchController> makeController(const std::string& law_name,
                                                 const VehicleParams& model, const GainMap& gains,
                                                 std::string* error = nullptr);

/// Live tuning (docs/live_tuning.md). The gains of `law` (every key, "<group>/<name>" -> values).
GainMap controllerGains(const WrenchController& law);
/// "" if `gains` (keys relative to "<law>/") are valid for the law named law_name, else the
/// gains' validate() message naming the key.
std::string checkControllerGains(const std::string& law_name, const GainMap& gains);
/// Validates `gains` and sets them on `law` (its state is kept); "" or why refused (unchanged).
std::string setControllerGains(WrenchController* law, const GainMap& gains);

/// Scales the model's mass and inertia by factors (e.g. 0.8 = a model 20 % lighter).
VehicleParams scaledModel(const VehicleParams& model, double mass_scale, double inertia_scale);

}  // namespace aerial_phri
