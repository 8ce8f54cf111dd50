// HoverTrim: the hover thrust and trim torque for the blind failsafe, a low-pass of what the rotors
// held, each value weighted by the time it was held (hover_trim.h). Exact arithmetic of a
// first-order filter, alpha = 1 - exp(-dt / T), checked against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "aerial_phri/control/hover_trim.h"

namespace aerial_phri {
namespace {

TEST(HoverTrim, FirstHeldWrenchIsTheEstimateThenEachCountsForTheTimeItWasHeld) {
  HoverTrim trim(1.0);
  EXPECT_FALSE(trim.learnt());
  trim.update(0.002);  // nothing was held: no sample
  EXPECT_FALSE(trim.learnt());
  trim.hold(28.0, Eigen::Vector3d(0.01, 0.0, 0.0), true);
  trim.update(0.002);
  ASSERT_TRUE(trim.learnt());
  EXPECT_DOUBLE_EQ(trim.thrust(), 28.0);
  EXPECT_DOUBLE_EQ(trim.torque_B().x(), 0.01);
  // A starved controller: 0.1 s without an answer (the rotors hold 0.01 N m), then a large
  // correction (0.05 N m) held for only 2 ms before the next answer. The correction weighs 2 ms.
  trim.hold(28.0, Eigen::Vector3d(0.01, 0.0, 0.0), true);
  trim.update(0.1);
  trim.hold(28.0, Eigen::Vector3d(0.05, 0.0, 0.0), true);
  trim.update(0.002);
  const double expected = 0.01 + (1.0 - std::exp(-0.002)) * (0.05 - 0.01);  // 0.01008 N m
  std::printf("[hover_trim] after the correction: %.6f N m (weighted by the 0.1 s gap before it it would be "
              "%.6f N m)\n", trim.torque_B().x(), 0.01 + (1.0 - std::exp(-0.1)) * (0.05 - 0.01));
  EXPECT_NEAR(trim.torque_B().x(), expected, 1e-12);
}

TEST(HoverTrim, IntervalsNotValidOrNotHeldAreSkipped) {
  HoverTrim trim(1.0);
  trim.hold(28.0, Eigen::Vector3d(0.0, 0.01, 0.0), true);
  trim.update(0.002);
  trim.hold(40.0, Eigen::Vector3d(0.0, 0.5, 0.0), false);  // clipped: not a hover sample
  trim.update(0.5);
  trim.update(0.5);  // no answer in between: the previous hold was consumed
  EXPECT_DOUBLE_EQ(trim.thrust(), 28.0);
  EXPECT_DOUBLE_EQ(trim.torque_B().y(), 0.01);
  // A constant hold converges to itself, one time constant leaves exp(-1) of the old error.
  trim.hold(30.0, Eigen::Vector3d(0.0, 0.03, 0.0), true);
  for (int k = 0; k < 500; ++k) {
    trim.update(0.002);
    trim.hold(30.0, Eigen::Vector3d(0.0, 0.03, 0.0), true);
  }
  EXPECT_NEAR(trim.thrust(), 30.0 - 2.0 * std::exp(-1.0), 1e-9);
  EXPECT_NEAR(trim.torque_B().y(), 0.03 - 0.02 * std::exp(-1.0), 1e-12);
}

TEST(HoverTrim, RejectsANonPositiveTimeConstant) {
  EXPECT_THROW(HoverTrim(0.0), std::invalid_argument);
  EXPECT_THROW(HoverTrim(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace aerial_phri
