// Flying haptic interface core against hand computations: the virtual environment (wall, 6-DoF
// spring, viscous field, their sum, saturation, finite differences, bad input, validation) and
// the haptic renderer (the haptic-interface paper pseudostatics with docs/conventions.md's corrected signs: the
// hand feels M = tau - P x F; hexarotor all six, quadrotor f_z, m_z and f_x/f_y OR m_y/m_x).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/dynamics/multirotor_state.h"
#include "aerial_phri/interaction/haptic_renderer.h"
#include "aerial_phri/interaction/virtual_environment.h"

namespace aerial_phri {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

void expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "got [" << a.transpose() << "], want [" << b.transpose() << "]";
}

VirtualEnvironmentParams wallAt(double x, double k, double b) {
  VirtualEnvironmentParams p;
  VirtualWallParams w;
  w.point_W = Eigen::Vector3d(x, 0, 0);
  w.normal_W = -Eigen::Vector3d::UnitX();  // free space at x < wall
  w.stiffness = k;
  w.damping = b;
  p.walls.push_back(w);
  return p;
}

// --- virtual environment ------------------------------------------------------------------

TEST(VirtualEnvironment, WallPushesTheHandOutProportionallyToDepth) {
  // Given a 200 N/m wall at x = 0.5 m facing -x, when the hand is 2 cm inside,
  // then it feels k d = 4 N along -x, and nothing at all outside.
  VirtualEnvironment ve(wallAt(0.5, 200.0, 0.0));
  ve.setHandPose(Eigen::Vector3d(0.52, 0.3, 1.0), Eigen::Quaterniond::Identity());
  ASSERT_TRUE(ve.update(0.002));
  expectNear(ve.force_W(), Eigen::Vector3d(-4.0, 0, 0), 1e-9);
  expectNear(ve.torque_W(), Eigen::Vector3d::Zero());
  EXPECT_TRUE(ve.wallContact()[0]);
  EXPECT_NEAR(ve.wallDepth()[0], 0.02, 1e-12);
  ve.setHandPose(Eigen::Vector3d(0.49, 0, 1.0), Eigen::Quaterniond::Identity());
  ASSERT_TRUE(ve.update(0.002));
  expectNear(ve.force_W(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(ve.wallContact()[0]);
}

TEST(VirtualEnvironment, WallDampingResistsEntryButNeverPulls) {
  VirtualEnvironment ve(wallAt(0.5, 200.0, 10.0));
  // Moving in at 0.1 m/s, 1 cm deep: 200*0.01 + 10*0.1 = 3 N out.
  ve.setHandPose(Eigen::Vector3d(0.51, 0, 0), Eigen::Quaterniond::Identity());
  ve.setHandVelocity(Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero());
  ASSERT_TRUE(ve.update(0.002));
  expectNear(ve.force_W(), Eigen::Vector3d(-3.0, 0, 0), 1e-9);
  // Leaving at 1 m/s, 1 cm deep: 2 - 10 < 0 -> zero, not a pull.
  ve.setHandVelocity(Eigen::Vector3d(-1.0, 0, 0), Eigen::Vector3d::Zero());
  ASSERT_TRUE(ve.update(0.002));
  expectNear(ve.force_W(), Eigen::Vector3d::Zero());
}

TEST(VirtualEnvironment, SpringPullsToTheAnchorInSixDof) {
  VirtualEnvironmentParams p;
  p.spring_enabled = true;
  p.spring.anchor_position_W = Eigen::Vector3d(0, 0, 1);
  p.spring.stiffness = 50.0;
  p.spring.rotational_stiffness = 2.0;
  p.spring.damping = 4.0;
  p.spring.rotational_damping = 0.5;
  VirtualEnvironment ve(p);
  // 10 cm off in x, 5 cm in z, yawed 0.2 rad, rolled 0.1 rad (composed: compare with the SO(3) log).
  const Eigen::Matrix3d R = rotationFromRollPitchYaw(0.1, 0.0, 0.2);
  ve.setHandPose(Eigen::Vector3d(0.1, 0, 1.05), Eigen::Quaterniond(R));
  ve.setHandVelocity(Eigen::Vector3d(0, 0.2, 0), Eigen::Vector3d(0, 0, 0.4));
  ASSERT_TRUE(ve.update(0.002));
  expectNear(ve.force_W(), Eigen::Vector3d(-5.0, -0.8, -2.5), 1e-9);
  const Eigen::Vector3d want_c = 2.0 * logSO3(R.transpose()) - 0.5 * Eigen::Vector3d(0, 0, 0.4);
  expectNear(ve.torque_W(), want_c, 1e-9);
  // Pure yaw 0.2 rad: -K_r * 0.2 about z exactly.
  ve.setHandPose(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())));
  ve.setHandVelocity(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  ASSERT_TRUE(ve.update(0.002));
  expectNear(ve.torque_W(), Eigen::Vector3d(0, 0, -0.4), 1e-9);
  expectNear(ve.force_W(), Eigen::Vector3d::Zero(), 1e-12);
}

TEST(VirtualEnvironment, ViscousFieldFromFiniteDifferencesWhenNoVelocityIsGiven) {
  VirtualEnvironmentParams p;
  p.viscous_damping = 3.0;
  p.viscous_rotational_damping = 0.2;
  VirtualEnvironment ve(p);
  ve.setHandPose(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  ASSERT_TRUE(ve.update(0.01));  // first sample: no velocity yet
  expectNear(ve.force_W(), Eigen::Vector3d::Zero());
  // 1 mm and 0.005 rad about z in 10 ms: 0.1 m/s, 0.5 rad/s.
  ve.setHandPose(Eigen::Vector3d(0.001, 0, 1), Eigen::Quaterniond(Eigen::AngleAxisd(0.005, Eigen::Vector3d::UnitZ())));
  ASSERT_TRUE(ve.update(0.01));
  expectNear(ve.force_W(), Eigen::Vector3d(-0.3, 0, 0), 1e-9);
  expectNear(ve.torque_W(), Eigen::Vector3d(0, 0, -0.1), 1e-9);
}

TEST(VirtualEnvironment, EffectsAddAndSaturate) {
  VirtualEnvironmentParams p = wallAt(0.5, 200.0, 0.0);
  p.spring_enabled = true;
  p.spring.anchor_position_W = Eigen::Vector3d(0.5, 0, 0);
  p.spring.stiffness = 100.0;
  p.max_force = 5.0;
  VirtualEnvironment ve(p);
  // 1 cm inside: wall 2 N out (-x) + spring 1 N back to the anchor (-x) = 3 N.
  ve.setHandPose(Eigen::Vector3d(0.51, 0, 0), Eigen::Quaterniond::Identity());
  ASSERT_TRUE(ve.update(0.0));
  expectNear(ve.force_W(), Eigen::Vector3d(-3.0, 0, 0), 1e-9);
  EXPECT_FALSE(ve.saturated());
  // 5 cm: 10 + 5 = 15 N -> saturated to 5 N along the same direction.
  ve.setHandPose(Eigen::Vector3d(0.55, 0, 0), Eigen::Quaterniond::Identity());
  ASSERT_TRUE(ve.update(0.0));
  expectNear(ve.force_W(), Eigen::Vector3d(-5.0, 0, 0), 1e-9);
  EXPECT_TRUE(ve.saturated());
}

TEST(VirtualEnvironment, BadInputIsRejectedByNameAndKeepsTheLastOutput) {
  VirtualEnvironment ve(wallAt(0.5, 200.0, 0.0));
  ve.setHandPose(Eigen::Vector3d(0.52, 0, 0), Eigen::Quaterniond::Identity());
  ASSERT_TRUE(ve.update(0.002));
  const Eigen::Vector3d last = ve.force_W();
  ve.setHandPose(Eigen::Vector3d(kNaN, 0, 0), Eigen::Quaterniond::Identity());
  EXPECT_FALSE(ve.update(0.002));
  EXPECT_EQ(ve.rejectReason(), "hand.p_W is not finite");
  expectNear(ve.force_W(), last);
  ve.setHandPose(Eigen::Vector3d(0.52, 0, 0), Eigen::Quaterniond(2, 0, 0, 0));
  EXPECT_FALSE(ve.update(0.002));
  EXPECT_EQ(ve.rejectReason(), "hand.q_W is not a unit quaternion");
  ve.setHandPose(Eigen::Vector3d(0.52, 0, 0), Eigen::Quaterniond::Identity());
  ve.setHandVelocity(Eigen::Vector3d(0, kNaN, 0), Eigen::Vector3d::Zero());
  EXPECT_FALSE(ve.update(0.002));
  EXPECT_EQ(ve.rejectReason(), "hand.v_W is not finite");
  EXPECT_FALSE(ve.update(-1.0));
  EXPECT_NE(ve.rejectReason().find("dt"), std::string::npos);
  EXPECT_TRUE(ve.update(0.002));
  EXPECT_TRUE(ve.rejectReason().empty());
}

TEST(VirtualEnvironmentParams, ValidateNamesTheKey) {
  VirtualEnvironmentParams p = wallAt(0.5, -1.0, 0.0);
  EXPECT_EQ(p.validate(), "`virtual_environment/walls[0]/stiffness` must be >= 0, got -1");
  p.walls[0].stiffness = 200.0;
  p.walls[0].normal_W.setZero();
  EXPECT_NE(p.validate().find("`virtual_environment/walls[0]/normal`"), std::string::npos);
  p.walls[0].normal_W = Eigen::Vector3d(0, 0, 1);
  EXPECT_EQ(p.validate(), "");
  p.spring_enabled = true;
  p.spring.rotational_damping = kNaN;
  EXPECT_NE(p.validate().find("`virtual_environment/spring/rotational_damping`"), std::string::npos);
  p.spring.rotational_damping = 0.0;
  p.max_torque = 0.0;
  EXPECT_EQ(p.validate(), "`virtual_environment/max_torque` must be > 0, got 0");
  EXPECT_THROW(VirtualEnvironment{p}, std::invalid_argument);
}

// --- haptic renderer ----------------------------------------------------------------------

// The body in pseudostatic equilibrium: rotor extra wrench (at the CoM) plus the hand's reaction
// (-F at the handle point, couple -M) sums to zero.
void expectEquilibrium(const HapticRenderer& r, const Eigen::Vector3d& F_hand, const Eigen::Vector3d& M_hand) {
  const BodyWrench reaction = BodyWrench::atPoint(-F_hand, r.params().handle_point_B, -M_hand);
  expectNear(r.rotorForce_B() + reaction.force_B, Eigen::Vector3d::Zero(), 1e-12);
  expectNear(r.rotorTorque_B() + reaction.torque_B, Eigen::Vector3d::Zero(), 1e-12);
}

TEST(HapticRenderer, FullyActuatedRendersAllSixWithTheLeverTorque) {
  HapticRendererParams p;
  p.fully_actuated = true;
  p.handle_point_B = Eigen::Vector3d(0, 0, 0.1);
  HapticRenderer r(p);
  r.setDesiredWrench(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0.2, 0.3));
  ASSERT_TRUE(r.update());
  expectNear(r.rotorForce_B(), Eigen::Vector3d(1, 2, 3));
  // tau = M + P x F; P x F = (-p f_y, p f_x, 0) = (-0.2, 0.1, 0).
  expectNear(r.rotorTorque_B(), Eigen::Vector3d(-0.1, 0.3, 0.3), 1e-12);
  // docs/conventions.md: M = (tau_x + p f_y, tau_y - p f_x, tau_z) gives back the desired couple.
  const Eigen::Vector3d& t = r.rotorTorque_B();
  expectNear(Eigen::Vector3d(t.x() + 0.1 * 2, t.y() - 0.1 * 1, t.z()), Eigen::Vector3d(0.1, 0.2, 0.3), 1e-12);
  expectEquilibrium(r, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0.2, 0.3));
  for (bool b : r.renderedMask()) EXPECT_TRUE(b);
  EXPECT_FALSE(r.droppedComponents());
  EXPECT_EQ(r.unrenderedNames(), "");
}

