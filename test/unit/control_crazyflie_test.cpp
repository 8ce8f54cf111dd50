// Crazyflie-class quadrotor, 0.5 m position steps (the haptic-interface paper experiments 1-2), closed loop:
// 500 Hz control, 1 kHz rk4Step with the motor model (time constant 0.072 s), one-period delay.
#include <gtest/gtest.h>

#include <cmath>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/closed_loop_harness.h"
#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/model/urdf_loader.h"
#include "hover_loop.h"

using namespace aerial_phri;

namespace {

struct StepMetrics {
  double overshoot = 0;   // fraction of the step
  double settle = 0;      // s, last exit from the 2 % band
  double rise90 = -1;     // s, first time at 90 % of the step
  double max_cross = 0;   // m, largest deviation on the axes not stepped
};

// Hovers 12 s (the integrators take up any model mismatch: geometric's, held while moving, needs
// about 10 s for a model 10 % light), then steps the reference by `step` (world, m) and measures
// the step's direction for 6 s.
StepMetrics runStep(const std::string& vehicle, const std::string& law, const Eigen::Vector3d& step,
                    double model_scale) {
  test::HoverLoop loop(vehicle, law, model_scale);
  ClosedLoopHarness& h = loop.harness;
  ControlReference& r = loop.reference;
  while (h.time() < 12.0) h.step(r);
  const Eigen::Vector3d p0 = h.state().p_W;
  r.p_W += step;
  const Eigen::Vector3d dir = step.normalized();
  const double size = step.norm();
  StepMetrics m;
  double peak = 0;
  const double t0 = h.time();
  while (h.time() < t0 + 6.0) {
    h.step(r);
    const Eigen::Vector3d d = h.state().p_W - p0;
    const double y = d.dot(dir);
    const double t = h.time() - t0;
    peak = std::max(peak, y);
    if (m.rise90 < 0 && y >= 0.9 * size) m.rise90 = t;
    if (std::abs(y - size) > 0.02 * size) m.settle = t;
    m.max_cross = std::max(m.max_cross, (d - y * dir).norm());
  }
  m.overshoot = (peak - size) / size;
  return m;
}

}  // namespace

// For each quadrotor law and layout: a 0.5 m step along x, along z and diagonally in x-y
// overshoots < 15 % and settles in the 2 % band in < 4 s (the requirement); also with the
// controller's model 10 % lighter than the vehicle (the rostest's mismatch). Measured: overshoot
// <= 4.5 %, settling <= 3.05 s (geometric, whose always-running integral adds a slow tail),
// cross-axis <= 13.7 mm; asserted with a margin above that, so a regression fails.
TEST(ControlCrazyflie, PositionStepOvershootAndSettling) {
  const Eigen::Vector3d steps[3] = {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0, 0.5),
                                    Eigen::Vector3d(0.5, 0.5, 0)};
  const char* step_names[3] = {"x", "z", "xy"};
  for (const std::string vehicle : {"crazyflie_plus", "crazyflie_x"}) {
    for (const std::string law : {"cascaded_pid", "geometric"}) {
      for (const double scale : {1.0, 0.9}) {
        for (int s = 0; s < 3; ++s) {
          const StepMetrics m = runStep(vehicle, law, steps[s], scale);
          std::printf("%-14s %-12s model x%.1f step %-2s: overshoot %5.1f %% (req. < 15 %%), rise90 %.2f s, settled (2 %%) %.2f s (req. < 4 s), max cross-axis %.4f m\n",
                      vehicle.c_str(), law.c_str(), scale, step_names[s], 100 * m.overshoot, m.rise90,
                      m.settle, m.max_cross);
          EXPECT_LT(m.overshoot, 0.06) << vehicle << " " << law << " " << step_names[s];
          EXPECT_GT(m.rise90, 0.0);
          EXPECT_LT(m.settle, 3.5) << vehicle << " " << law << " " << step_names[s];
          EXPECT_LT(m.rise90, 1.6) << vehicle << " " << law << " " << step_names[s];  // <= 1.40 s
          EXPECT_LT(m.max_cross, 0.02) << vehicle << " " << law << " " << step_names[s];
        }
      }
    }
  }
}
