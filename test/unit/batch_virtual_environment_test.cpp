// The batch runner's virtual environment (ScenarioOptions::haptic_environment): the core
// VirtualEnvironmentParticipant answers every state of a run from its odometry, as the
// virtual_environment node does in haptic.launch (only the environment's side: the batch
// world has no hand coupling, so the controller is left out of this test).
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "aerial_phri/lockstep/virtual_environment_participant.h"
#include "batch_run.h"
#include "batch_scenario.h"

namespace aerial_phri {
namespace batch {
namespace {

// Hovering at 1 m with the handle point 12 cm ahead in x and 10 cm below the CoM: the handle sits
// at (0.12, 0, 0.9), 2 cm behind the shipped wall (plane x = 0.10 m, 200 N/m), so the environment
// asks 200 N/m x 0.02 m = 4 N in -x on the hand, steadily, whatever the noise (1 mm: 0.2 N).
TEST(BatchVirtualEnvironment, AnswersEveryStateLikeTheNodeWouldFromTheOdometry) {
  ScenarioOptions o;
  o.pkg_dir = AERIAL_PHRI_SOURCE_DIR;
  o.vehicle = "hexarotor_tilted";
  o.law = "feedback_linearization";
  o.pushes_file = "none";
  o.observer = "none";
  o.admittance = false;
  o.disturbance_feedback = false;
  o.model_scale = 1.0;
  o.start_hovering = true;
  o.duration = 2.0;
  o.haptic_environment = "wall";
  o.handle_point_B = Eigen::Vector3d(0.12, 0.0, -0.10);
  const Scenario s = loadScenario(o);
  ASSERT_TRUE(s.use_virtual_environment);
  EXPECT_EQ(s.virtual_environment.environment.walls.size(), 1u);
  // A second server fed the same odometry (the node's path: the pose and twist as read).
  lockstep::VirtualEnvironmentParticipant node(s.virtual_environment);
  double sum_fx = 0.0, worst_mismatch = 0.0;
  int n = 0;
  runScenario(s, [&](const StateSample& x) {
    lockstep::HandleState h;
    h.p_W = x.odometry.p_W;
    h.R_W_B = x.odometry.q_W_B.normalized().toRotationMatrix();
    h.v_B = x.odometry.v_B;
    h.omega_B = x.odometry.omega_B;
    lockstep::VirtualEnvironmentAnswer a;
    EXPECT_TRUE(node.answer(x.t_ns, h, &a));
    worst_mismatch = std::max(worst_mismatch, (a.force_W - x.haptic_force_W).norm() + (a.torque_W - x.haptic_torque_W).norm());
    if (x.t_ns >= 1000000000) {
      sum_fx += x.haptic_force_W.x();
      ++n;
    }
    return true;
  });
  const double mean_fx = sum_fx / n;
  std::printf("batch haptic/wrench_desired over [1, 2] s: mean f_x %.4f N (requirement -200 N/m x 0.02 m = -4 N, "
              "margin 0.1 N); batch vs a node-path server: %.3g (requirement 0)\n", mean_fx, worst_mismatch);
  EXPECT_NEAR(mean_fx, -4.0, 0.1);
  EXPECT_EQ(worst_mismatch, 0.0);
}

TEST(BatchVirtualEnvironment, RefusesAnUnknownEnvironmentNamingTheFile) {
  ScenarioOptions o;
  o.pkg_dir = AERIAL_PHRI_SOURCE_DIR;
  o.pushes_file = "none";
  o.haptic_environment = "lava";
  try {
    loadScenario(o);
    FAIL() << "an unknown environment was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("hexarotor_tilted_haptic_lava.yaml"), std::string::npos) << e.what();
  }
}

// The player's and the environment's settings take --set overrides as the other nodes' do; a key
// they do not read is refused by name.
TEST(BatchOverrides, TrajectoryAndVirtualEnvironmentSettings) {
  ScenarioOptions o;
  o.pkg_dir = AERIAL_PHRI_SOURCE_DIR;
  o.pushes_file = "none";
  o.haptic_environment = "wall";
  o.overrides["trajectory/envelope_share"] = "0.6";
  o.overrides["virtual_environment/virtual_environment/max_force"] = "4.5";
  const Scenario s = loadScenario(o);
  EXPECT_EQ(s.trajectory.envelope.share, 0.6);
  EXPECT_EQ(s.virtual_environment.environment.max_force, 4.5);
  auto refusal = [&](const std::string& key) {
    ScenarioOptions b = o;
    b.overrides[key] = "1";
    try {
      loadScenario(b);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("trajectory/envelope_shar").find("`trajectory/envelope_shar`"), std::string::npos);
  EXPECT_NE(refusal("virtual_environment/max_forse").find("`virtual_environment/max_forse`"), std::string::npos);
  ScenarioOptions none = o;
  none.haptic_environment.clear();
  EXPECT_THROW(loadScenario(none), std::runtime_error);  // a virtual_environment override without one
}

}  // namespace
}  // namespace batch
}  // namespace aerial_phri
