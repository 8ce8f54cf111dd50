// Crash, flip and runaway detection (loss_of_control_monitor.h).
#include "aerial_phri/control/loss_of_control_monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace aerial_phri {

std::string LossOfControlParams::validate() const {
  auto range = [](const char* name, double v, double lo, double hi, bool open_lo) -> std::string {
    if (std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi) return "";
    std::ostringstream os;
    os << "`loss_of_control/" << name << "` must be in " << (open_lo ? "(" : "[") << lo << ", "
       << hi << "], got " << v;
    return os.str();
  };
  for (const std::string& e : {range("max_tilt", max_tilt, 0.0, M_PI, true),
                               range("tilt_time", tilt_time, 0.0, 10.0, false),
                               range("max_rate", max_rate, 0.0, 1000.0, false),
                               range("rate_time", rate_time, 0.0, 10.0, false),
                               range("impact_speed", impact_speed, 0.0, 100.0, false),
                               range("impact_window", impact_window, 0.0, 1.0, true),
                               range("impact_altitude", impact_altitude, 0.0, 1e4, false),
                               range("ground_z", ground_z, -1e4, 1e4, false),
                               range("saturation_time", saturation_time, 0.0, 100.0, false),
                               range("runaway_distance", runaway_distance, 0.0, 1e4, false),
                               range("runaway_time", runaway_time, 0.0, 10.0, false)})
    if (!e.empty()) return e;
  return "";
}

LossOfControlMonitor::LossOfControlMonitor(const LossOfControlParams& params) : params_(params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument(error);
}

const char* LossOfControlMonitor::reasonName(Reason r) {
  switch (r) {
    case Reason::kNone: return "none";
    case Reason::kTilt: return "tilt";
    case Reason::kRate: return "rate";
    case Reason::kImpact: return "impact";
    case Reason::kSaturation: return "saturation";
    case Reason::kRunaway: return "runaway";
  }
  return "?";
}

void LossOfControlMonitor::reset() {
  reason_ = Reason::kNone;
  description_.clear();
  reject_reason_.clear();
  tilt_ = rate_ = 0.0;
  tilt_time_ = rate_time_ = saturation_time_ = 0.0;
  saturation_peak_ = 0.0;
  clock_ = 0.0;
  vz_history_.clear();
  held_mask_ = 0;
  max_tilt_seen_ = max_rate_seen_ = max_saturation_seen_ = max_rise_seen_ = 0.0;
  max_distance_seen_ = max_runaway_seen_ = 0.0;
  runaway_time_ = runaway_peak_ = 0.0;
}

void LossOfControlMonitor::trip(Reason r, const std::string& description) {
  reason_ = r;
  description_ = description;
}

