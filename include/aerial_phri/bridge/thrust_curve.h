#pragma once
/**
 * @file thrust_curve.h
 * @brief Rotor speed (rad/s) and thrust (N) <-> normalised actuator output u in [0, 1].
 *
 * The curve is PX4's thrust model (parameter THR_MDL_FAC = k, docs.px4.io "Thrust curve"):
 *   thrust fraction  f(u) = T / T_max = (1 - k) u + k u^2,    k in [0, 1].
 * With rotor thrust T = kf Omega^2 the speed fraction is s = Omega / Omega_max = sqrt(f(u)), so
 *   k = 1: Omega proportional to u (an ESC that regulates speed, or a well-fitted mixer);
 *   k = 0: thrust proportional to u (PX4's default THR_MDL_FAC = 0).
 * Inverse: u = 2 f / ((1 - k) + sqrt((1 - k)^2 + 4 k f)) (the root (-(1 - k) + sqrt(...)) / (2 k)
 * rationalised: no cancellation at small f, and valid at k = 0, where it is u = f).
 * Configure k equal to the board's THR_MDL_FAC and omega_max to the rotor speed at u = 1 (measure
 * it: full throttle on a test stand, ESC telemetry). max_thrust (N) is the thrust that u = 1 gives
 * for one body axis at the attitude level (a quadrotor: n kf Omega_max^2).
 */
#include <string>

namespace aerial_phri {
namespace bridge {

struct ThrustCurveParams {
  double omega_max = 0.0;     ///< rad/s at u = 1, > 0
  double model_factor = 0.0;  ///< k (THR_MDL_FAC), in [0, 1]
  double max_thrust = 0.0;    ///< N at u = 1 (attitude level), > 0; 0 = unused (motor level)

  /// "" if valid, else a message naming the parameter under `prefix` (e.g. "thrust_curve").
  std::string validate(const std::string& prefix, bool need_max_thrust) const;
};

class ThrustCurve {
 public:
  explicit ThrustCurve(const ThrustCurveParams& params) : p_(params) {}

  /// f(u) for u in [0, 1] (clamped).
  double thrustFraction(double u) const;
  /// u(f) for f in [0, 1] (clamped).
  double normalisedFromThrustFraction(double f) const;
  /// u for a rotor speed Omega (rad/s, clamped to [0, omega_max]).
  double normalisedFromOmega(double omega) const;
  /// Omega (rad/s) for u.
  double omegaFromNormalised(double u) const;
  /// Signed: u in [-1, 1] for a force component (N), |F| / max_thrust through the curve.
  double normalisedFromForce(double force) const;

  const ThrustCurveParams& params() const { return p_; }

 private:
  ThrustCurveParams p_;
};

}  // namespace bridge
}  // namespace aerial_phri
