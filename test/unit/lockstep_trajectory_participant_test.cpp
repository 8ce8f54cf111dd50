// lockstep::TrajectoryParticipant and its settings (aerial_phri/lockstep/trajectory_*.h): the
// trajectory player's rules, asserted against the requirement they implement (issue 4's
// timeline playback, issue 20's one-class-two-hosts), without ROS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "aerial_phri/common/yaml_param_source.h"
#include "aerial_phri/lockstep/stamp.h"
#include "aerial_phri/lockstep/trajectory_participant.h"
#include "aerial_phri/lockstep/trajectory_settings.h"
#include "aerial_phri/model/urdf_loader.h"

namespace aerial_phri {
namespace lockstep {
namespace {

constexpr int64_t kPeriodNs = 2000000;         // 500 Hz, the simulator's default control period
constexpr int64_t kT0Ns = 12345678901;         // a run does not start at 0 (a clock of 12.3 s)

const char* const kTimeline = R"(name: test
end_time: 6.0
start: {position: [0, 0, 0], from_odometry: true}
events:
  - {t: 0.5, action: takeoff}
  - {t: 1.0, duration: 2.0, position: [0.5, -0.2, 1.0]}
  - {t: 1.5, duration: 1.0, rpy: [0, 0, 0.3]}
  - {t: 4.001, action: land}
)";

const Eigen::Quaterniond kLevel = Eigen::Quaterniond::Identity();

void expectSameBits(const TrajectoryPoint& a, const TrajectoryPoint& b) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.p_W(i), b.p_W(i));
    EXPECT_EQ(a.v_W(i), b.v_W(i));
    EXPECT_EQ(a.a_W(i), b.a_W(i));
    EXPECT_EQ(a.omega_W(i), b.omega_W(i));
  }
  EXPECT_EQ((a.R_W_B - b.R_W_B).cwiseAbs().maxCoeff(), 0.0);
}

// Given a timeline, when the player answers every 2 ms state from t_0, then each answer is the
// generator's sample at t_k - t_0 (durationSec: the nodes' dt) to the bit, with the start taken
// from the first state's position.
TEST(TrajectoryParticipant, AnswerIsTheGeneratorSampleAtTimelineTime) {
  const Timeline file = parseTimelineYaml(kTimeline);
  TrajectoryParticipant player(file);
  const Eigen::Vector3d rest_W(0.3, -0.1, 0.02);
  Timeline expected_timeline = file;
  expected_timeline.start_position_W = rest_W;  // from_odometry: the first measured position
  const TrajectoryGenerator generator(expected_timeline);
  TrajectoryAnswer a;
  double max_err = 0.0;
  for (int64_t k = 0; k <= 3500; ++k) {
    const int64_t stamp = kT0Ns + k * kPeriodNs;
    // Later positions differ (the vehicle moved): only the first one sets the start.
    ASSERT_TRUE(player.answer(stamp, rest_W + 0.001 * k * Eigen::Vector3d::UnitZ(), kLevel, &a));
    const double t = durationSec(stamp - kT0Ns);
    EXPECT_EQ(a.t, t);
    const TrajectoryPoint g = generator.sample(t);
    max_err = std::max(max_err, (a.reference.p_W - g.p_W).norm());
    if (k % 250 == 0) expectSameBits(a.reference, g);
  }
  std::printf("max |answer - generator.sample(t)| over 7 s: %.3g m (requirement: 0, bit-identical)\n", max_err);
  EXPECT_EQ(max_err, 0.0);
  EXPECT_EQ(player.t0Ns(), kT0Ns);
  EXPECT_EQ(player.timeline().start_position_W, rest_W);
  // The move's goal is reached at t = 3 s and held after end_time (6 s), at rest.
  ASSERT_TRUE(player.answer(kT0Ns + 20000000000, rest_W, kLevel, &a));
  EXPECT_NEAR((a.reference.p_W - Eigen::Vector3d(0.5, -0.2, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(a.reference.v_W.norm(), 0.0);
  EXPECT_TRUE(player.events().empty());
}

// Given takeoff at 0.5 s and land at 4.001 s, when the player answers 2 ms states, then each
// action comes exactly once, with the first state at or after its time (event time in
// (t_{k-1}, t_k]); a republished state brings no action again.
TEST(TrajectoryParticipant, TakeoffAndLandComeOnceAtTheirTimes) {
  TrajectoryParticipant player(parseTimelineYaml(kTimeline));
  TrajectoryAnswer a;
  std::vector<std::pair<TimelineAction, double>> seen;
  for (int64_t k = 0; k <= 4000; ++k) {
    const int64_t stamp = kT0Ns + k * kPeriodNs;
    ASSERT_TRUE(player.answer(stamp, Eigen::Vector3d::Zero(), kLevel, &a));
    for (TimelineAction x : a.actions) seen.emplace_back(x, a.t);
    ASSERT_TRUE(player.answer(stamp, Eigen::Vector3d::Zero(), kLevel, &a));  // republished t_k
    EXPECT_TRUE(a.repeated);
    EXPECT_TRUE(a.actions.empty());
  }
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].first, TimelineAction::kTakeoff);
  EXPECT_EQ(seen[0].second, 0.5);  // state 250: exactly 0.5 s
  EXPECT_EQ(seen[1].first, TimelineAction::kLand);
  EXPECT_NEAR(seen[1].second, 4.002, 1e-12);  // the first state after 4.001 s (states every 2 ms)
  std::printf("takeoff at t = %.3f s (event 0.5), land at t = %.3f s (event 4.001): once each\n",
              seen[0].second, seen[1].second);
}

// A republished state is answered with the same point; an older one is ignored; a non-finite
// pose is ignored and said; a stamp the host's clock has not reached is ignored and said.
TEST(TrajectoryParticipant, RepeatedOldInvalidAndFutureStates) {
  TrajectoryParticipant player(parseTimelineYaml(kTimeline));
  TrajectoryAnswer a, b;
  for (int64_t k = 0; k <= 600; ++k) ASSERT_TRUE(player.answer(kT0Ns + k * kPeriodNs, Eigen::Vector3d::Zero(), kLevel, &a));
  ASSERT_TRUE(player.answer(kT0Ns + 600 * kPeriodNs, Eigen::Vector3d(5, 5, 5), kLevel, &b));
  EXPECT_TRUE(b.repeated);
  expectSameBits(a.reference, b.reference);
  // Old (0.2 s back, within the 0.5 s tolerance): ignored, no event.
  EXPECT_FALSE(player.answer(kT0Ns + 500 * kPeriodNs, Eigen::Vector3d::Zero(), kLevel, &b));
  EXPECT_TRUE(player.events().empty());
  // Non-finite position or attitude: ignored, warned, counted.
  EXPECT_FALSE(player.answer(kT0Ns + 601 * kPeriodNs, Eigen::Vector3d(NAN, 0, 0), kLevel, &b));
  EXPECT_FALSE(player.answer(kT0Ns + 601 * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Quaterniond(NAN, 0, 0, 0), &b));
  EXPECT_EQ(player.invalidStates(), 2u);
  std::vector<ParticipantEvent> ev = player.events().take();
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].key, "invalid_state");
  EXPECT_NE(ev[0].text.find("not finite"), std::string::npos);
  // The host's clock has not reached the stamp: ignored, warned; time does not move.
  TrajectoryHostChecks host;
  host.clock_reaches = [](int64_t) { return false; };
  EXPECT_FALSE(player.answer(kT0Ns + 601 * kPeriodNs, Eigen::Vector3d::Zero(), kLevel, &b, host));
  EXPECT_EQ(player.futureStates(), 1u);
  ev = player.events().take();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].key, "future_state");
  EXPECT_EQ(player.lastStampNs(), kT0Ns + 600 * kPeriodNs);
}