TEST(HapticRenderer, QuadrotorForceModeRendersLateralForceThroughTheLever) {
  HapticRendererParams p;
  p.fully_actuated = false;
  p.handle_point_B = Eigen::Vector3d(0, 0, 0.05);
  HapticRenderer r(p);  // default: force
  r.setDesiredWrench(Eigen::Vector3d(0.1, -0.2, 0.05), Eigen::Vector3d(0.01, 0.02, 0.003));
  ASSERT_TRUE(r.update());
  const HapticRenderer::Mask want = {true, true, true, false, false, true};
  EXPECT_EQ(r.renderedMask(), want);
  EXPECT_EQ(r.unrenderedNames(), "m_x, m_y");
  EXPECT_TRUE(r.droppedComponents());
  expectNear(r.renderedForce_B(), Eigen::Vector3d(0.1, -0.2, 0.05));
  expectNear(r.renderedCouple_B(), Eigen::Vector3d(0, 0, 0.003));
  // tau = (-p f_y, p f_x, m_z) = (0.01, 0.005, 0.003).
  expectNear(r.rotorTorque_B(), Eigen::Vector3d(0.01, 0.005, 0.003), 1e-12);
  expectEquilibrium(r, r.renderedForce_B(), r.renderedCouple_B());
}

TEST(HapticRenderer, QuadrotorMomentModeRendersCouplesAndNoLateralForce) {
  HapticRendererParams p;
  p.fully_actuated = false;
  p.handle_point_B = Eigen::Vector3d(0, 0, 0.05);
  ASSERT_TRUE(p.setQuadLateral("moment"));
  EXPECT_FALSE(p.setQuadLateral("sideways"));
  HapticRenderer r(p);
  r.setDesiredWrench(Eigen::Vector3d(0.1, -0.2, 0.05), Eigen::Vector3d(0.01, 0.02, 0.003));
  ASSERT_TRUE(r.update());
  const HapticRenderer::Mask want = {false, false, true, true, true, true};
  EXPECT_EQ(r.renderedMask(), want);
  EXPECT_EQ(r.unrenderedNames(), "f_x, f_y");
  expectNear(r.rotorForce_B(), Eigen::Vector3d(0, 0, 0.05));
  // P parallel to the z force: no lever, tau = M.
  expectNear(r.rotorTorque_B(), Eigen::Vector3d(0.01, 0.02, 0.003), 1e-12);
  expectEquilibrium(r, r.renderedForce_B(), r.renderedCouple_B());
  // Only renderable components asked: nothing dropped.
  r.setDesiredWrench(Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0.01, 0, 0));
  ASSERT_TRUE(r.update());
  EXPECT_FALSE(r.droppedComponents());
}

