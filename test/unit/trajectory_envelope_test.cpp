// Envelope-aware timelines (model/wrench_envelope.h, trajectory/envelope_stretcher.h): the
// envelope agrees with the exact hover envelope aerial_phri_info prints, a too-fast segment is
// stretched to exactly the share (not more), an attitude the vehicle cannot hold is refused at
// load naming the event, and a feasible timeline comes back unchanged.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/model/controllability.h"
#include "aerial_phri/model/wrench_envelope.h"
#include "aerial_phri/trajectory/envelope_stretcher.h"
#include "test_vehicles.h"

using namespace aerial_phri;

namespace {

std::string configPath(const std::string& file) {
  return std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/" + file;
}

// Independent re-measurement of a fitted timeline: 5x denser than the stretcher samples.
double measuredPeak(const WrenchEnvelope& env, const Timeline& tl, double t0, double t1) {
  EnvelopeStretchParams dense;
  dense.samples_per_segment = 2000;
  return EnvelopeStretcher(env, dense).peakDemand(TrajectoryGenerator(tl), t0, t1);
}

// Hexarotor, level: a 2 m move in x over 2 s peaks at (10/sqrt(3)) 2 / 4 = 2.9 m/s^2, far more
// than the ~0.25 g lateral envelope at hover.
const char* kTooFast =
    "name: too_fast\n"
    "end_time: 30\n"
    "start: {position: [0, 0, 1], from_odometry: false}\n"
    "events:\n"
    "  - {t: 1.0, duration: 2.0, position: [2, 0, 1], name: dash}\n";

}  // namespace

TEST(WrenchEnvelope, HexarotorMatchesTheExactHoverEnvelope) {
  const VehicleParams p = test::loadVehicle("hexarotor_tilted");
  const WrenchEnvelope env(p);
  ASSERT_TRUE(env.fullyActuated());
  const auto exact = hoverWrenchEnvelope(p);  // vertex enumeration (aerial_phri_info's figures)
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Along +-x and +-y at level hover both are the extreme lateral force with the rest held.
  EXPECT_NEAR(p.mass * env.maxAcceleration(I, Eigen::Vector3d::UnitX()), exact[0].max, 1e-6);
  EXPECT_NEAR(-p.mass * env.maxAcceleration(I, -Eigen::Vector3d::UnitX()), exact[0].min, 1e-6);
  EXPECT_NEAR(p.mass * env.maxAcceleration(I, Eigen::Vector3d::UnitY()), exact[1].max, 1e-6);
  EXPECT_NEAR(-p.mass * env.maxAcceleration(I, -Eigen::Vector3d::UnitY()), exact[1].min, 1e-6);
  const double ax = env.maxAcceleration(I, Eigen::Vector3d::UnitX()) / kGravity;
  std::printf("hexarotor lateral acceleration at hover: +x %.3f g (DESIGN: about 0.25 g)\n", ax);
  EXPECT_GT(ax, 0.2);
  EXPECT_LT(ax, 0.3);
  // Rest at level: no demand; roll 0.2 rad is holdable, roll 0.6 rad is not.
  EXPECT_EQ(env.demandOf(I, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                         Eigen::Vector3d::Zero()).demand, 0.0);
  EXPECT_TRUE(env.demandOf(rotationFromRollPitchYaw(0.2, 0, 0), Eigen::Vector3d::Zero(),
                           Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).static_feasible);
  EXPECT_FALSE(env.demandOf(rotationFromRollPitchYaw(0.6, 0, 0), Eigen::Vector3d::Zero(),
                            Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).static_feasible);
}

TEST(WrenchEnvelope, HexarotorHoldsRollPointTwoWithLittleToSpare) {
  // DESIGN: holding roll +0.2 rad uses almost all of the +y margin.
  const VehicleParams p = test::loadVehicle("hexarotor_tilted");
  const WrenchEnvelope env(p);
  const double roll_max = env.maxHoldAngle(Eigen::Vector3d::UnitX());
  std::printf("hexarotor: largest roll held at rest %.4f rad, pitch %.4f rad\n", roll_max,
              env.maxHoldAngle(Eigen::Vector3d::UnitY()));
  EXPECT_GT(roll_max, 0.2);
  EXPECT_LT(roll_max, 0.25);
  // At the boundary the static hold is (just) inside, a little beyond it is not.
  auto hold = [&](double roll) {
    return env.demandOf(rotationFromRollPitchYaw(roll, 0, 0), Eigen::Vector3d::Zero(),
                        Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).static_feasible;
  };
  EXPECT_TRUE(hold(roll_max - 1e-4));
  EXPECT_FALSE(hold(roll_max + 1e-4));
}

