#include "aerial_phri/trajectory/envelope_stretcher.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "aerial_phri/common/so3.h"

namespace aerial_phri {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A segment counts as within the share up to this relative excess (sampling and rounding), and
// a stretch aims this far below it so that the re-check passes.
constexpr double kShareTolerance = 1e-6;
constexpr int kMaxPasses = 40;
// After the first pass a segment still over the share is over because of a segment of the other
// kind overlapping it, which its own stretch shifts: aim 1 % lower so that the passes converge.
constexpr double kLaterPassMargin = 1.01;

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, a);
  return buf;
}

std::string vec3(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%g, %g, %g)", v(0) + 0.0, v(1) + 0.0, v(2) + 0.0);  // no "-0"
  return buf;
}

/// The timeline span of event e's segment, s (0: nothing to check).
double segmentSpan(const TimelineEvent& e, double attitude_step) {
  if (e.has_attitude) return e.duration > 0.0 ? e.duration : attitude_step;
  if (e.has_position) return e.duration;
  return 0.0;
}

bool checkable(const TimelineEvent& e, double attitude_step) {
  return (e.has_position || e.has_attitude) && segmentSpan(e, attitude_step) > 0.0;
}

std::string eventLabel(const Timeline& tl, std::size_t i) {
  const TimelineEvent& e = tl.events[i];
  std::string name = e.name;
  if (name.empty()) {
    if (e.has_position) name = "position -> " + vec3(e.position_W);
    if (e.has_attitude) name += std::string(name.empty() ? "" : ", ") + "rpy -> " + vec3(e.rpy);
  }
  return "events[" + std::to_string(i) + "] `" + name + "`";
}

}  // namespace

std::string EnvelopeStretchParams::validate() const {
  if (!std::isfinite(share) || share <= 0.0 || share > 1.0)
    return "`envelope_share` must be in (0, 1], got " + fmt("%g", share);
  if (samples_per_segment < 10)
    return "`envelope_samples` must be >= 10, got " + std::to_string(samples_per_segment);
  if (!std::isfinite(max_stretch) || max_stretch <= 1.0)
    return "`envelope_max_stretch` must be > 1, got " + fmt("%g", max_stretch);
  return "";
}

std::string SegmentStretch::describe(double share) const {
  char buf[384];
  if (stretched)
    std::snprintf(buf, sizeof(buf),
                  "%s at t = %.3f s: peak demand %.3f of the envelope > share %.2f: duration "
                  "%.3f s -> %.3f s (x%.3f), peak now %.3f at t = %.3f s",
                  name.c_str(), start, peak_nominal, share, nominal_duration, duration,
                  duration / nominal_duration, peak, peak_time);
  else
    std::snprintf(buf, sizeof(buf), "%s at t = %.3f s: peak demand %.3f of the envelope "
                  "(share %.2f), %.3f s kept", name.c_str(), start, peak, share, duration);
  return buf;
}

EnvelopeStretcher::EnvelopeStretcher(const WrenchEnvelope& envelope,
                                     const EnvelopeStretchParams& params)
    : envelope_(envelope), params_(params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  if (!envelope.fullyActuated())
    throw std::invalid_argument("the envelope check needs a fully-actuated vehicle (rank 6); `" +
                                envelope.params().name + "` is not");
}

double EnvelopeStretcher::peakDemand(const TrajectoryGenerator& generator, double t0, double t1,
                                     double* t_peak) const {
  // Sample times: every segment overlapping [t0, t1] contributes its own grid in normalised time
  // (a short attitude step inside a long move is sampled as densely as the move itself) and its
  // two acceleration peaks.
  const Timeline& tl = generator.timeline();
  std::vector<double> times = {t0, t1};
  const int N = params_.samples_per_segment;
  const double tau_peak = std::sqrt(3.0) / 6.0;
  for (const TimelineEvent& e : tl.events) {
    const double span = segmentSpan(e, tl.attitude_step_duration);
    if (!(e.has_position || e.has_attitude) || span <= 0.0) continue;
    if (e.t > t1 || e.t + span < t0) continue;
    auto add = [&](double tau) {
      const double t = e.t + tau * span;
      if (t >= t0 && t <= t1) times.push_back(t);
    };
    for (int j = 0; j <= N; ++j) add(static_cast<double>(j) / N);
    add(0.5 - tau_peak);
    add(0.5 + tau_peak);
  }
  double peak = 0.0, at = t0;
  for (double t : times) {
    const TrajectoryPoint p = generator.sample(t);
    const WrenchDemand d = envelope_.demandOf(p.R_W_B, p.a_W, p.omega_W, p.omega_dot_W);
    const double rho = d.static_feasible ? d.demand : kInf;
    if (rho > peak || (std::isinf(rho) && !std::isinf(peak))) {
      peak = rho;
      at = t;
      if (!d.static_feasible) break;
    }
  }
  if (t_peak) *t_peak = at;
  return peak;
}