// A state more than time_jump_tolerance older, with the host's clock gone back (a restarted
// simulator): the timeline restarts there (t_0 = that state, start from its position) and its
// takeoff comes again; without the host's confirmation it is an old state, ignored.
TEST(TrajectoryParticipant, TimeJumpBackRestartsTheTimelineOnlyWhenTheClockWentBack) {
  TrajectoryParticipant player(parseTimelineYaml(kTimeline), 0.5);
  TrajectoryAnswer a;
  for (int64_t k = 0; k <= 1000; ++k) ASSERT_TRUE(player.answer(kT0Ns + k * kPeriodNs, Eigen::Vector3d::Zero(), kLevel, &a));
  const int64_t back = kT0Ns - 1000000000;  // 3 s before the last state
  EXPECT_FALSE(player.answer(back, Eigen::Vector3d::Zero(), kLevel, &a));  // no host: old
  TrajectoryHostChecks host;
  host.clock_went_back = [](int64_t) { return false; };
  EXPECT_FALSE(player.answer(back, Eigen::Vector3d::Zero(), kLevel, &a, host));
  EXPECT_EQ(player.restarts(), 0u);
  host.clock_went_back = [](int64_t) { return true; };
  const Eigen::Vector3d p(1.0, 2.0, 0.0);
  ASSERT_TRUE(player.answer(back, p, kLevel, &a, host));
  EXPECT_EQ(player.restarts(), 1u);
  EXPECT_EQ(player.t0Ns(), back);
  EXPECT_EQ(a.t, 0.0);
  EXPECT_EQ(a.reference.p_W, p);
  const std::vector<ParticipantEvent> ev = player.events().take();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].key, "time_jump");
  int takeoffs = 0;
  for (int64_t k = 1; k <= 300; ++k) {
    ASSERT_TRUE(player.answer(back + k * kPeriodNs, p, kLevel, &a));
    for (TimelineAction x : a.actions) takeoffs += x == TimelineAction::kTakeoff;
  }
  EXPECT_EQ(takeoffs, 1);
}

TEST(TrajectoryParticipant, RefusesAnInvalidTimelineOrTolerance) {
  Timeline bad = parseTimelineYaml(kTimeline);
  bad.end_time = -1.0;
  EXPECT_THROW(TrajectoryParticipant p(bad), TimelineError);
  EXPECT_THROW(TrajectoryParticipant p(parseTimelineYaml(kTimeline), 0.0), std::invalid_argument);
}