TEST(HapticRenderer, NonFiniteOrAbsurdDesiredWrenchIsZeroWithItsName) {
  HapticRendererParams p;
  p.max_force = 10.0;
  HapticRenderer r(p);
  r.setDesiredWrench(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero());
  ASSERT_TRUE(r.update());
  r.setDesiredWrench(Eigen::Vector3d(kNaN, 0, 0), Eigen::Vector3d::Zero());
  EXPECT_FALSE(r.update());
  EXPECT_EQ(r.rejectReason(), "haptic.force is not finite");
  expectNear(r.rotorForce_B(), Eigen::Vector3d::Zero());
  r.setDesiredWrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0));
  EXPECT_FALSE(r.update());
  EXPECT_EQ(r.rejectReason(), "haptic.torque is not finite");
  r.setDesiredWrench(Eigen::Vector3d(0, 0, 11), Eigen::Vector3d::Zero());
  EXPECT_FALSE(r.update());
  EXPECT_NE(r.rejectReason().find("haptic_max_force"), std::string::npos);
  expectNear(r.rotorForce_B(), Eigen::Vector3d::Zero());
  expectNear(r.rotorTorque_B(), Eigen::Vector3d::Zero());
}

TEST(HapticRendererParams, ValidateNamesTheKey) {
  HapticRendererParams p;
  p.handle_point_B = Eigen::Vector3d(0, 0, kNaN);
  EXPECT_NE(p.validate().find("`haptic_handle_point`"), std::string::npos);
  p.handle_point_B.setZero();
  p.max_torque = -1.0;
  EXPECT_EQ(p.validate(), "`haptic_max_torque` must be > 0, got -1");
  EXPECT_THROW(HapticRenderer{p}, std::invalid_argument);
}

}  // namespace
}  // namespace aerial_phri
