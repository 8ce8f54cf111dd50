// Timeline YAML parsing and validation: the shipped timelines load and match issue 4; invalid
// ones fail with the key named.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/trajectory/timeline.h"
#include "aerial_phri/trajectory/trajectory_generator.h"

using namespace aerial_phri;

namespace {
std::string configPath(const std::string& file) {
  return std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/" + file;
}

std::string parseError(const std::string& yaml) {
  try {
    parseTimelineYaml(yaml);
  } catch (const TimelineError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal =
    "end_time: 10\n"
    "events:\n"
    "  - {t: 1.0, duration: 2.0, position: [0, 0, 1]}\n";
}  // namespace

TEST(Timeline, ShippedHoverAndReorientMatchesTheIssue) {
  const TrajectoryGenerator gen(loadTimelineFile(configPath("timeline_hover_and_reorient.yaml")));
  EXPECT_DOUBLE_EQ(gen.endTime(), 80.0);
  // Held attitudes 1 s after each step (rad), position at (0, 0, 1) m throughout.
  struct Hold { double t, roll, pitch, yaw; };
  for (const Hold& h : {Hold{19.0, 0, 0, 0}, Hold{21.0, 0.2, 0, 0}, Hold{26.0, 0.2, -0.2, 0},
                        Hold{31.0, 0.2, -0.2, -0.52}, Hold{41.0, 0, 0, 0}, Hold{51.0, 0.2, 0, 0},
                        Hold{56.0, 0.2, -0.2, 0}, Hold{61.0, 0.2, -0.2, -0.52},
                        Hold{71.0, 0, 0, 0}, Hold{80.0, 0, 0, 0}}) {
    const TrajectoryPoint p = gen.sample(h.t);
    EXPECT_LT(geodesicAngle(rotationFromRollPitchYaw(h.roll, h.pitch, h.yaw), p.R_W_B), 1e-9)
        << "t = " << h.t;
    EXPECT_LT((p.p_W - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12) << "t = " << h.t;
    EXPECT_LT(p.omega_W.norm(), 1e-12);
  }
  // Every attitude step is over within 0.3 s.
  EXPECT_LT(gen.sample(20.3).omega_W.norm(), 1e-12);
  EXPECT_GT(gen.sample(20.15).omega_W.norm(), 0.5);  // rad/s, mid-step
}

TEST(Timeline, ShippedSixDofTrackingMatchesTheIssue) {
  const TrajectoryGenerator gen(loadTimelineFile(configPath("timeline_six_dof_tracking.yaml")));
  EXPECT_DOUBLE_EQ(gen.endTime(), 55.0);
  EXPECT_LT((gen.sample(24.0).p_W - Eigen::Vector3d(1, -1, 1)).norm(), 1e-12);
  EXPECT_LT((gen.sample(32.5).p_W - Eigen::Vector3d(0, -1, 1)).norm(), 1e-12);  // half of 2 m
  EXPECT_NEAR(gen.sample(32.5).v_W.x(), -1.875 * 2.0 / 5.0, 1e-12);              // m/s
  EXPECT_LT((gen.sample(35.0).p_W - Eigen::Vector3d(-1, -1, 1)).norm(), 1e-12);
  EXPECT_LT(geodesicAngle(rotationFromRollPitchYaw(0.2, -0.2, -0.52), gen.sample(36).R_W_B), 1e-9);
  EXPECT_LT(geodesicAngle(Eigen::Matrix3d::Identity(), gen.sample(45).R_W_B), 1e-9);
  EXPECT_LT((gen.sample(50).p_W - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT(geodesicAngle(rotationFromRollPitchYaw(0.2, 0, 0), gen.sample(17).R_W_B), 1e-9);  // 15-16.5 s
  // Jerk and snap of the 2 m move over 5 s (the geometric law's feedforward): at its midpoint
  // jerk -30 d / T^3 and snap 0; at rest after it both zero.
  EXPECT_NEAR(gen.sample(32.5).jerk_W.x(), -30.0 * -2.0 / 125.0, 1e-12);  // m/s^3
  EXPECT_NEAR(gen.sample(32.5).snap_W.norm(), 0.0, 1e-12);
  EXPECT_NEAR(gen.sample(31.0).snap_W.x(), 360.0 * (2 * 0.2 - 1) * -2.0 / 625.0, 1e-12);  // m/s^4
  EXPECT_EQ(gen.sample(37.0).jerk_W.norm() + gen.sample(37.0).snap_W.norm(), 0.0);
  EXPECT_TRUE(gen.sample(32.5).allFinite());
}

TEST(Timeline, ShippedCrazyflieHasUnsmoothedStepsAndLands) {
  const TrajectoryGenerator gen(loadTimelineFile(configPath("timeline_crazyflie.yaml")));
  EXPECT_LT((gen.sample(19.999).p_W - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((gen.sample(20.0).p_W - Eigen::Vector3d(0.5, 0.5, 1)).norm(), 1e-12);
  EXPECT_LT(gen.sample(20.0).v_W.norm(), 1e-12);  // a step carries no feedforward
  EXPECT_LT((gen.sample(35.0).p_W - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  const auto actions = gen.actionsBetween(-1.0, 60.0);
  ASSERT_EQ(actions.size(), 2u);
  EXPECT_EQ(actions[0], TimelineAction::kTakeoff);
  EXPECT_EQ(actions[1], TimelineAction::kLand);
  EXPECT_EQ(gen.actionsBetween(0.5, 49.9).size(), 0u);  // each fires once
  for (double t = 0.0; t <= 60.0; t += 0.5)
    EXPECT_LT(geodesicAngle(Eigen::Matrix3d::Identity(), gen.sample(t).R_W_B), 1e-12);
}

TEST(Timeline, TakeoffStartsFromTheGivenStartPosition) {
  Timeline tl = parseTimelineYaml(kMinimal);
  tl.start_position_W = Eigen::Vector3d(0.1, -0.2, 0.05);  // where the vehicle rests, m
  const TrajectoryGenerator gen(tl);
  EXPECT_LT((gen.sample(0.5).p_W - tl.start_position_W).norm(), 1e-12);
  EXPECT_NEAR(gen.sample(2.0).p_W.z(), 0.525, 1e-12);  // half way from 0.05 to 1 m
}

TEST(TimelineValidation, NonMonotonicTimesAreNamed) {
  const std::string e = parseError(
      "end_time: 10\nevents:\n  - {t: 5, rpy: [0.1, 0, 0]}\n  - {t: 4, position: [0, 0, 1]}\n");
  EXPECT_NE(e.find("events[1].t"), std::string::npos) << e;
  EXPECT_NE(e.find("non-decreasing"), std::string::npos) << e;
}

TEST(TimelineValidation, NanIsNamed) {
  const std::string e =
      parseError("end_time: 10\nevents:\n  - {t: 1, position: [0, .nan, 1]}\n");
  EXPECT_NE(e.find("events[0].position"), std::string::npos) << e;
}

TEST(TimelineValidation, BadTimesAreNamed) {
  EXPECT_NE(parseError("end_time: 10\nevents:\n  - {t: -1, position: [0, 0, 1]}\n")
                .find("events[0].t"), std::string::npos);
  EXPECT_NE(parseError("end_time: 10\nevents:\n  - {t: 1, duration: -2, position: [0, 0, 1]}\n")
                .find("events[0].duration"), std::string::npos);
  EXPECT_NE(parseError("end_time: 2\nevents:\n  - {t: 1, duration: 4, position: [0, 0, 1]}\n")
                .find("end_time"), std::string::npos);
  EXPECT_NE(parseError("end_time: 0\nevents: []\n").find("end_time"), std::string::npos);
  // Overlapping position segments.
  EXPECT_NE(parseError("end_time: 10\nevents:\n  - {t: 1, duration: 4, position: [0, 0, 1]}\n"
                       "  - {t: 3, position: [1, 0, 1]}\n").find("events[1].t"),
            std::string::npos);
}

TEST(TimelineValidation, AttitudeStepSmoothingIsAtMostPointThreeSeconds) {
  const std::string e = parseError(std::string("attitude_step_duration: 0.5\n") + kMinimal);
  EXPECT_NE(e.find("attitude_step_duration"), std::string::npos) << e;
}

TEST(TimelineValidation, UnknownKeysAndTypesAreNamed) {
  EXPECT_NE(parseError("end_time: 10\nevents:\n  - {t: 1, positon: [0, 0, 1]}\n")
                .find("events[0].positon"), std::string::npos);
  EXPECT_NE(parseError("end_time: 10\nevents:\n  - {t: 1, position: [0, 1]}\n")
                .find("events[0].position"), std::string::npos);
  EXPECT_NE(parseError("end_time: 10\nevents:\n  - {t: 1, action: fly}\n")
                .find("events[0].action"), std::string::npos);
}

TEST(TimelineValidation, EnvelopeStretchAndEventNamesParse) {
  EXPECT_TRUE(parseTimelineYaml(kMinimal).envelope_stretch);  // stretching is the default
  const Timeline tl = parseTimelineYaml(
      "end_time: 10\n"
      "envelope_stretch: false\n"
      "events:\n"
      "  - {t: 1.0, duration: 2.0, position: [0, 0, 1], name: climb}\n");
  EXPECT_FALSE(tl.envelope_stretch);
  EXPECT_EQ(tl.events[0].name, "climb");
  EXPECT_EQ(parseError("end_time: 10\nenvelope_stretch: maybe\nevents: []\n"),
            "`envelope_stretch` must be true or false");
}

TEST(TimelineValidation, MissingFileIsNamed) {
  try {
    loadTimelineFile("/nonexistent/timeline.yaml");
    FAIL() << "no exception";
  } catch (const TimelineError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/timeline.yaml"), std::string::npos);
  }
}
