// aerial_phri_batch's push trials (src/tools/batch/push_trial.h): deterministic per run whatever
// the thread, and physically right: compliant, the hexarotor yields like the admittance's spring
// (F/K); stiff, it holds. The bit-for-bit agreement with the ROS run is the rostest
// test/ros/batch/batch_reproduces_ros.test.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "batch_scenario.h"
#include "push_trial.h"

using namespace aerial_phri;
using namespace aerial_phri::batch;

namespace {

// A sweep trial as docs/batch.md runs it: hovering at 1 m, tare at 2.5 s, one 5 s push from
// 3.5-4 s, 15 s in all.
Scenario trialScenario(bool compliant) {
  ScenarioOptions o;
  o.pkg_dir = AERIAL_PHRI_SOURCE_DIR;
  o.pushes_file = "none";
  o.duration = 15.0;
  o.start_hovering = true;
  o.tare_at = 2.5;
  o.compliant = compliant;
  o.model_scale = 1.0;
  return loadScenario(o);
}

TrialRanges trialRanges() {
  TrialRanges r;
  r.push_duration = {5.0, 5.0};
  r.force = {1.0, 2.5};
  return r;
}

void expectSame(const TrialResult& a, const TrialResult& b) {
  EXPECT_EQ(a.force, b.force);
  EXPECT_EQ(a.peak_deviation, b.peak_deviation);
  EXPECT_EQ(a.displacement, b.displacement);
  EXPECT_EQ(a.estimate_error, b.estimate_error);
  EXPECT_TRUE(a.recovery_time == b.recovery_time || (std::isnan(a.recovery_time) && std::isnan(b.recovery_time)));
}

}  // namespace

TEST(BatchPushTrial, SameRunSameFiguresOnAnyThread) {
  // Given the same run index, when it runs alone or on two threads at once (one ODE world each),
  // then every figure is identical; another index (other push, other noise) differs.
  const Scenario sc = trialScenario(true);
  const TrialRanges ranges = trialRanges();
  const TrialResult alone0 = runTrial(sc, ranges, 0), alone1 = runTrial(sc, ranges, 1);
  TrialResult par0, par1;
  std::thread a([&] { par0 = runTrial(sc, ranges, 0); });
  std::thread b([&] { par1 = runTrial(sc, ranges, 1); });
  a.join();
  b.join();
  expectSame(alone0, par0);
  expectSame(alone1, par1);
  EXPECT_NE(alone0.peak_deviation, alone1.peak_deviation);
}

TEST(BatchPushTrial, CompliantYieldsLikeTheSpringAndReturns) {
  // Requirement (issue 9, config/hexarotor_tilted_admittance.yaml): compliant, a held push moves
  // the vehicle F/K (K 30 N/m) and it comes back after the release.
  const Scenario sc = trialScenario(true);
  const TrialRanges ranges = trialRanges();
  for (size_t run = 0; run < 4; ++run) {
    const TrialResult r = runTrial(sc, ranges, run);
    const double ratio = r.displacement / r.f_over_k;
    std::printf("[batch] compliant run %zu: |F| %.2f N, displacement %.1f mm vs F/K %.1f mm (ratio %.3f; "
                "requirement 1), back within 1 cm %.2f s after release, estimate error %.1f %% of |F|\n",
                run, r.force, 1e3 * r.displacement, 1e3 * r.f_over_k, ratio, r.recovery_time,
                100 * r.estimate_error / r.force);
    EXPECT_TRUE(r.tared);
    // Measured 0.93-0.99 after the 5 s hold (the observer's 1.25 s time constant): +-0.08.
    EXPECT_GT(ratio, 0.85);
    EXPECT_LT(ratio, 1.07);
    EXPECT_TRUE(std::isfinite(r.recovery_time));  // back within 1 cm before the end
    EXPECT_LT(r.estimate_error / r.force, 0.12);   // measured 7.3-9.1 %
  }
}