bool LossOfControlMonitor::update(double dt) {
  if (!std::isfinite(dt) || dt < 0.0) {
    reject_reason_ = "dt = " + std::to_string(dt) + " s is not a finite value >= 0";
    return false;
  }
  const char* field = nullptr;
  if (!state_.p_W.allFinite()) field = "state.p_W";
  else if (!state_.v_W.allFinite()) field = "state.v_W";
  else if (!state_.R_W_B.allFinite()) field = "state.R_W_B";
  else if (!state_.omega_B.allFinite()) field = "state.omega_B";
  else if (!reference_p_W_.allFinite()) field = "reference.p_W";
  else if (!reference_v_W_.allFinite()) field = "reference.v_W";
  if (field) {
    reject_reason_ = std::string(field) + " is not finite";
    return false;
  }
  reject_reason_.clear();
  if (tripped()) return false;
  if (!params_.enabled) return true;

  // A condition that holds accumulates the time since it was first seen (0 on that sample), so
  // a time limit of 0 trips on the first sample and T on the sample T later.
  // held_mask_ bit i: condition i held on the previous sample.
  auto held = [this, dt](bool condition, int bit, double* t) {
    const bool before = (held_mask_ >> bit) & 1u;
    *t = condition ? (before ? *t + dt : 0.0) : 0.0;
    held_mask_ = condition ? (held_mask_ | (1u << bit)) : (held_mask_ & ~(1u << bit));
    return condition;
  };
  clock_ += dt;
  char buf[160];

  // Tilt: angle between body z and world z (the geodesic distance of the thrust axis).
  tilt_ = std::acos(std::max(-1.0, std::min(1.0, state_.R_W_B(2, 2))));
  max_tilt_seen_ = std::max(max_tilt_seen_, tilt_);
  const bool tilted = held(tilt_ > params_.max_tilt, 0, &tilt_time_);
  if (tilted && tilt_time_ >= params_.tilt_time) {
    std::snprintf(buf, sizeof(buf), "tilt %.2f rad > %.2f rad (loss_of_control/max_tilt) for %.2f s",
                  tilt_, params_.max_tilt, tilt_time_);
    trip(Reason::kTilt, buf);
    return false;
  }

  // Body rate: a tumble.
  rate_ = state_.omega_B.norm();
  max_rate_seen_ = std::max(max_rate_seen_, rate_);
  if (params_.max_rate > 0.0) {
    const bool spinning = held(rate_ > params_.max_rate, 1, &rate_time_);
    if (spinning && rate_time_ >= params_.rate_time) {
      std::snprintf(buf, sizeof(buf),
                    "body rate %.1f rad/s > %.1f rad/s (loss_of_control/max_rate) for %.2f s", rate_,
                    params_.max_rate, rate_time_);
      trip(Reason::kRate, buf);
      return false;
    }
  }

  // Impact: a descent stopped hard near the ground. The lowest v_z of the last impact_window
  // (a descent of at least impact_speed) against the current one.
  const double vz = state_.v_W.z();
  vz_history_.emplace_back(clock_, vz);
  while (!vz_history_.empty() && clock_ - vz_history_.front().first > params_.impact_window)
    vz_history_.pop_front();
  double vz_min = vz;
  for (const auto& s : vz_history_) vz_min = std::min(vz_min, s.second);
  const double rise = vz - vz_min;
  if (vz_min < 0.0) max_rise_seen_ = std::max(max_rise_seen_, std::min(rise, -vz_min));
  const double altitude = state_.p_W.z() - params_.ground_z;
  if (params_.impact_speed > 0.0 && altitude < params_.impact_altitude &&
      -vz_min >= params_.impact_speed && rise >= params_.impact_speed) {
    std::snprintf(buf, sizeof(buf),
                  "impact: vertical speed %.2f -> %.2f m/s within %.2f s (rise > %.2f m/s, "
                  "loss_of_control/impact_speed) at %.2f m above the ground",
                  vz_min, vz, params_.impact_window, params_.impact_speed, altitude);
    trip(Reason::kImpact, buf);
    return false;
  }

  // Sustained saturation: pushed beyond the envelope. Clipped while recovering is not a loss of
  // control: a hexarotor let go at 2.9 m/s after a 30 N shove brakes at its lateral limit (about
  // 2.5 m/s^2, saturated) for more than 1 s, upright at its altitude, and cutting its rotors then
  // drops it.
  // So the clock runs only while the vehicle does not converge: it does not move towards the
  // reference faster than 0.1 m/s (the runaway's `away` > -0.1: at rest the state's noise must
  // not stop the clock) and does not brake (its speed relative to the reference's velocity holds
  // within 0.1 m/s of its peak in the episode, as in the runaway trigger). Held beyond the
  // envelope at rest, pushed off ever faster, or sinking at a steady speed still trips after
  // saturation_time.
  //
  // Both triggers below measure the error to the reference, its length and the vehicle's own
  // velocity away from it (not relative to it: a reference that runs ahead of a slower vehicle is
  // a lag, not a runaway).
  const Eigen::Vector3d e = state_.p_W - reference_p_W_;
  const double d = e.norm();                                  // m
  const double away = d > 0.0 ? e.dot(state_.v_W) / d : 0.0;  // m/s, > 0: away
  if (params_.saturation_time > 0.0) {
    const double speed = (state_.v_W - reference_v_W_).norm();  // m/s
    constexpr double kConverging = 0.1;  // m/s towards the reference, or below the episode's peak speed
    const bool before = (held_mask_ >> 2) & 1u;
    const bool cond = saturated_ && away > -kConverging && (!before || speed >= saturation_peak_ - kConverging);
    saturation_peak_ = cond ? (before ? std::max(saturation_peak_, speed) : speed) : 0.0;
    held(cond, 2, &saturation_time_);
    max_saturation_seen_ = std::max(max_saturation_seen_, saturation_time_);
    if (cond && saturation_time_ >= params_.saturation_time) {
      std::snprintf(buf, sizeof(buf),
                    "allocation saturated for %.2f s (>= %.2f s, loss_of_control/saturation_time) "
                    "and not recovering (%.2f m from the reference, %.2f m/s)",
                    saturation_time_, params_.saturation_time, d, speed);
      trip(Reason::kSaturation, buf);
      return false;
    }
  }

  // Runaway: far from the reference and still accelerating away from it.
  if (params_.runaway_distance > 0.0) {
    max_distance_seen_ = std::max(max_distance_seen_, d);
    constexpr double kSlowdown = 0.1;  // m/s below the peak: it is braking, under control
    const bool before = (held_mask_ >> 3) & 1u;
    const bool cond = d > params_.runaway_distance && away > 0.0 &&
                      (!before || away >= runaway_peak_ - kSlowdown);
    runaway_peak_ = cond ? (before ? std::max(runaway_peak_, away) : away) : 0.0;
    held(cond, 3, &runaway_time_);
    max_runaway_seen_ = std::max(max_runaway_seen_, runaway_time_);
    if (cond && runaway_time_ >= params_.runaway_time) {
      std::snprintf(buf, sizeof(buf),
                    "runaway: %.2f m from the reference (> %.2f m, loss_of_control/"
                    "runaway_distance), moving away at %.2f m/s and not slowing for %.2f s",
                    d, params_.runaway_distance, away, runaway_time_);
      trip(Reason::kRunaway, buf);
      return false;
    }
  }
  return true;
}

}  // namespace aerial_phri
