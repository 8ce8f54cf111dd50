#pragma once
/**
 * @file push_trial.h
 * @brief One sampled push trial of a sweep and its figures: the vehicle hovers (ScenarioOptions::
 *        start_hovering), the observer tares, one push of sampled magnitude, direction, point,
 *        start and duration acts, and the run measures how the vehicle yields and recovers.
 *
 * Figures (CSV columns, units in the header), with p the true CoM position and p_n the nominal
 * reference (the timeline's hold, what the vehicle flies without a push):
 *  - peak_deviation_m: max |p - p_n| from the push start to the end of the run;
 *  - displacement_m: mean of (p - p_n) . F/|F| over the last 0.5 s of the push (world force F);
 *  - f_over_k_m: F^T K^-1 F / |F| with the admittance stiffness K (the compliant steady state
 *    along F); displacement_over_f_over_k their ratio (1: yields exactly like the spring; stiff
 *    mode: near 0);
 *  - recovery_time_s: from the release until |p - p_n| stays below 1 cm (NaN: not by the end);
 *  - estimate_error_N: RMS of |R f_est - F| over the second half of the push (N, world), and
 *    relative to |F|;
 *  - saturation_time_s: time the allocator clipped the controller's demand.
 */
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "batch_scenario.h"

namespace aerial_phri {
namespace batch {

struct Range {
  double min = 0.0, max = 0.0;
};

/// Where each run's parameters are drawn from (uniformly).
struct TrialRanges {
  Range force{0.5, 3.0};          ///< |F|, N
  std::string direction = "sphere";  ///< sphere: uniform on the unit sphere; horizontal: in x-y
  double point_radius = 0.0;      ///< application point uniform in a ball of this radius, m, body
  Range push_start{5.0, 5.5};     ///< s (after sweepScenarioDefaults' tare: 4 s + its 1 s window)
  Range push_duration{2.5, 2.5};  ///< s
  Range model_scale{0.97, 1.03};  ///< controller / observer model vs the URDF (mass and inertia)
  uint64_t seed = 1;              ///< run i: parameters from seed + i, noise seed seed + i
};

struct TrialResult {
  size_t run = 0;
  uint64_t seed = 0;
  bool compliant = true;
  double model_scale = 1.0;
  double force = 0.0;
  Eigen::Vector3d direction_W = Eigen::Vector3d::Zero(), point_B = Eigen::Vector3d::Zero();
  double push_start = 0.0, push_duration = 0.0;
  double peak_deviation = 0.0, displacement = 0.0, f_over_k = 0.0, recovery_time = 0.0;
  double estimate_error = 0.0, saturation_time = 0.0;
  bool tared = false;
  double sim_time = 0.0;  ///< s simulated
};

/// The scenario of a sweep trial (`aerial_phri_batch sweep`, Python run_trials and the Dask sweep
/// start from it): no scripted pushes, hovering at 1 m from t = 0, the observer's `tare` at 4 s,
/// 12 s in all, over `base` (its package directory kept). The tare waits for the estimate to settle after the hovering start: at 2.5 s the
/// observer's tare/max_change_force guard (0.1 N between the halves of its window) refuses it
/// (0.24 N measured) -- the sweep tared there only while the batch runner ignored that guard.
ScenarioOptions sweepScenarioDefaults(ScenarioOptions base = ScenarioOptions());

/// Samples run `run`'s parameters from `ranges`, runs it on `base` (loaded once with
/// loadScenario; hovering, no pushes of its own) and measures it.
TrialResult runTrial(const Scenario& base, const TrialRanges& ranges, size_t run);

void writeTrialCsv(std::ostream& out, const std::vector<TrialResult>& results);
/// Medians and ranges of the figures, printed to stdout.
void printTrialSummary(const std::vector<TrialResult>& results);

}  // namespace batch
}  // namespace aerial_phri