TEST(BatchPushTrial, StiffHolds) {
  // Stiff: the admittance passes the nominal reference through; the controller rejects the push
  // (README: 1.5 N moves it 5.2 mm, a tenth of F/K).
  const Scenario sc = trialScenario(false);
  const TrialRanges ranges = trialRanges();
  for (size_t run = 0; run < 4; ++run) {
    const TrialResult r = runTrial(sc, ranges, run);
    const double ratio = r.displacement / r.f_over_k;
    std::printf("[batch] stiff run %zu: |F| %.2f N, displacement %.1f mm vs F/K %.1f mm (ratio %.3f), peak %.1f mm\n",
                run, r.force, 1e3 * r.displacement, 1e3 * r.f_over_k, ratio, 1e3 * r.peak_deviation);
    EXPECT_LT(std::abs(ratio), 0.03);  // measured 0.001-0.003 (disturbance feedback cancels the push)
  }
}

TEST(BatchScenario, BadScenarioIsRefusedNamingTheFileAndKey) {
  // A scenario the nodes would refuse at start-up stops the runner with the file and key named.
  auto message = [](ScenarioOptions o) -> std::string {
    o.pkg_dir = AERIAL_PHRI_SOURCE_DIR;
    try {
      loadScenario(o);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  ScenarioOptions o;
  o.vehicle = "no_such_vehicle";
  EXPECT_NE(message(o).find("no_such_vehicle.urdf"), std::string::npos) << message(o);
  o = ScenarioOptions();
  o.observer = "kalman";
  EXPECT_NE(message(o).find("observer"), std::string::npos) << message(o);
  o = ScenarioOptions();
  o.model_scale = 0.0;
  EXPECT_NE(message(o).find("model scale"), std::string::npos) << message(o);
  // A push the simulator would reject (1e6 N: beyond push/max_force) is refused by name.
  const std::string path = ::testing::TempDir() + "batch_bad_pushes.yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("pushes:\n  - {t: 1.0, force: [1.0e6, 0, 0], duration: 1.0}\n", f);
    std::fclose(f);
  }
  o = ScenarioOptions();
  o.pushes_file = path;
  const std::string m = message(o);
  EXPECT_NE(m.find("pushes[0]"), std::string::npos) << m;
  EXPECT_NE(m.find("max_force"), std::string::npos) << m;
  // NaN in a push never reaches the world either.
  EXPECT_THROW(makePush(1.0, 1.0, Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Vector3d::Zero(),
                        Eigen::Vector3d::Zero(), true, sim::PushLimits(), "push"),
               std::runtime_error);
}

// --set / ScenarioOptions::overrides: a setting over the node's YAML reaches the participant, and
// a key no node reads is refused naming it (a sweep's sampled gain with a typo must not run).
TEST(BatchScenario, OverridesReachTheSettingsAndUnknownKeysAreRefused) {
  ScenarioOptions o;
  o.pkg_dir = AERIAL_PHRI_SOURCE_DIR;
  o.pushes_file = "none";
  o.overrides["admittance/stiffness"] = "[20, 21, 22, 1, 1, 1]";
  o.overrides["observer/momentum/gain"] = "[11, 12, 13, 14, 15, 16]";
  o.overrides["controller/descent_speed"] = "0.4";
  const Scenario s = loadScenario(o);
  EXPECT_DOUBLE_EQ(s.admittance.params.stiffness(1), 21.0);
  EXPECT_DOUBLE_EQ(s.observer.params.momentum_gain(5), 16.0);
  EXPECT_DOUBLE_EQ(s.controller.descent_speed, 0.4);
  for (const char* bad : {"admittance/stifness", "controller/no_such_key", "observer2/x", "admittance"}) {
    ScenarioOptions b = o;
    b.overrides[bad] = "1";
    try {
      loadScenario(b);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("`") + bad), std::string::npos) << e.what();
    }
  }
  ScenarioOptions none = o;
  none.observer = "none";
  EXPECT_THROW(loadScenario(none), std::runtime_error);  // an observer override without observer
}
