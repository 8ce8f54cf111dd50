// lockstep::VirtualEnvironmentParticipant and its settings reader (aerial_phri/lockstep/
// virtual_environment_*.h): the virtual environment server's rules without ROS, asserted against
// the penalty wall the haptic scenario renders (k x penetration behind the plane, zero outside).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/common/yaml_param_source.h"
#include "aerial_phri/lockstep/virtual_environment_participant.h"
#include "aerial_phri/lockstep/virtual_environment_settings.h"

namespace aerial_phri {
namespace lockstep {
namespace {

constexpr int64_t kPeriodNs = 2000000;
const std::string kWallFile = std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/hexarotor_tilted_haptic_wall.yaml";

VirtualEnvironmentSettings wallSettings() {
  YamlParamSource src;
  src.load(kWallFile);
  src.set("handle_point", std::string("[0, 0, -0.1]"));  // haptic.launch's handle_point
  return readVirtualEnvironmentSettings(src);
}

// The shipped wall: plane x = 0.10 m, normal -x, 200 N/m, 5 N s/m, max_force 6 N.
TEST(VirtualEnvironmentSettings, ReadsTheShippedWallFile) {
  const VirtualEnvironmentSettings s = wallSettings();
  ASSERT_EQ(s.environment.walls.size(), 1u);
  EXPECT_EQ(s.environment.walls[0].point_W, Eigen::Vector3d(0.10, 0.0, 0.9));
  EXPECT_EQ(s.environment.walls[0].normal_W, Eigen::Vector3d(-1.0, 0.0, 0.0));
  EXPECT_EQ(s.environment.walls[0].stiffness, 200.0);
  EXPECT_EQ(s.environment.walls[0].damping, 5.0);
  EXPECT_EQ(s.environment.max_force, 6.0);
  EXPECT_EQ(s.environment.max_torque, 1.0);
  EXPECT_FALSE(s.environment.spring_enabled);
  EXPECT_EQ(s.handle_point_B, Eigen::Vector3d(0, 0, -0.1));
  EXPECT_EQ(s.world_frame, "world");
  EXPECT_EQ(s.warn_throttle_period, 1.0);
}

TEST(VirtualEnvironmentSettings, ReadsASpringAndRefusesTyposAndBadValuesByName) {
  YamlParamSource src;
  src.set("virtual_environment/spring",
          std::string("{anchor_position: [0, 0, 1], anchor_rpy: [0, 0, 0.5], stiffness: 30, rotational_stiffness: 0.2}"));
  src.set("virtual_environment/viscous/damping", 2.0);
  const VirtualEnvironmentSettings s = readVirtualEnvironmentSettings(src);
  EXPECT_TRUE(s.environment.spring_enabled);
  EXPECT_EQ(s.environment.spring.stiffness, 30.0);
  EXPECT_EQ(s.environment.viscous_damping, 2.0);
  EXPECT_NEAR(rollPitchYaw(s.environment.spring.anchor_orientation_W.toRotationMatrix())(2), 0.5, 1e-12);
  auto refusal = [](const std::string& key, const std::string& value) {
    YamlParamSource src;
    src.load(kWallFile);
    src.set(key, value);
    try {
      readVirtualEnvironmentSettings(src);
    } catch (const std::runtime_error& e) {
      std::printf("refused: %s\n", e.what());
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("virtual_environment/walls", "[{point: [0, 0, 0], normal: [1, 0, 0], stiffnes: 3}]")
                .find("`virtual_environment/walls[0]/stiffnes` is not a known key"),
            std::string::npos);
  EXPECT_NE(refusal("virtual_environment/walls", "[{point: [0, 0, 0], normal: [1, 0, 0], stiffness: -3}]")
                .find("`virtual_environment/walls[0]/stiffness` must be >= 0"),
            std::string::npos);
  EXPECT_NE(refusal("virtual_environment/max_force", "true").find("`virtual_environment/max_force` must be a number"),
            std::string::npos);
  EXPECT_NE(refusal("handle_point", "[0, 0, 3]").find("`handle_point` must be finite, within 2 m"), std::string::npos);
  EXPECT_NE(refusal("warn_throttle_period", "0").find("`warn_throttle_period`"), std::string::npos);
  YamlParamSource none;
  EXPECT_THROW(readVirtualEnvironmentSettings(none), std::runtime_error);  // virtual_environment is required
}

HandleState at(const Eigen::Vector3d& handle_W, const Eigen::Vector3d& v_W = Eigen::Vector3d::Zero()) {
  HandleState x;
  x.p_W = handle_W - Eigen::Vector3d(0, 0, -0.1);  // the CoM 0.1 m above the handle, level
  x.v_B = v_W;
  return x;
}

// Given the shipped wall, when the handle sits still at depth d behind the plane, then the
// answer is k d along the normal (200 N/m x d, on the hand, world); in free space it is zero.
TEST(VirtualEnvironmentParticipant, WallForceIsStiffnessTimesPenetrationAndZeroOutside) {
  VirtualEnvironmentParticipant ve(wallSettings());
  VirtualEnvironmentAnswer a;
  int64_t t = 5000000000;
  ASSERT_TRUE(ve.answer(t, at(Eigen::Vector3d(0.05, 0.0, 0.9)), &a));  // 5 cm in front of the wall
  EXPECT_EQ(a.force_W.norm(), 0.0);
  EXPECT_EQ(a.torque_W.norm(), 0.0);
  double worst = 0.0;
  for (double d : {0.001, 0.005, 0.01, 0.02, 0.025}) {
    t += kPeriodNs;
    ASSERT_TRUE(ve.answer(t, at(Eigen::Vector3d(0.10 + d, 0.0, 0.9)), &a));
    const Eigen::Vector3d expected = 200.0 * d * Eigen::Vector3d(-1.0, 0.0, 0.0);
    worst = std::max(worst, (a.force_W - expected).norm());
  }
  std::printf("wall: max |f - k d n| over d = 1..25 mm: %.3g N (requirement: k d, margin 1e-12 N)\n", worst);
  EXPECT_LT(worst, 1e-12);
  // Moving into the wall adds damping (5 N s/m x 0.1 m/s), never pulls on the way out.
  t += kPeriodNs;
  ASSERT_TRUE(ve.answer(t, at(Eigen::Vector3d(0.11, 0.0, 0.9), Eigen::Vector3d(0.1, 0, 0)), &a));
  EXPECT_NEAR(a.force_W.x(), -(200.0 * 0.01 + 5.0 * 0.1), 1e-12);
  t += kPeriodNs;
  ASSERT_TRUE(ve.answer(t, at(Eigen::Vector3d(0.101, 0.0, 0.9), Eigen::Vector3d(-1.0, 0, 0)), &a));
  EXPECT_EQ(a.force_W.x(), 0.0);  // max(0, 0.2 - 5): no pull
  // Saturated at max_force 6 N (3 cm would ask 6 N; 5 cm asks 10 N), said.
  t += kPeriodNs;
  ASSERT_TRUE(ve.answer(t, at(Eigen::Vector3d(0.15, 0.0, 0.9)), &a));
  EXPECT_NEAR(a.force_W.norm(), 6.0, 1e-12);
  bool contact_said = false, saturation_said = false;
  for (const ParticipantEvent& e : ve.events().take()) {
    contact_said = contact_said || e.key == "wall_contact";
    saturation_said = saturation_said || e.key == "saturated";
  }
  EXPECT_TRUE(contact_said);
  EXPECT_TRUE(saturation_said);
  // Back in free space: zero.
  t += kPeriodNs;
  ASSERT_TRUE(ve.answer(t, at(Eigen::Vector3d(0.0, 0.0, 0.9)), &a));
  EXPECT_EQ(a.force_W.norm(), 0.0);
}

// The handle point, not the CoM, is what touches the wall: a CoM 5 cm in front of the plane with
// the handle 0.1 m below it, pitched so the handle swings 2 cm into the wall, is in contact.
TEST(VirtualEnvironmentParticipant, UsesTheHandlePointOfThePose) {
  VirtualEnvironmentParticipant ve(wallSettings());
  VirtualEnvironmentAnswer a;
  HandleState x;
  const double pitch = -std::asin(0.7);  // handle offset R (0, 0, -0.1): x = +0.07 m
  x.R_W_B = rotationFromRollPitchYaw(0.0, pitch, 0.0);
  x.p_W = Eigen::Vector3d(0.05, 0.0, 1.0);
  ASSERT_TRUE(ve.answer(1000000000, x, &a));
  const double handle_x = (x.p_W + x.R_W_B * Eigen::Vector3d(0, 0, -0.1)).x();
  EXPECT_NEAR(handle_x, 0.12, 1e-12);
  EXPECT_NEAR(a.force_W.x(), -200.0 * (handle_x - 0.10), 1e-12);
}

// A republished state gets the same answer; an older one none; an unreadable one a zero wrench
// and a warning naming why; a non-finite one (the core's rejection) the same.
TEST(VirtualEnvironmentParticipant, RepeatedOldAndUnreadableStates) {
  VirtualEnvironmentParticipant ve(wallSettings());
  VirtualEnvironmentAnswer a, b;
  ASSERT_TRUE(ve.answer(10 * kPeriodNs, at(Eigen::Vector3d(0.12, 0.0, 0.9)), &a));
  ASSERT_TRUE(ve.answer(10 * kPeriodNs, at(Eigen::Vector3d(0.0, 0.0, 0.9)), &b));
  EXPECT_TRUE(b.repeated);
  EXPECT_EQ(b.force_W, a.force_W);
  EXPECT_FALSE(ve.answer(9 * kPeriodNs, at(Eigen::Vector3d(0.0, 0.0, 0.9)), &b));
  ASSERT_TRUE(ve.answerUnreadable(11 * kPeriodNs, "odometry header.frame_id 'map' is not 'world'", &b));
  EXPECT_EQ(b.force_W.norm(), 0.0);
  HandleState bad = at(Eigen::Vector3d(0.12, 0.0, 0.9));
  bad.v_B.x() = NAN;
  ASSERT_TRUE(ve.answer(12 * kPeriodNs, bad, &b));
  EXPECT_EQ(b.force_W.norm(), 0.0);
  EXPECT_EQ(ve.rejected(), 2u);
  const std::vector<ParticipantEvent> ev = ve.events().take();
  ASSERT_GE(ev.size(), 2u);
  EXPECT_NE(ev[ev.size() - 2].text.find("frame_id 'map'"), std::string::npos);
  EXPECT_EQ(ev.back().key, "rejected");
}

}  // namespace
}  // namespace lockstep
}  // namespace aerial_phri
