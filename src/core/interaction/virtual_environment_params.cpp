#include "aerial_phri/interaction/virtual_environment_params.h"

#include <cmath>
#include <sstream>

namespace aerial_phri {

namespace {

std::string mustBe(const std::string& key, const char* what, double v) {
  std::ostringstream os;
  os << "`virtual_environment/" << key << "` must be " << what << ", got " << v;
  return os.str();
}

std::string nonNegative(const std::string& key, double v) {
  return (std::isfinite(v) && v >= 0.0) ? "" : mustBe(key, ">= 0", v);
}

std::string finiteVector(const std::string& key, const Eigen::Vector3d& v, double max_norm) {
  if (v.allFinite() && v.norm() <= max_norm) return "";
  std::ostringstream os;
  os << "`virtual_environment/" << key << "` must be finite with norm <= " << max_norm << ", got ["
     << v.transpose() << "]";
  return os.str();
}

}  // namespace

std::string VirtualEnvironmentParams::validate() const {
  for (size_t i = 0; i < walls.size(); ++i) {
    const VirtualWallParams& w = walls[i];
    const std::string k = "walls[" + std::to_string(i) + "]/";
    for (const std::string& e : {finiteVector(k + "point", w.point_W, 1e4),
                                 nonNegative(k + "stiffness", w.stiffness),
                                 nonNegative(k + "damping", w.damping)})
      if (!e.empty()) return e;
    const double n = w.normal_W.norm();
    if (!w.normal_W.allFinite() || !(n >= 0.5 && n <= 2.0))
      return mustBe(k + "normal", "a finite unit vector (norm in [0.5, 2]); its norm is", n);
  }
  if (spring_enabled) {
    const VirtualSpringParams& s = spring;
    for (const std::string& e : {finiteVector("spring/anchor_position", s.anchor_position_W, 1e4),
                                 nonNegative("spring/stiffness", s.stiffness),
                                 nonNegative("spring/damping", s.damping),
                                 nonNegative("spring/rotational_stiffness", s.rotational_stiffness),
                                 nonNegative("spring/rotational_damping", s.rotational_damping)})
      if (!e.empty()) return e;
    const double qn = s.anchor_orientation_W.coeffs().norm();
    if (!s.anchor_orientation_W.coeffs().allFinite() || std::abs(qn - 1.0) > 0.1)
      return mustBe("spring/anchor_orientation", "a unit quaternion; its norm is", qn);
  }
  for (const std::string& e : {nonNegative("viscous/damping", viscous_damping),
                               nonNegative("viscous/rotational_damping", viscous_rotational_damping)})
    if (!e.empty()) return e;
  if (!(std::isfinite(max_force) && max_force > 0.0)) return mustBe("max_force", "> 0", max_force);
  if (!(std::isfinite(max_torque) && max_torque > 0.0)) return mustBe("max_torque", "> 0", max_torque);
  return "";
}

}  // namespace aerial_phri