TEST(WrenchEnvelope, DeceleratingWhileTiltedIsLimitedToAboutPointTwo) {
  // DESIGN / the earlier flight_test analysis (static wrench solver): at roll 0.2 the largest
  // acceleration along -(1, -1)/sqrt(2) is 0.205 m/s^2, at (0.2, -0.2, -0.52) along +x 0.215.
  const WrenchEnvelope env(test::loadVehicle("hexarotor_tilted"));
  const double a1 = env.maxAcceleration(rotationFromRollPitchYaw(0.2, 0, 0),
                                        Eigen::Vector3d(-1, 1, 0).normalized());
  const double a2 = env.maxAcceleration(rotationFromRollPitchYaw(0.2, -0.2, -0.52),
                                        Eigen::Vector3d::UnitX());
  std::printf("at roll 0.2 along -(1,-1)/sqrt2: %.3f m/s^2 (0.205); at (0.2,-0.2,-0.52) along +x: "
              "%.3f m/s^2 (0.215)\n", a1, a2);
  EXPECT_NEAR(a1, 0.205, 0.002);
  EXPECT_NEAR(a2, 0.215, 0.002);
}

TEST(WrenchEnvelope, OctorotorBisectionMatchesTheExactHoverEnvelope) {
  // n = 8: the bounded least-squares bisection against aerial_phri_info's vertex enumeration.
  const VehicleParams p = test::loadVehicle("octorotor_tilted");
  const WrenchEnvelope env(p);
  ASSERT_TRUE(env.fullyActuated());
  const auto exact = hoverWrenchEnvelope(p);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_NEAR(p.mass * env.maxAcceleration(I, Eigen::Vector3d::UnitX()), exact[0].max,
              1e-5 * exact[0].max);
  EXPECT_NEAR(-p.mass * env.maxAcceleration(I, -Eigen::Vector3d::UnitY()), exact[1].min,
              1e-5 * std::abs(exact[1].min));
}

TEST(EnvelopeStretcher, TooFastSegmentIsStretchedToExactlyTheShare) {
  const WrenchEnvelope env(test::loadVehicle("hexarotor_tilted"));
  for (double share : {0.8, 0.5}) {
    EnvelopeStretchParams params;
    params.share = share;
    const Timeline nominal = parseTimelineYaml(kTooFast);
    std::vector<SegmentStretch> report;
    const Timeline fitted = EnvelopeStretcher(env, params).fit(nominal, &report);
    ASSERT_EQ(report.size(), 1u);
    const SegmentStretch& s = report[0];
    std::printf("share %.2f: %s\n", share, s.describe(share).c_str());
    EXPECT_TRUE(s.stretched);
    EXPECT_NE(s.name.find("events[0] `dash`"), std::string::npos) << s.name;
    EXPECT_DOUBLE_EQ(s.nominal_duration, 2.0);
    EXPECT_GT(s.peak_nominal, 1.0);  // the nominal move is infeasible outright
    // rho scales with 1/k^2: the new duration is 2 sqrt(rho / share).
    EXPECT_NEAR(s.duration, 2.0 * std::sqrt(s.peak_nominal / share), 1e-5);
    EXPECT_DOUBLE_EQ(fitted.events[0].duration, s.duration);
    const double peak = measuredPeak(env, fitted, 1.0, 1.0 + s.duration);
    std::printf("  measured peak %.5f (share %.2f; tolerance: within 1e-3 below)\n", peak, share);
    EXPECT_LE(peak, share * (1.0 + 1e-5));
    EXPECT_GT(peak, share - 1e-3);  // not stretched more than needed
  }
}

