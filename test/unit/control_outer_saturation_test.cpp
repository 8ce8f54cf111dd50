// Outer-loop saturation of the fully-actuated laws (PX4 PositionControl style): a far reference
// is flown at position/v_max with at most position/a_max, not at the rotors' full lateral
// authority. Closed loop: 500 Hz control, 1 kHz rk4Step with the motor model, one-period command
// delay, noise-free, hexarotor with the shipped gains (v_max 1 m/s, a_max 1.5 m/s^2 lateral, the
// velocity setpoint braking at a_max / 2). Before: no bound, a 10 m step was flown at full
// lateral authority (allocation saturated).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "aerial_phri/control/feedback_linearization_controller.h"
#include "hover_loop.h"

using namespace aerial_phri;

namespace {

struct FarStep {
  double max_speed = 0;       // m/s, |v| over the run
  double overshoot = 0;       // m, past the goal along the step
  double arrival = -1;        // s, first time within 1 cm of the goal
  double max_tilt = 0;        // rad: a fully-actuated vehicle should stay level
  int saturated_steps = 0;    // allocation saturated
};

FarStep tenMetreStep(const std::string& law, const Eigen::Vector3d& dir) {
  test::HoverLoop loop("hexarotor_tilted", law);
  ClosedLoopHarness& h = loop.harness;
  const Eigen::Vector3d p0 = loop.reference.p_W;
  loop.reference.p_W = p0 + 10.0 * dir;
  FarStep out;
  while (h.time() < 20.0 - 1e-9) {
    h.step(loop.reference);
    const MultirotorState& x = h.state();
    out.max_speed = std::max(out.max_speed, x.v_W.norm());
    out.overshoot = std::max(out.overshoot, (x.p_W - p0).dot(dir) - 10.0);
    if (out.arrival < 0 && (x.p_W - loop.reference.p_W).norm() < 0.01) out.arrival = h.time();
    out.max_tilt = std::max(out.max_tilt, std::acos(std::min(1.0, x.R_W_B()(2, 2))));
    out.saturated_steps += loop.allocator.saturated();
  }
  return out;
}

}  // namespace

// Given a 10 m step (x, and diagonally in x-y), the speed never exceeds v_max = 1 m/s plus a
// margin, the vehicle arrives (within 1 cm) and the position integral has not wound up.
TEST(ControlOuterSaturation, TenMetreStepFlownAtMaxSpeed) {
  const Eigen::Vector3d dirs[2] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d(1, 1, 0).normalized()};
  const char* names[2] = {"x", "xy"};
  for (const std::string law : {"feedback_linearization", "super_twisting"}) {
    for (int d = 0; d < 2; ++d) {
      const FarStep r = tenMetreStep(law, dirs[d]);
      std::printf("%-22s 10 m step %-2s: max speed %.3f m/s (v_max 1.0 per axis), overshoot %.4f m, "
                  "within 1 cm after %.2f s, max tilt %.4f rad, allocation saturated in %d steps\n",
                  law.c_str(), names[d], r.max_speed, r.overshoot, r.arrival, r.max_tilt,
                  r.saturated_steps);
      // v_max is a per-axis box scaled keeping direction: |v| <= 1 m/s along x, sqrt(2) along
      // the diagonal. Margin 5 % for the transient at the start of the cruise.
      const double v_limit = d == 0 ? 1.0 : std::sqrt(2.0);
      EXPECT_LT(r.max_speed, 1.05 * v_limit) << law << " " << names[d];
      EXPECT_GT(r.max_speed, 0.95 * v_limit) << law << " " << names[d];  // it does cruise
      EXPECT_GT(r.arrival, 0.0) << law;
      EXPECT_LT(r.arrival, d == 0 ? 11.5 : 8.8) << law;  // measured 10.7-11.0 s (x), 7.8-8.1 s (xy)
      // No integral wind-up during the cruise, and the braking curve stops it: measured 1.6 / 2.3 cm
      // (feedback_linearization: no feedforward of the curve) and 0.2 mm (super_twisting).
      EXPECT_LT(r.overshoot, law == "feedback_linearization" ? 0.03 : 0.002) << law;
      EXPECT_EQ(r.saturated_steps, 0) << law;  // a_max keeps the rotors inside their range
    }
  }
}

// Given a far reference, the commanded acceleration (the law's force over the model mass, minus
// gravity) stays within a_max, and the integral holds while the bound is active.
TEST(ControlOuterSaturation, CommandedAccelerationBoundedAndIntegralHeld) {
  const VehicleParams p = test::loadVehicle("hexarotor_tilted");
  FeedbackLinearizationController c(p, FeedbackLinearizationGains());
  ControlState x;
  x.p_W = Eigen::Vector3d(0, 0, 1);
  ControlReference r;
  r.p_W = Eigen::Vector3d(10, 5, 1);
  ASSERT_TRUE(c.update(x, r, 0.002));
  EXPECT_TRUE(c.outerLoopSaturated());
  EXPECT_EQ(c.positionIntegral(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d a_c =
      x.R_W_B * c.force_B() / p.mass - kGravity * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a_max = FeedbackLinearizationGains().position_a_max;
  EXPECT_LE(a_c.x(), a_max.x() + 1e-9);
  EXPECT_LE(std::abs(a_c.y()), a_max.y() + 1e-9);
  EXPECT_NEAR(a_c.y() / a_c.x(), 0.5, 1e-9);  // the direction is kept
  // Near the reference nothing saturates and the law is the plain PID of Rajappa's thesis §5.3.
  r.p_W = Eigen::Vector3d(0.01, 0, 1);
  ASSERT_TRUE(c.update(x, r, 0.002));
  EXPECT_FALSE(c.outerLoopSaturated());
  const FeedbackLinearizationGains g;
  const Eigen::Vector3d a_pd = x.R_W_B * c.force_B() / p.mass - kGravity * Eigen::Vector3d::UnitZ();
  // (the integral advances before it is used: int = -e_p dt)
  EXPECT_NEAR(a_pd.x(), g.position_kp.x() * 0.01 + g.position_ki.x() * 0.01 * 0.002, 1e-9);
}
