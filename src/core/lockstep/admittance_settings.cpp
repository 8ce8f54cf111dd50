// readAdmittanceSettings: the admittance's settings from any ParamSource (node or batch runner).
#include "aerial_phri/lockstep/admittance_settings.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace aerial_phri {
namespace lockstep {

namespace {

// A number or a list of numbers (AdmittanceParams::fromMap checks the length and names the key).
std::vector<double> numbers(const ParamSource& src, const std::string& key) {
  std::vector<double> v;
  try {
    src.get(key, &v);
    return v;
  } catch (const std::runtime_error&) {
  }
  double x = 0.0;
  try {
    src.get(key, &x);
  } catch (const std::runtime_error&) {
    src.fail(key, "must be a number or a list of numbers");
  }
  return {x};
}

}  // namespace

std::string AdmittanceSettings::validate() const {
  std::string e = params.validate();
  if (e.empty()) e = engagement.validate();
  if (!e.empty()) return e;
  std::ostringstream os;
  if (!std::isfinite(estimate_timeout) || estimate_timeout <= 0.0 || estimate_timeout > 1.0)
    os << "`estimate_timeout` must be in (0, 1] s, got " << estimate_timeout;
  else if (!std::isfinite(estimate_wait) || estimate_wait <= 0.0 || estimate_wait > 5.0)
    os << "`estimate_wait` must be in (0, 5] s, got " << estimate_wait;
  return os.str();
}

std::string AdmittanceSettings::describe() const {
  const AdmittanceParams& p = params;
  const AdmittanceEngagementParams& e = engagement;
  const auto z = p.dampingRatio();
  char ground[64] = "learnt while disarmed";
  if (!std::isnan(e.ground_height)) std::snprintf(ground, sizeof(ground), "%.3f m", e.ground_height);
  char b[768];
  std::snprintf(b, sizeof b,
                "%s, K = [%.3g %.3g %.3g | %.3g %.3g %.3g], zeta = [%.2f %.2f %.2f | %.2f %.2f %.2f], start %s; "
                "engages while %s, airborne (%.3g m above the ground reference, %s)%s, from t0 + %.1f s",
                p.shape_roll_pitch ? "fully actuated (6 axes)" : "underactuated (x, y, z, yaw)", p.stiffness(0),
                p.stiffness(1), p.stiffness(2), p.stiffness(3), p.stiffness(4), p.stiffness(5), z(0), z(1), z(2),
                z(3), z(4), z(5), compliant ? "compliant" : "stiff",
                e.require_controller_state ? "the controller is armed (controller/state)"
                                           : "the controller is armed (or none publishes controller/state)",
                e.airborne_height, ground, e.wait_for_tare ? ", after the observer's tare (wrench/bias)" : "",
                e.engage_after);
  return b;
}

AdmittanceSettings readAdmittanceSettings(const ParamSource& src) {
  AdmittanceSettings s;
  std::map<std::string, std::vector<double>> values;
  for (const char* key : {"mass", "stiffness", "damping", "damping_ratio", "force_deadband", "torque_deadband",
                          "max_displacement", "max_velocity", "max_force", "max_torque"})
    if (src.has(key)) values[key] = numbers(src, key);
  std::string error = s.params.fromMap(values);
  if (error.empty()) error = s.params.validate();
  if (!error.empty()) throw std::runtime_error(error + " (parameters under " + src.where() + ")");
  src.get("compliant", &s.compliant);
  src.get("estimate_timeout", &s.estimate_timeout);
  src.get("estimate_wait", &s.estimate_wait);
  src.get("lockstep", &s.lockstep);
  AdmittanceEngagementParams& e = s.engagement;
  src.get("engage_after", &e.engage_after);
  src.get("wait_for_tare", &e.wait_for_tare);
  src.get("require_controller_state", &e.require_controller_state);
  src.get("airborne_height", &e.airborne_height);
  src.get("ground_height", &e.ground_height);
  error = s.validate();
  if (!error.empty()) throw std::runtime_error(error + " (parameters under " + src.where() + ")");
  return s;
}

}  // namespace lockstep
}  // namespace aerial_phri