// --- settings ---------------------------------------------------------------------------------------
TEST(TrajectorySettings, DefaultsAreTheDocumentedOnesAndKeysAreRead) {
  YamlParamSource empty;
  const TrajectorySettings d = readTrajectorySettings(empty);
  EXPECT_EQ(d.frame_id, "world");
  EXPECT_EQ(d.envelope.share, 0.8);
  EXPECT_TRUE(d.envelope.stretch);
  EXPECT_EQ(d.envelope.max_stretch, 10.0);
  EXPECT_EQ(d.time_jump_tolerance, 0.5);
  EXPECT_EQ(d.clock_wait, 0.5);
  EXPECT_EQ(d.future_clock_wait, 0.02);
  EXPECT_EQ(d.max_state_step, 0.005);
  EXPECT_EQ(d.future_stamp_tolerance, 0.0);
  YamlParamSource src;
  src.set("envelope_share", 0.6);
  src.set("envelope_stretch", false);
  src.set("state_source", std::string("flight_manager"));
  src.set("timeline", std::string("/tmp/t.yaml"));
  const TrajectorySettings s = readTrajectorySettings(src);
  EXPECT_EQ(s.envelope.share, 0.6);
  EXPECT_FALSE(s.envelope.stretch);
  EXPECT_EQ(s.state_source, "/flight_manager");  // a relative node name is made absolute
  EXPECT_EQ(s.timeline, "/tmp/t.yaml");
}

TEST(TrajectorySettings, RefusesOutOfRangeNamingTheKey) {
  auto refusal = [](const std::string& key, const std::string& value) {
    YamlParamSource src;
    src.set(key, value);
    try {
      readTrajectorySettings(src);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("envelope_share", "1.2").find("`envelope_share` must be in (0, 1], got 1.2"), std::string::npos);
  EXPECT_NE(refusal("envelope_max_stretch", "1").find("`envelope_max_stretch`"), std::string::npos);
  EXPECT_NE(refusal("time_jump_tolerance", "0").find("`time_jump_tolerance` must be in (0, 100], got 0"), std::string::npos);
  EXPECT_NE(refusal("clock_wait", "6").find("`clock_wait`"), std::string::npos);
  EXPECT_NE(refusal("envelope_stretch", "0.3").find("`envelope_stretch`"), std::string::npos);  // wrong type
}

// --- envelope fit (the one function node and batch call) ------------------------------------------
const char* const kDash = R"(name: dash
end_time: 30
start: {position: [0, 0, 1], from_odometry: false}
events:
  - {t: 1.0, duration: 2.0, position: [3, 0, 1], name: dash}
)";

TEST(FitTimelineToEnvelope, StretchesADashForTheHexarotorAndLeavesOthersAlone) {
  const Timeline dash = parseTimelineYaml(kDash);
  const EnvelopeStretchParams params;  // share 0.8
  ParticipantEvents events;
  EnvelopeFitReport report;
  // No description: unchanged, said once.
  Timeline same = fitTimelineToEnvelope(dash, nullptr, params, &events, &report);
  EXPECT_FALSE(report.checked);
  EXPECT_EQ(same.events[0].duration, 2.0);
  EXPECT_EQ(events.take().size(), 1u);
  // The tilted hexarotor: 3 m in 2 s asks ~4.3 m/s^2 of a ~2.45 m/s^2 lateral envelope.
  const VehicleParams hex =
      loadVehicleFromUrdfFile(std::string(AERIAL_PHRI_SOURCE_DIR) + "/urdf/hexarotor_tilted.urdf");
  const Timeline fitted = fitTimelineToEnvelope(dash, &hex, params, &events, &report);
  EXPECT_TRUE(report.checked);
  EXPECT_EQ(report.stretched, 1);
  ASSERT_EQ(report.lines.size(), 1u);
  EXPECT_NE(report.lines[0].find("events[0] `dash`"), std::string::npos);
  std::printf("dash: 2.000 s stretched to %.3f s (share 0.8)\n", fitted.events[0].duration);
  EXPECT_GT(fitted.events[0].duration, 2.5);  // k = sqrt(peak / share) with peak well above the share
  // The same function the batch runner calls gives the same timeline (the node's and batch's fit).
  const Timeline again = fitTimelineToEnvelope(dash, &hex, params, &events, nullptr);
  EXPECT_EQ(again.events[0].duration, fitted.events[0].duration);
  // A quadrotor is not checked.
  const VehicleParams quad =
      loadVehicleFromUrdfFile(std::string(AERIAL_PHRI_SOURCE_DIR) + "/urdf/crazyflie_x.urdf");
  events.take();
  fitTimelineToEnvelope(dash, &quad, params, &events, &report);
  EXPECT_FALSE(report.checked);
  const std::vector<ParticipantEvent> ev = events.take();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NE(ev[0].text.find("not fully actuated"), std::string::npos);
}

}  // namespace
}  // namespace lockstep
}  // namespace aerial_phri