TEST(EnvelopeStretcher, StretchPushesTheNextSegmentOfItsKindBack) {
  const WrenchEnvelope env(test::loadVehicle("hexarotor_tilted"));
  // 3 m in 2 s at level (peak 4.3 m/s^2) is stretched past the next move's start at 3.2 s.
  const Timeline nominal = parseTimelineYaml(
      "end_time: 12\n"
      "start: {position: [0, 0, 1], from_odometry: false}\n"
      "events:\n"
      "  - {t: 1.0, duration: 2.0, position: [3, 0, 1]}\n"
      "  - {t: 3.2, duration: 8.0, position: [3.2, 0, 1]}\n");
  std::vector<SegmentStretch> report;
  const Timeline fitted = EnvelopeStretcher(env, EnvelopeStretchParams()).fit(nominal, &report);
  ASSERT_EQ(report.size(), 2u);
  const double end0 = 1.0 + fitted.events[0].duration;
  EXPECT_TRUE(report[0].stretched);
  EXPECT_GT(end0, 3.2);
  EXPECT_NEAR(fitted.events[1].t, end0, 1e-9);  // starts where the stretched one ends
  EXPECT_DOUBLE_EQ(fitted.events[1].duration, 8.0);  // slow enough as written
  EXPECT_FALSE(report[1].stretched);
  EXPECT_NEAR(fitted.end_time, 12.0 + end0 - 3.2, 1e-9);
  EXPECT_TRUE(fitted.validate().empty());
}

