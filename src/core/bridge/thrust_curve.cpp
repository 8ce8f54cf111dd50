// PX4 thrust model (THR_MDL_FAC), see thrust_curve.h.
#include "aerial_phri/bridge/thrust_curve.h"

#include <algorithm>
#include <cmath>

namespace aerial_phri {
namespace bridge {

std::string ThrustCurveParams::validate(const std::string& prefix, bool need_max_thrust) const {
  if (!std::isfinite(omega_max) || omega_max <= 0.0 || omega_max > 1e5)
    return prefix + "/omega_max must be in (0, 1e5] rad/s";
  if (!std::isfinite(model_factor) || model_factor < 0.0 || model_factor > 1.0)
    return prefix + "/model_factor must be in [0, 1]";
  if (need_max_thrust && (!std::isfinite(max_thrust) || max_thrust <= 0.0 || max_thrust > 1e5))
    return prefix + "/max_thrust must be in (0, 1e5] N";
  return "";
}

double ThrustCurve::thrustFraction(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  const double k = p_.model_factor;
  return (1.0 - k) * u + k * u * u;
}

double ThrustCurve::normalisedFromThrustFraction(double f) const {
  f = std::clamp(f, 0.0, 1.0);
  const double k = p_.model_factor;
  if (k == 0.0) return f;
  // Root of k u^2 + b u - f = 0 in the form without cancellation: (-b + sqrt(b^2 + 4kf)) / (2k)
  // subtracts two nearly equal numbers when 4kf << b^2 (small thrust) and loses digits; multiplying
  // by its conjugate gives the same root as 2f / (b + sqrt(b^2 + 4kf)), a sum of positives.
  const double b = 1.0 - k;
  const double den = b + std::sqrt(b * b + 4.0 * k * f);
  if (den <= 0.0) return 0.0;  // k = 1 and f = 0
  return std::clamp(2.0 * f / den, 0.0, 1.0);
}

double ThrustCurve::normalisedFromOmega(double omega) const {
  const double s = std::clamp(omega / p_.omega_max, 0.0, 1.0);
  return normalisedFromThrustFraction(s * s);
}

double ThrustCurve::omegaFromNormalised(double u) const {
  return p_.omega_max * std::sqrt(thrustFraction(u));
}

double ThrustCurve::normalisedFromForce(double force) const {
  const double u = normalisedFromThrustFraction(std::abs(force) / p_.max_thrust);
  return force < 0.0 ? -u : u;
}

}  // namespace bridge
}  // namespace aerial_phri
