// readObserverSettings: the observer's settings from any ParamSource (node or batch runner).
#include "aerial_phri/lockstep/observer_settings.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace aerial_phri {
namespace lockstep {

namespace {

// A list of 6 numbers (fx fy fz tx ty tz); absent keeps *out.
void readVector6(const ParamSource& src, const std::string& key, Vector6d* out) {
  std::vector<double> v;
  try {
    if (!src.get(key, &v)) return;
  } catch (const std::runtime_error&) {
    src.fail(key, "must be a list of 6 numbers (fx fy fz tx ty tz)");
  }
  if (v.size() != 6) src.fail(key, "must be a list of 6 numbers (fx fy fz tx ty tz)");
  for (int i = 0; i < 6; ++i) (*out)(i) = v[i];
}

std::string range(const char* key, double v, double hi, const char* unit) {
  if (std::isfinite(v) && v > 0.0 && v <= hi) return "";
  std::ostringstream os;
  os << "`" << key << "` must be in (0, " << hi << "]" << unit << ", got " << v;
  return os.str();
}

}  // namespace

std::string ObserverSettings::validate() const {
  for (const std::string& e : {range("model_mass_scale", model_mass_scale, 10.0, ""),
                               range("model_inertia_scale", model_inertia_scale, 10.0, ""),
                               range("stale_timeout", stale_timeout, 10.0, " s")})
    if (!e.empty()) return e;
  return params.validate();
}

ObserverSettings readObserverSettings(const ParamSource& src) {
  ObserverSettings s;
  WrenchObserverParams& p = s.params;
  if (!src.get("mode", &p.mode)) src.fail("mode", "is not set (momentum | acceleration)");
  src.get("model_mass_scale", &s.model_mass_scale);
  src.get("model_inertia_scale", &s.model_inertia_scale);
  readVector6(src, "momentum/gain", &p.momentum_gain);
  readVector6(src, "acceleration/cutoff_hz", &p.acceleration_cutoff_hz);
  TareParams& t = p.tare;
  src.get("tare/automatic", &t.automatic);
  src.get("tare/min_altitude", &t.min_altitude);
  src.get("tare/max_speed", &t.max_speed);
  src.get("tare/max_rate", &t.max_rate);
  src.get("tare/min_thrust_share", &t.min_thrust_share);
  src.get("tare/max_change_force", &t.max_change_force);
  src.get("tare/max_change_torque", &t.max_change_torque);
  src.get("tare/max_push_force", &t.max_push_force);
  src.get("tare/max_push_torque", &t.max_push_torque);
  src.get("tare/hold_time", &t.hold_time);
  src.get("tare/window", &t.window);
  src.get("tare/force_frame", &t.force_frame);
  src.get("tare/residual_frame", &t.residual_frame);
  src.get("stale_timeout", &s.stale_timeout);
  const std::string error = s.validate();
  if (!error.empty()) throw std::runtime_error(error + " (parameters under " + src.where() + ")");
  return s;
}

}  // namespace lockstep
}  // namespace aerial_phri
