// ControllerSettings: one reader for the node and the batch runner (controller_settings.h).
#include "aerial_phri/lockstep/controller_settings.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace aerial_phri {
namespace lockstep {

namespace {

std::string range(const char* name, double v, double lo, double hi, bool open_lo) {
  if (std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi) return "";
  std::ostringstream os;
  os << "`~" << name << "` must be in " << (open_lo ? "(" : "[") << lo << ", " << hi << "], got " << v;
  return os.str();
}

// "`key` ..." of a sub-struct's validate() -> "`~key` ...".
std::string tilde(const std::string& e) { return !e.empty() && e[0] == '`' ? "`~" + e.substr(1) : e; }

// A list of 3 numbers (x, y, z) at `key`, if present; throws naming the full key.
void vector3(const ParamSource& src, const std::string& key, const char* what, Eigen::Vector3d* v) {
  std::vector<double> xs;
  if (!src.get(key, &xs)) return;
  if (xs.size() != 3)
    throw std::runtime_error("`" + src.where() + "/" + key + "` must be a list of 3 numbers (" + what + "), got " +
                             std::to_string(xs.size()));
  *v = Eigen::Vector3d(xs[0], xs[1], xs[2]);
}

}  // namespace

std::string ControllerSettings::validate() const {
  if (law.empty()) return "`~law` is required (cascaded_pid, geometric, feedback_linearization, super_twisting)";
  for (const std::string& e :
       {range("model_mass_scale", model_mass_scale, 0.2, 5.0, false),
        range("model_inertia_scale", model_inertia_scale, 0.2, 5.0, false),
        range("stale_odometry_timeout", stale_odometry_timeout, 0.0, 10.0, true),
        range("imu_timeout", imu_timeout, 0.0, 10.0, true),
        range("reference_timeout", reference_timeout, 0.0, 10.0, true),
        range("blind_thrust_fraction", blind_thrust_fraction, 0.0, 1.0, true),
        range("blind_duration", blind_duration, 0.0, 10.0, false),
        range("blind_rate_cancel_time", blind_rate_cancel_time, 0.0, 1.0, false),
        range("descent_speed", descent_speed, 0.0, 2.0, true),
        range("touchdown_lag", touchdown_lag, 0.0, 2.0, true),
        range("time_jump_tolerance", time_jump_tolerance, 0.0, 100.0, true),
        range("estimate_timeout", estimate_timeout, 0.0, 10.0, true),
        range("estimate_max_force", estimate_max_force, 0.0, 1e4, false),
        range("estimate_max_torque", estimate_max_torque, 0.0, 1e4, false),
        range("haptic_start", haptic.start, 0.0, 1e6, false),
        range("haptic_timeout", haptic.timeout, 0.0, 10.0, true),
        range("haptic_release_force", haptic.release_force, 0.0, 100.0, false),
        range("haptic_release_filter", haptic.release_filter, 0.0, 1.0, true)})
    if (!e.empty()) return e;
  std::string e = disturbance_feedback_shaping.validate("~disturbance_feedback_shaping/");
  if (!e.empty()) return e;
  e = limits.validate();
  if (!e.empty()) return tilde(e);
  e = loss_of_control.validate();
  if (!e.empty()) return tilde(e);
  e = geofence.validate();
  if (!e.empty()) return tilde(e);
  if (haptic.enabled) {
    e = haptic.renderer.validate();
    if (!e.empty()) return tilde(e);
    e = haptic.hold.validate();
    if (!e.empty()) return tilde(e);
  }
  if (haptic.enabled && disturbance_feedback)
    return "`~haptic` and `~disturbance_feedback` cannot both be true (the observer would see the hand's reaction "
           "and cancel the rendered wrench twice)";
  return "";
}

ControllerSettings readControllerSettings(const ParamSource& src) {
  ControllerSettings s;
  src.get("law", &s.law);
  src.get("model_mass_scale", &s.model_mass_scale);
  src.get("model_inertia_scale", &s.model_inertia_scale);
  src.get("stale_odometry_timeout", &s.stale_odometry_timeout);
  src.get("imu_timeout", &s.imu_timeout);
  src.get("reference_timeout", &s.reference_timeout);
  src.get("blind_thrust_fraction", &s.blind_thrust_fraction);
  src.get("blind_duration", &s.blind_duration);
  src.get("blind_rate_cancel_time", &s.blind_rate_cancel_time);
  src.get("descent_speed", &s.descent_speed);
  src.get("touchdown_lag", &s.touchdown_lag);
  src.get("nominal_fallback", &s.nominal_fallback);
  src.get("time_jump_tolerance", &s.time_jump_tolerance);
  src.get("disturbance_feedback", &s.disturbance_feedback);
  if (src.has("disturbance_feedback_cutoff"))
    throw std::runtime_error("`" + src.where() + "/disturbance_feedback_cutoff` is now `" + src.where() +
                             "/disturbance_feedback_shaping/cutoff_hz`");
  {  // ~disturbance_feedback_shaping/ (include/aerial_phri/control/disturbance_feedback.h)
    DisturbanceFeedbackParams& f = s.disturbance_feedback_shaping;
    const std::string k = "disturbance_feedback_shaping/";
    src.get(k + "gain", &f.gain);
    src.get(k + "lead", &f.lead);
    src.get(k + "lag", &f.lag);
    src.get(k + "cutoff_hz", &f.cutoff_hz);
    src.get(k + "persistence", &f.persistence);
    src.get(k + "ramp", &f.ramp);
    src.get(k + "deadband_force", &f.deadband_force);
    src.get(k + "deadband_torque", &f.deadband_torque);
    const std::string e = f.validate(src.where() + "/" + k);  // the full key, as the tests name it
    if (!e.empty()) throw std::runtime_error(e);
  }
  src.get("estimate_timeout", &s.estimate_timeout);
  src.get("estimate_max_force", &s.estimate_max_force);
  src.get("estimate_max_torque", &s.estimate_max_torque);
  ReferenceLimitsParams& lp = s.limits;
  vector3(src, "reference_limits/workspace_min", "x, y, z in m, world", &lp.workspace_min_W);
  vector3(src, "reference_limits/workspace_max", "x, y, z in m, world", &lp.workspace_max_W);
  src.get("reference_limits/max_speed", &lp.max_speed);
  src.get("reference_limits/max_acceleration", &lp.max_acceleration);
  src.get("reference_limits/max_tilt", &lp.max_tilt);
  LossOfControlParams& lc = s.loss_of_control;
  src.get("loss_of_control/enabled", &lc.enabled);
  src.get("loss_of_control/max_tilt", &lc.max_tilt);
  src.get("loss_of_control/tilt_time", &lc.tilt_time);
  src.get("loss_of_control/max_rate", &lc.max_rate);
  src.get("loss_of_control/rate_time", &lc.rate_time);
  src.get("loss_of_control/impact_speed", &lc.impact_speed);
  src.get("loss_of_control/impact_window", &lc.impact_window);
  src.get("loss_of_control/impact_altitude", &lc.impact_altitude);
  src.get("loss_of_control/ground_z", &lc.ground_z);
  src.get("loss_of_control/saturation_time", &lc.saturation_time);
  src.get("loss_of_control/runaway_distance", &lc.runaway_distance);
  src.get("loss_of_control/runaway_time", &lc.runaway_time);
  GeofenceParams& gf = s.geofence;
  src.get("geofence/enabled", &gf.enabled);
  src.get("geofence/margin", &gf.margin);
  src.get("geofence/dwell", &gf.dwell);
  gf.workspace_min_W = lp.workspace_min_W;  // the fence is the reference workspace + margin
  gf.workspace_max_W = lp.workspace_max_W;
  ControllerHapticSettings& h = s.haptic;
  src.get("haptic", &h.enabled);
  src.get("haptic_start", &h.start);
  src.get("haptic_timeout", &h.timeout);
  src.get("haptic_release_force", &h.release_force);
  src.get("haptic_release_filter", &h.release_filter);
  if (h.enabled) {  // the haptic keys are read (and refused by name) only in haptic mode, as before
    vector3(src, "haptic_handle_point", "m, body frame, from the CoM", &h.renderer.handle_point_B);
    std::string lateral = "force";
    src.get("haptic_quad_lateral", &lateral);
    if (!h.renderer.setQuadLateral(lateral))
      throw std::runtime_error("`" + src.where() + "/haptic_quad_lateral` must be force or moment, got '" + lateral +
                               "'");
    src.get("haptic_max_force", &h.renderer.max_force);
    src.get("haptic_max_torque", &h.renderer.max_torque);
    src.get("haptic_release_dwell", &h.hold.dwell);
    src.get("haptic_release_share", &h.hold.release_share);
    src.get("haptic_hold_share", &h.hold.hold_share);
    for (const std::string& e : {h.renderer.validate(), h.hold.validate()})
      if (!e.empty()) throw std::runtime_error("`" + src.where() + "/" + e.substr(1));
  }
  const std::string e = s.validate();
  if (!e.empty()) throw std::runtime_error(src.where() + ": " + e);
  return s;
}

}  // namespace lockstep
}  // namespace aerial_phri
