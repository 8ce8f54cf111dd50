// Thrust curve (PX4 THR_MDL_FAC model): end points, both limits of k, inverse, monotone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "aerial_phri/bridge/thrust_curve.h"

using namespace aerial_phri::bridge;

TEST(BridgeThrustCurve, LinearInSpeedWhenFactorIsOne) {
  ThrustCurve c({754.0, 1.0, 0.0});
  EXPECT_NEAR(c.normalisedFromOmega(0.0), 0.0, 1e-12);
  EXPECT_NEAR(c.normalisedFromOmega(377.0), 0.5, 1e-12);
  EXPECT_NEAR(c.normalisedFromOmega(754.0), 1.0, 1e-12);
  EXPECT_NEAR(c.normalisedFromOmega(2000.0), 1.0, 1e-12);  // clamped
}

TEST(BridgeThrustCurve, LinearInThrustWhenFactorIsZero) {
  ThrustCurve c({754.0, 0.0, 0.0});
  // Half the speed is a quarter of the thrust, so a quarter of the output.
  EXPECT_NEAR(c.normalisedFromOmega(377.0), 0.25, 1e-12);
}

TEST(BridgeThrustCurve, InverseAndMonotoneForIntermediateFactor) {
  ThrustCurve c({412.0 * 1.8, 0.3, 40.0});
  double last = -1.0;
  for (double u = 0.0; u <= 1.0; u += 0.01) {
    const double omega = c.omegaFromNormalised(u);
    EXPECT_NEAR(c.normalisedFromOmega(omega), u, 1e-9);
    EXPECT_GT(omega, last);
    last = omega;
    // f(u) = (1 - k) u + k u^2 (PX4 docs): thrust fraction = (omega / omega_max)^2.
    EXPECT_NEAR(std::pow(omega / c.params().omega_max, 2), 0.7 * u + 0.3 * u * u, 1e-9);
  }
  EXPECT_NEAR(c.normalisedFromForce(40.0), 1.0, 1e-12);
  EXPECT_NEAR(c.normalisedFromForce(-40.0), -1.0, 1e-12);
  EXPECT_NEAR(c.normalisedFromForce(-20.0), -c.normalisedFromThrustFraction(0.5), 1e-12);
}

TEST(BridgeThrustCurve, InverseKeepsItsDigitsAtSmallThrust) {
  // Given the curve f(u) = (1 - k) u + k u^2 at small thrust fractions, where the textbook root
  // (-(1 - k) + sqrt((1 - k)^2 + 4 k f)) / (2 k) subtracts two nearly equal numbers,
  // when inverted, then f(u(f)) = f to rounding (relative 1e-14) for every f down to 1e-15 and k
  // down to 1e-12 (the old form: relative errors up to 1 at k = 1e-6, 1e-2 at k = 0.5, printed beside).
  for (double k : {1e-12, 1e-6, 0.3, 0.5, 1.0 - 1e-9}) {
    ThrustCurve c({754.0, k, 0.0});
    double worst = 0.0, worst_old = 0.0;
    for (double f = 1e-15; f <= 1.0; f *= 3.7) {
      const double u = c.normalisedFromThrustFraction(f);
      const double f_back = (1.0 - k) * u + k * u * u;  // in double, without the clamp
      worst = std::max(worst, std::abs(f_back - f) / f);
      const double b = 1.0 - k, u_old = (-b + std::sqrt(b * b + 4.0 * k * f)) / (2.0 * k);
      worst_old = std::max(worst_old, std::abs((1.0 - k) * u_old + k * u_old * u_old - f) / f);
    }
    std::printf("k = %g: worst relative error of f(u(f)) %.2e (old form %.2e), bound 1e-14\n", k, worst,
                worst_old);
    EXPECT_LT(worst, 1e-14) << "k = " << k;
  }
  // Series at f -> 0: u = f / b - k f^2 / b^3 + ..., b = 1 - k.
  ThrustCurve c({754.0, 0.5, 0.0});
  EXPECT_NEAR(c.normalisedFromThrustFraction(1e-12) / 2e-12, 1.0 - 0.5 * 1e-12 * 4.0, 1e-15);
  // k = 1, f = 0: u = 0 (no 0/0).
  EXPECT_EQ(ThrustCurve({754.0, 1.0, 0.0}).normalisedFromThrustFraction(0.0), 0.0);
}

TEST(BridgeThrustCurve, ValidateNamesTheParameter) {
  EXPECT_EQ(ThrustCurveParams({0.0, 0.5, 1.0}).validate("thrust_curve", true),
            "thrust_curve/omega_max must be in (0, 1e5] rad/s");
  EXPECT_EQ(ThrustCurveParams({100.0, 1.5, 1.0}).validate("thrust_curve", true),
            "thrust_curve/model_factor must be in [0, 1]");
  EXPECT_EQ(ThrustCurveParams({100.0, 0.5, NAN}).validate("thrust_curve", true),
            "thrust_curve/max_thrust must be in (0, 1e5] N");
  EXPECT_EQ(ThrustCurveParams({100.0, 0.5, 0.0}).validate("thrust_curve", false), "");
}