TEST(EnvelopeStretcher, AttitudeThatCannotBeHeldIsRefusedNamingTheEvent) {
  const WrenchEnvelope env(test::loadVehicle("hexarotor_tilted"));
  const Timeline tl = parseTimelineYaml(
      "name: lean\n"
      "end_time: 30\n"
      "events:\n"
      "  - {t: 1.0, duration: 4.0, position: [0, 0, 1]}\n"
      "  - {t: 10.0, duration: 20.0, rpy: [0.6, 0, 0], name: lean over}\n");
  try {
    EnvelopeStretcher(env, EnvelopeStretchParams()).fit(tl);
    FAIL() << "roll 0.6 rad accepted";
  } catch (const TimelineError& e) {
    const std::string what = e.what();
    std::printf("refused: %s\n", what.c_str());
    EXPECT_NE(what.find("events[1] `lean over`"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot be held even at rest"), std::string::npos) << what;
  }
  // Stretching off does not let it through either.
  EnvelopeStretchParams off;
  off.stretch = false;
  EXPECT_THROW(EnvelopeStretcher(env, off).fit(tl), TimelineError);
}

TEST(EnvelopeStretcher, FeasibleTimelineIsUnchanged) {
  const WrenchEnvelope env(test::loadVehicle("hexarotor_tilted"));
  // Take off, a slow tilted move and a slow reorientation: well inside the envelope.
  const Timeline tl = parseTimelineYaml(
      "end_time: 60\n"
      "events:\n"
      "  - {t: 0.5, action: takeoff}\n"
      "  - {t: 1.0, duration: 4.0, position: [0, 0, 1]}\n"
      "  - {t: 10.0, duration: 3.0, rpy: [0.1, 0, 0]}\n"
      "  - {t: 15.0, duration: 10.0, position: [0.5, -0.5, 1]}\n"
      "  - {t: 30.0, duration: 8.0, position: [0, 0, 1], rpy: [0, 0, -0.3]}\n");
  std::vector<SegmentStretch> report;
  const Timeline fitted = EnvelopeStretcher(env, EnvelopeStretchParams()).fit(tl, &report);
  EXPECT_EQ(report.size(), 4u);
  for (const SegmentStretch& s : report) {
    std::printf("%s\n", s.describe(0.8).c_str());
    EXPECT_FALSE(s.stretched);
    EXPECT_LE(s.peak, 0.8);
    EXPECT_GT(s.peak, 0.0);
  }
  ASSERT_EQ(fitted.events.size(), tl.events.size());
  for (std::size_t i = 0; i < tl.events.size(); ++i) {
    EXPECT_EQ(fitted.events[i].t, tl.events[i].t);
    EXPECT_EQ(fitted.events[i].duration, tl.events[i].duration);
  }
  EXPECT_EQ(fitted.end_time, tl.end_time);
}

TEST(EnvelopeStretcher, TimelineThatOptsOutIsCheckedButKept) {
  // hover_and_reorient keeps issue 4's 0.3 s attitude steps (their timing is the requirement):
  // they exceed the torque envelope briefly, which is reported, not stretched.
  const WrenchEnvelope env(test::loadVehicle("hexarotor_tilted"));
  const Timeline tl = loadTimelineFile(configPath("timeline_hover_and_reorient.yaml"));
  EXPECT_FALSE(tl.envelope_stretch);
  std::vector<SegmentStretch> report;
  const Timeline fitted = EnvelopeStretcher(env, EnvelopeStretchParams()).fit(tl, &report);
  int over = 0;
  for (const SegmentStretch& s : report) {
    EXPECT_FALSE(s.stretched);
    over += s.peak > 0.8;
  }
  EXPECT_GT(over, 0);  // the 0.3 s yaw step alone asks ~20x the yaw envelope
  for (std::size_t i = 0; i < tl.events.size(); ++i)
    EXPECT_EQ(fitted.events[i].duration, tl.events[i].duration);
}

TEST(EnvelopeStretcher, EveryShippedFullyActuatedTimelineLoads) {
  for (const char* file : {"timeline_hover.yaml", "timeline_hover_and_reorient.yaml",
                           "timeline_push_interaction.yaml", "timeline_six_dof_tracking.yaml"}) {
    const Timeline tl = loadTimelineFile(configPath(file));
    for (const char* vehicle : {"hexarotor_tilted", "octorotor_tilted"}) {
      // The reorienting timelines are the hexarotor's: the octorotor example (lateral envelope
      // +-0.24 g in every direction) cannot hold roll 0.2 and pitch -0.2 together (0.28 g).
      if (std::string(vehicle) != "hexarotor_tilted" && tl.name != "hover" &&
          tl.name != "push_interaction")
        continue;
      const WrenchEnvelope env(test::loadVehicle(vehicle));
      std::vector<SegmentStretch> report;
      EXPECT_NO_THROW(EnvelopeStretcher(env, EnvelopeStretchParams()).fit(tl, &report))
          << file << " on " << vehicle;
      for (const SegmentStretch& s : report)
        if (s.stretched) std::printf("%s on %s: %s\n", file, vehicle, s.describe(0.8).c_str());
    }
  }
}

TEST(EnvelopeStretcher, ShippedSixDofTimelineIsStretchedWithinTheShare) {
  const WrenchEnvelope env(test::loadVehicle("hexarotor_tilted"));
  const Timeline tl = loadTimelineFile(configPath("timeline_six_dof_tracking.yaml"));
  std::vector<SegmentStretch> report;
  const Timeline fitted = EnvelopeStretcher(env, EnvelopeStretchParams()).fit(tl, &report);
  int stretched = 0;
  for (const SegmentStretch& s : report) {
    std::printf("%s\n", s.describe(0.8).c_str());
    stretched += s.stretched;
    const double T = fitted.events[s.event].duration > 0.0 ? fitted.events[s.event].duration
                                                           : fitted.attitude_step_duration;
    EXPECT_LE(measuredPeak(env, fitted, fitted.events[s.event].t, fitted.events[s.event].t + T),
              0.8 * (1.0 + 1e-4)) << s.name;
  }
  // The moves made while tilted (20 s and 30 s) exceed the envelope as written.
  EXPECT_GE(stretched, 2);
  EXPECT_TRUE(fitted.validate().empty());
}

TEST(EnvelopeStretcher, OctorotorCannotHoldTheHexarotorsCombinedTilt) {
  // Refused at load, naming the pitch step that reaches the combined tilt.
  const WrenchEnvelope env(test::loadVehicle("octorotor_tilted"));
  const Timeline tl = loadTimelineFile(configPath("timeline_six_dof_tracking.yaml"));
  try {
    EnvelopeStretcher(env, EnvelopeStretchParams()).fit(tl);
    FAIL() << "accepted";
  } catch (const TimelineError& e) {
    EXPECT_NE(std::string(e.what()).find("events[4]"), std::string::npos) << e.what();
  }
}

TEST(EnvelopeStretcher, RefusesUnderactuatedVehiclesAndBadParameters) {
  const WrenchEnvelope quad(test::loadVehicle("crazyflie_x"));
  EXPECT_FALSE(quad.fullyActuated());
  EXPECT_THROW(EnvelopeStretcher(quad, EnvelopeStretchParams()), std::invalid_argument);
  EnvelopeStretchParams bad;
  bad.share = 1.2;
  EXPECT_EQ(bad.validate(), "`envelope_share` must be in (0, 1], got 1.2");
  bad.share = std::nan("");
  EXPECT_FALSE(bad.validate().empty());
}
