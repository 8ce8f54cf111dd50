// One sampled push trial and its figures (push_trial.h).
#include "push_trial.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <stdexcept>

#include "aerial_phri/control/controller_factory.h"
#include "batch_run.h"

namespace aerial_phri {
namespace batch {

namespace {

constexpr double kRecoveryBand = 0.01;  // m: "back" = within 1 cm of the nominal reference
constexpr double kSettleWindow = 0.5;   // s: steady displacement averaged over the push's last 0.5 s

double uniform(std::mt19937_64& rng, const Range& r) {
  return r.min == r.max ? r.min : std::uniform_real_distribution<double>(r.min, r.max)(rng);
}

Eigen::Vector3d unitDirection(std::mt19937_64& rng, bool horizontal) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    Eigen::Vector3d d(n(rng), n(rng), horizontal ? 0.0 : n(rng));
    if (d.norm() > 1e-6) return d.normalized();
  }
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

TrialResult runTrial(const Scenario& base, const TrialRanges& ranges, size_t run) {
  TrialResult r;
  r.run = run;
  r.seed = ranges.seed + run;
  std::mt19937_64 rng(r.seed);
  r.model_scale = uniform(rng, ranges.model_scale);
  r.force = uniform(rng, ranges.force);
  r.direction_W = unitDirection(rng, ranges.direction == "horizontal");
  if (ranges.point_radius > 0.0) {
    const Eigen::Vector3d u = unitDirection(rng, false);
    r.point_B = ranges.point_radius * std::cbrt(std::uniform_real_distribution<double>(0.0, 1.0)(rng)) * u;
  }
  r.push_start = uniform(rng, ranges.push_start);
  r.push_duration = uniform(rng, ranges.push_duration);

  Scenario sc = base;  // the files are read once; this run's model scale and seed
  if (!(r.model_scale >= 0.2 && r.model_scale <= 5.0)) throw std::runtime_error("model scale must be in [0.2, 5]");
  sc.options.model_scale = r.model_scale;
  sc.options.noise_seed = r.seed;
  sc.model = scaledModel(sc.vehicle, r.model_scale, r.model_scale);
  sc.controller.model_mass_scale = sc.controller.model_inertia_scale = r.model_scale;  // the participant scales
  const ScenarioOptions& o = sc.options;
  r.compliant = o.compliant;
  const Eigen::Vector3d F_W = r.force * r.direction_W;
  sc.pushes.push_back(makePush(r.push_start, r.push_duration, F_W, Eigen::Vector3d::Zero(), r.point_B, true,
                               sc.push_limits, "sampled push"));
  const double period = 1e-9 * static_cast<double>(sc.period_ns);
  const double t_release = r.push_start + r.push_duration;
  // Compliant steady state along F: F^T K^-1 F / |F| (translation stiffness of the admittance).
  const Eigen::Vector3d K = sc.admittance.params.stiffness.head<3>();
  r.f_over_k = o.admittance ? (F_W.array().square() / K.array()).sum() / r.force : 0.0;

  double settle_sum = 0.0, est_sq = 0.0, last_outside = -1.0;
  int settle_n = 0, est_n = 0, saturated = 0;
  double t_end = 0.0;
  const int64_t n = runScenario(sc, [&](const StateSample& s) {
    const double t = 1e-9 * static_cast<double>(s.t_ns);
    t_end = t;
    r.tared = r.tared || s.tared;
    if (s.allocation_saturated) ++saturated;
    const Eigen::Vector3d e_W = s.truth.p_W - s.nominal.p_W;
    if (t >= r.push_start) r.peak_deviation = std::max(r.peak_deviation, e_W.norm());
    if (t >= t_release - kSettleWindow && t < t_release) {
      settle_sum += e_W.dot(r.direction_W);
      ++settle_n;
    }
    if (t >= r.push_start + 0.5 * r.push_duration && t < t_release) {
      const Eigen::Vector3d f_est_W = s.truth.R_W_B() * s.estimate_B.force_B;
      est_sq += (f_est_W - F_W).squaredNorm();
      ++est_n;
    }
    if (t >= t_release && e_W.norm() >= kRecoveryBand) last_outside = t;
    return true;
  });
  r.sim_time = period * static_cast<double>(n - 1);
  r.saturation_time = period * saturated;
  r.displacement = settle_n ? settle_sum / settle_n : std::numeric_limits<double>::quiet_NaN();
  r.estimate_error = est_n ? std::sqrt(est_sq / est_n) : std::numeric_limits<double>::quiet_NaN();
  if (last_outside < 0.0) r.recovery_time = 0.0;
  else if (last_outside >= t_end - 1e-9) r.recovery_time = std::numeric_limits<double>::quiet_NaN();
  else r.recovery_time = last_outside + period - t_release;
  return r;
}

ScenarioOptions sweepScenarioDefaults(ScenarioOptions so) {
  so.pushes_file = "none";
  so.duration = 12.0;
  so.start_hovering = true;
  so.tare_at = 4.0;
  return so;
}

void writeTrialCsv(std::ostream& out, const std::vector<TrialResult>& results) {
  out << "run,seed,compliant,model_scale,force_N,dir_x,dir_y,dir_z,point_x_m,point_y_m,point_z_m,push_start_s,"
         "push_duration_s,peak_deviation_m,displacement_m,f_over_k_m,displacement_over_f_over_k,recovery_time_s,"
         "estimate_error_N,estimate_error_rel,saturation_time_s,tared,sim_time_s\n";
  char buf[1024];
  for (const TrialResult& r : results) {
    std::snprintf(buf, sizeof buf,
                  "%zu,%llu,%d,%.4f,%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.4f,%.4f,%.5f,%.5f,"
                  "%.4f,%d,%.3f\n",
                  r.run, static_cast<unsigned long long>(r.seed), r.compliant ? 1 : 0, r.model_scale, r.force,
                  r.direction_W.x(), r.direction_W.y(), r.direction_W.z(), r.point_B.x(), r.point_B.y(),
                  r.point_B.z(), r.push_start, r.push_duration, r.peak_deviation, r.displacement, r.f_over_k,
                  r.f_over_k > 0 ? r.displacement / r.f_over_k : std::nan(""), r.recovery_time, r.estimate_error,
                  r.force > 0 ? r.estimate_error / r.force : std::nan(""), r.saturation_time, r.tared ? 1 : 0,
                  r.sim_time);
    out << buf;
  }
}

void printTrialSummary(const std::vector<TrialResult>& results) {
  std::vector<double> peak, ratio, rec, est, sat;
  size_t not_recovered = 0, untared = 0;
  for (const TrialResult& r : results) {
    peak.push_back(r.peak_deviation);
    if (r.f_over_k > 0) ratio.push_back(r.displacement / r.f_over_k);
    rec.push_back(r.recovery_time);
    not_recovered += std::isnan(r.recovery_time) ? 1 : 0;
    untared += r.tared ? 0 : 1;
    est.push_back(r.force > 0 ? r.estimate_error / r.force : std::nan(""));
    sat.push_back(r.saturation_time);
  }
  std::printf("  median: peak deviation %.1f mm, displacement / (F/K) %.3f, recovery %.2f s (%zu of %zu not back "
              "within 1 cm by the end), estimate error %.1f %% of |F|, saturated %.3f s; %zu runs without a tare\n",
              1e3 * median(peak), median(ratio), median(rec), not_recovered, results.size(), 100 * median(est),
              median(sat), untared);
}

}  // namespace batch
}  // namespace aerial_phri
