#pragma once
/**
 * @file scenario_options.h
 * @brief Python dicts -> the batch runner's ScenarioOptions and TrialRanges (batch_scenario.h,
 *        push_trial.h), every entry checked and an unknown key refused, named.
 *
 * Keys are the C++ field names (ScenarioOptions: pkg_dir, vehicle, law, timeline_file, pushes_file,
 * observer, admittance, compliant, disturbance_feedback, model_scale, noise, noise_seed, duration,
 * start_hovering, hover_height, tare_at, envelope_fit, envelope_share, overrides; TrialRanges:
 * force, direction, point_radius, push_start, push_duration, model_scale, seed). `overrides` is a
 * dict "<node>/<key>" -> str (YAML text, as `aerial_phri_batch --set`), a number, a bool or a list
 * of numbers (written as YAML flow text with 17 significant digits, so the double read back is
 * the one given).
 */
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "batch_scenario.h"
#include "push_trial.h"

namespace aerial_phri {
namespace python {

/// The ScenarioOptions field names, in declaration order.
std::vector<std::string> scenarioOptionNames();
/// A dict of every field's C++ default (a default-constructed ScenarioOptions; pkg_dir "").
pybind11::dict scenarioOptionDefaults(const batch::ScenarioOptions& defaults);

/// Sets the entries of `options` over `base`; `what` prefixes the messages ("options").
batch::ScenarioOptions toScenarioOptions(const pybind11::dict& options, batch::ScenarioOptions base,
                                         const std::string& what);

std::vector<std::string> trialRangeNames();
pybind11::dict trialRangeDefaults();
batch::TrialRanges toTrialRanges(const pybind11::dict& ranges, const std::string& what);

/// The sweep's defaults: what `aerial_phri_batch sweep` starts from (batch_main.cpp: no pushes of
/// the scenario's own, 10 s, hovering, tare at 2.5 s); everything else as ScenarioOptions.
batch::ScenarioOptions sweepDefaults();

}  // namespace python
}  // namespace aerial_phri