Timeline EnvelopeStretcher::fit(const Timeline& timeline,
                                std::vector<SegmentStretch>* report) const {
  const std::string error = timeline.validate();
  if (!error.empty()) throw TimelineError(error);
  Timeline tl = timeline;
  const double step = tl.attitude_step_duration;
  const std::string vehicle = envelope_.params().name;
  const std::string& tname = tl.name;

  const Eigen::Matrix3d R_start =
      rotationFromRollPitchYaw(tl.start_rpy(0), tl.start_rpy(1), tl.start_rpy(2));
  if (!envelope_.demandOf(R_start, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::Zero()).static_feasible)
    throw TimelineError("timeline `" + tname + "`: `start.rpy` " + vec3(tl.start_rpy) +
                        " cannot be held even at rest by `" + vehicle +
                        "` (outside its rotor limits)");

  std::vector<SegmentStretch> out;
  for (std::size_t i = 0; i < tl.events.size(); ++i) {
    if (!checkable(tl.events[i], step)) continue;
    SegmentStretch s;
    s.event = i;
    s.name = eventLabel(tl, i);
    s.nominal_duration = s.duration = segmentSpan(tl.events[i], step);
    out.push_back(s);
  }

  auto refuseStatic = [&](const TrajectoryGenerator& gen, std::size_t i, double t) {
    const Eigen::Vector3d rpy = rollPitchYaw(gen.sample(t).R_W_B);
    throw TimelineError("timeline `" + tname + "`: " + eventLabel(tl, i) + ": the attitude rpy " +
                        vec3(rpy) + " rad at t = " + fmt("%.3f", t) +
                        " s cannot be held even at rest by `" + vehicle +
                        "` (outside its rotor limits): this reference can never be flown");
  };

  const double limit = params_.share * (1.0 + kShareTolerance);
  const bool stretch = params_.stretch && tl.envelope_stretch;
  bool first_pass = true;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    bool changed = false;
    std::unique_ptr<TrajectoryGenerator> gen(new TrajectoryGenerator(tl));
    for (SegmentStretch& s : out) {
      TimelineEvent& e = tl.events[s.event];
      const double T = segmentSpan(e, step);
      double t_peak = e.t;
      const double peak = peakDemand(*gen, e.t, e.t + T, &t_peak);
      if (std::isinf(peak)) refuseStatic(*gen, s.event, t_peak);
      if (first_pass) s.peak_nominal = peak;
      s.start = e.t;
      s.peak = peak;
      s.peak_time = t_peak;
      if (!stretch || peak <= limit) continue;
      // rho(k) = rho / k^2 (wrench_envelope.h): aim just below the share.
      const double k = std::sqrt(peak / params_.share) *
                       (first_pass ? 1.0 + 0.5 * kShareTolerance : kLaterPassMargin);
      const double T_new = T * k;
      if (T_new > params_.max_stretch * s.nominal_duration)
        throw TimelineError("timeline `" + tname + "`: " + s.name + " demands " +
                            fmt("%.3f", peak) + " of `" + vehicle + "`'s envelope at t = " +
                            fmt("%.3f", t_peak) + " s: it would need " + fmt("%.2f", T_new) +
                            " s instead of " + fmt("%.2f", s.nominal_duration) +
                            " s, more than envelope_max_stretch x" +
                            fmt("%g", params_.max_stretch) +
                            " (an attitude held at the edge of the envelope?)");
      if (e.has_position && e.duration <= 0.0)
        throw TimelineError("timeline `" + tname + "`: " + s.name +
                            ": the attitude step must be stretched to " + fmt("%.3f", T_new) +
                            " s but shares its event with an unsmoothed position step; give the "
                            "attitude its own event or the event a duration");
      e.duration = T_new;
      s.duration = T_new;
      s.stretched = true;
      changed = true;
      // A segment of the same kind that now starts before this one ends pushes every event from
      // it on back by the overlap (their relative timing is kept).
      const double end = e.t + T_new;
      for (std::size_t j = s.event + 1; j < tl.events.size(); ++j) {
        const TimelineEvent& f = tl.events[j];
        const bool same_kind = (e.has_position && f.has_position) ||
                               (e.has_attitude && f.has_attitude);
        if (!same_kind || f.t >= end) continue;
        const double delta = end - f.t;
        for (std::size_t m = j; m < tl.events.size(); ++m) tl.events[m].t += delta;
        tl.end_time += delta;
        break;
      }
      tl.end_time = std::max(tl.end_time, tl.lastSegmentEnd());
      const std::string invalid = tl.validate();
      if (!invalid.empty())
        throw TimelineError("timeline `" + tname + "`: stretching " + s.name +
                            " made it invalid: " + invalid);
      gen.reset(new TrajectoryGenerator(tl));
    }
    first_pass = false;
    if (!changed) break;
  }
  // The passes end when nothing changed; if they ran out instead, say which segment is over.
  if (stretch) {
    for (const SegmentStretch& s : out)
      if (s.peak > limit)
        throw TimelineError("timeline `" + tname + "`: " + s.name + " still demands " +
                            fmt("%.3f", s.peak) + " of the envelope after " +
                            std::to_string(kMaxPasses) + " stretching passes");
  }
  if (report) *report = out;
  return tl;
}

}  // namespace aerial_phri
