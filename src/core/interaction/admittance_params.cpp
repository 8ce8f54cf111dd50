#include "aerial_phri/interaction/admittance_params.h"

#include "aerial_phri/common/live_param_table.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace aerial_phri {

namespace {

// The range of admittance/<key>[index] from the shared table (live_param_table.h).
std::string check(const char* key, int index, double v) {
  return checkLiveParam("admittance", key, "admittance/", index, v);
}

}  // namespace

std::string AdmittanceParams::validate() const {
  // Ranges: include/aerial_phri/common/live_param_table.h (shared with cfg/Admittance.cfg).
  for (int i = 0; i < 6; ++i) {
    for (const std::string& e :
         {check("mass", i, mass(i)), check("damping", i, damping(i)), check("stiffness", i, stiffness(i)),
          check("max_displacement", i, max_displacement(i)), check("max_velocity", i, max_velocity(i))})
      if (!e.empty()) return e;
  }
  for (const std::string& e :
       {check("force_deadband", 0, force_deadband), check("torque_deadband", 0, torque_deadband),
        check("max_force", 0, max_force), check("max_torque", 0, max_torque)})
    if (!e.empty()) return e;
  if (force_deadband >= max_force) return "`admittance/force_deadband` must be < `admittance/max_force`";
  if (torque_deadband >= max_torque)
    return "`admittance/torque_deadband` must be < `admittance/max_torque`";
  return "";
}

void AdmittanceParams::setDampingRatio(const Vector6d& zeta) {
  for (int i = 0; i < 6; ++i) damping(i) = 2.0 * zeta(i) * std::sqrt(stiffness(i) * mass(i));
}

AdmittanceParams::Vector6d AdmittanceParams::dampingRatio() const {
  Vector6d z;
  for (int i = 0; i < 6; ++i) {
    const double c = 2.0 * std::sqrt(stiffness(i) * mass(i));
    z(i) = c > 0.0 ? damping(i) / c : std::numeric_limits<double>::infinity();
  }
  return z;
}

double* AdmittanceParams::member(const std::string& key, int index) {
  Vector6d* v = key == "mass" ? &mass : key == "damping" ? &damping : key == "stiffness" ? &stiffness
              : key == "max_displacement" ? &max_displacement : key == "max_velocity" ? &max_velocity : nullptr;
  if (v) return index >= 0 && index < 6 ? &(*v)(index) : nullptr;
  if (index != 0) return nullptr;
  if (key == "force_deadband") return &force_deadband;
  if (key == "torque_deadband") return &torque_deadband;
  if (key == "max_force") return &max_force;
  if (key == "max_torque") return &max_torque;
  return nullptr;
}

std::string AdmittanceParams::fromMap(const std::map<std::string, std::vector<double>>& values) {
  auto vec6 = [&](const std::string& key, const std::vector<double>& v, Vector6d* out) -> std::string {
    if (v.size() != 6)
      return "`admittance/" + key + "` needs 6 values (x, y, z, roll, pitch, yaw), got " +
             std::to_string(v.size());
    for (int i = 0; i < 6; ++i) (*out)(i) = v[i];
    return "";
  };
  auto scalar = [&](const std::string& key, const std::vector<double>& v, double* out) -> std::string {
    if (v.size() != 1) return "`admittance/" + key + "` must be one number";
    *out = v[0];
    return "";
  };
  if (values.count("damping") && values.count("damping_ratio"))
    return "`admittance/damping` and `admittance/damping_ratio` exclude each other";
  for (const auto& kv : values) {
    const std::string& k = kv.first;
    std::string e;
    if (k == "mass") e = vec6(k, kv.second, &mass);
    else if (k == "stiffness") e = vec6(k, kv.second, &stiffness);
    else if (k == "damping") e = vec6(k, kv.second, &damping);
    else if (k == "damping_ratio") continue;  // after mass and stiffness, below
    else if (k == "max_displacement") e = vec6(k, kv.second, &max_displacement);
    else if (k == "max_velocity") e = vec6(k, kv.second, &max_velocity);
    else if (k == "force_deadband") e = scalar(k, kv.second, &force_deadband);
    else if (k == "torque_deadband") e = scalar(k, kv.second, &torque_deadband);
    else if (k == "max_force") e = scalar(k, kv.second, &max_force);
    else if (k == "max_torque") e = scalar(k, kv.second, &max_torque);
    else e = "unknown key `admittance/" + k + "`";
    if (!e.empty()) return e;
  }
  auto it = values.find("damping_ratio");
  if (it != values.end()) {
    Vector6d zeta;
    const std::string e = vec6("damping_ratio", it->second, &zeta);
    if (!e.empty()) return e;
    for (int i = 0; i < 6; ++i) {
      const std::string c = check("damping_ratio", i, zeta(i));
      if (!c.empty()) return c;
    }
    setDampingRatio(zeta);
  } else if (!values.count("damping") && (values.count("mass") || values.count("stiffness"))) {
    setDampingRatio(Vector6d::Ones());  // critically damped unless told otherwise
  }
  return "";
}

}  // namespace aerial_phri
