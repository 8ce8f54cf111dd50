// The admittance as a lockstep participant (aerial_phri/lockstep/admittance_participant.h),
// behaviour against physics and the rules, with the shipped hexarotor settings read by
// the node's own reader (config/hexarotor_tilted_admittance.yaml: M 3 kg, K 30 N/m, zeta 1):
// a constant push displaces the reference by F/K at steady state without overshoot (a critically
// damped mass-spring-damper); an estimate that stops is held for estimate_timeout, then zero (the
// reference returns to the nominal one); nothing is shaped before the observer's tare when
// wait_for_tare; the answer to t_k uses inputs stamped t_{k-1} only; a nominal reference beyond
// the bounds is refused; live changes apply at their period boundary.
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "aerial_phri/common/yaml_param_source.h"
#include "recording_param_source.h"
#include "aerial_phri/lockstep/admittance_participant.h"
#include "aerial_phri/lockstep/input_limits.h"

namespace aerial_phri {
namespace lockstep {
namespace {

constexpr int64_t kPeriodNs = 2000000;  // 500 Hz
constexpr double kDt = 2e-3;

YamlParamSource shippedSource() {
  YamlParamSource src;
  src.load(std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/hexarotor_tilted_admittance.yaml");
  return src;
}

// flight.launch with an observer, a run that starts hovering (engage_after 0).
AdmittanceSettings shipped() {
  YamlParamSource src = shippedSource();
  src.set("wait_for_tare", true);
  src.set("engage_after", 0.0);
  AdmittanceSettings s = readAdmittanceSettings(src);
  s.params.shape_roll_pitch = true;  // the tilted hexarotor is fully actuated
  return s;
}

// The lockstep loop around the participant: the vehicle hovers at the nominal pose (1 m), the
// controller armed (its latched state from before the first state, as the batch runner sends it),
// every input of t_k delivered after the answer to t_k.
struct Loop {
  explicit Loop(const AdmittanceSettings& s, bool tared = true) : adm(s) {
    nominal.p_W = Eigen::Vector3d(0, 0, 1);
    adm.controllerMode(std::numeric_limits<int64_t>::min(), ControllerMode::kArmed);
    if (tared) adm.bias(0);
  }
  // Answers t_k, then delivers the nominal and the estimate (force in world = body: level) of t_k.
  const TrajectoryPoint& step(const Eigen::Vector3d& force_W, bool deliver_estimate = true) {
    const TrajectoryPoint& r = adm.answer(t, nominal.p_W, Eigen::Matrix3d::Identity());
    adm.nominal(t, nominal);
    BodyWrench w;
    w.force_B = force_W;
    if (deliver_estimate) adm.estimate(t, w, "hex/base_link");
    t += kPeriodNs;
    return r;
  }
  AdmittanceParticipant adm;
  TrajectoryPoint nominal;
  int64_t t = 0;
};

TEST(AdmittanceParticipant, ConstantPushDisplacesByForceOverStiffnessWithoutOvershoot) {
  const AdmittanceSettings s = shipped();
  Loop l(s);
  for (int k = 0; k < 50; ++k) l.step(Eigen::Vector3d::Zero());  // quiet: it engages
  ASSERT_TRUE(l.adm.engagement().engaged()) << l.adm.engagement().reason();
  // Given a 1.5 N push along world x (the requirement: K_x = 30 N/m, 1.5 N -> 5 cm),
  const double F = 1.5, K = s.params.stiffness(0), expected = F / K;
  double peak = 0.0, x = 0.0;
  for (int k = 0; k * kDt < 6.0; ++k) {
    x = l.step(Eigen::Vector3d(F, 0, 0)).p_W.x();
    peak = std::max(peak, x);
  }
  std::printf("  1.5 N push: reference x %.6f m after 6 s (F/K = %.6f m), peak %.6f m (zeta %.2f)\n", x, expected,
              peak, s.params.dampingRatio()(0));
  // Then the reference is F/K away (within 0.1 %) and never beyond it (critically damped).
  EXPECT_NEAR(x, expected, 1e-3 * expected);
  EXPECT_LE(peak, expected * (1.0 + 1e-6));
  EXPECT_NEAR(l.adm.admittance().displacement_W().x(), expected, 1e-3 * expected);
}

TEST(AdmittanceParticipant, StaleEstimateIsHeldForTheTimeoutThenZero) {
  const AdmittanceSettings s = shipped();
  Loop l(s);
  for (int k = 0; k < 50; ++k) l.step(Eigen::Vector3d::Zero());
  for (int k = 0; k * kDt < 6.0; ++k) l.step(Eigen::Vector3d(1.5, 0, 0));
  // Given the observer stops answering: the lockstep host is told to wait for it,
  l.step(Eigen::Vector3d(1.5, 0, 0), false);
  EXPECT_TRUE(l.adm.inputsMissing());
  // and once it answered without it (the wait timed out), it no longer waits for the observer.
  int held = 0;
  double x = 0.0;
  for (int k = 0; k * kDt < 5.0; ++k) {
    x = l.step(Eigen::Vector3d::Zero(), false).p_W.x();
    EXPECT_FALSE(l.adm.inputsMissing());
    if (l.adm.admittance().appliedForce_W().norm() > 0.0) ++held;
  }
  std::printf("  estimate stopped: held %d periods (estimate_timeout %.3f s = %d periods), reference x %.2e m "
              "5 s later\n", held, s.estimate_timeout, static_cast<int>(std::lround(s.estimate_timeout / kDt)), x);
  // Then the last estimate counts while at most estimate_timeout old, then zero: no push, the
  // reference back at the nominal one (critically damped from 5 cm: < 1e-4 m after 5 s).
  EXPECT_EQ(held, static_cast<int>(std::lround(s.estimate_timeout / kDt)));
  EXPECT_LT(std::abs(x), 1e-4);
}

TEST(AdmittanceParticipant, NotEngagedBeforeTheTareWhenWaitForTare) {
  const AdmittanceSettings s = shipped();
  Loop l(s, /*tared=*/false);
  // Given no wrench/bias yet, a push shapes nothing (the model error would be a false wrench),
  for (int k = 0; k * kDt < 3.0; ++k) EXPECT_EQ(l.step(Eigen::Vector3d(1.5, 0, 0)).p_W.x(), 0.0);
  EXPECT_FALSE(l.adm.engagement().engaged());
  EXPECT_EQ(l.adm.engagement().reason(), "waiting for the observer's tare (~wait_for_tare)");
  // When the observer tares during the push, it still waits for a quiet estimate (engaging into
  // a push would step the reference),
  l.adm.bias(l.t - kPeriodNs);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(l.step(Eigen::Vector3d(1.5, 0, 0)).p_W.x(), 0.0);
  EXPECT_NE(l.adm.engagement().reason().find("waiting for a quiet estimate"), std::string::npos)
      << l.adm.engagement().reason();
  // then engages once released, and the next push is shaped to F/K.
  for (int k = 0; k < 10; ++k) l.step(Eigen::Vector3d::Zero());
  EXPECT_TRUE(l.adm.engagement().engaged()) << l.adm.engagement().reason();
  double x = 0.0;
  for (int k = 0; k * kDt < 6.0; ++k) x = l.step(Eigen::Vector3d(1.5, 0, 0)).p_W.x();
  EXPECT_NEAR(x, 1.5 / s.params.stiffness(0), 1e-4);
  bool logged = false;
  for (const ParticipantEvent& e : l.adm.events().take()) logged = logged || e.key == "engage";
  EXPECT_TRUE(logged);
}

TEST(AdmittanceParticipant, AnswerToTkUsesInputsStampedBeforeTkOnly) {
  Loop l(shipped());
  for (int k = 0; k < 50; ++k) l.step(Eigen::Vector3d::Zero());
  // Given an estimate stamped t_k that arrives before the answer to t_k (a fast observer),
  BodyWrench w;
  w.force_B = Eigen::Vector3d(2.0, 0, 0);
  l.adm.estimate(l.t, w, "hex/base_link");
  EXPECT_FALSE(l.adm.inputsMissing());
  // then the answer to t_k still uses the one of t_{k-1} (zero),
  l.adm.answer(l.t, l.nominal.p_W, Eigen::Matrix3d::Identity());
  EXPECT_EQ(l.adm.admittance().appliedForce_W().norm(), 0.0);
  l.adm.nominal(l.t, l.nominal);
  l.t += kPeriodNs;
  // and the answer to t_{k+1} uses it.
  l.adm.answer(l.t, l.nominal.p_W, Eigen::Matrix3d::Identity());
  EXPECT_DOUBLE_EQ(l.adm.admittance().appliedForce_W().x(), 2.0);
}

TEST(AdmittanceParticipant, BadInputsAreRefusedNamed) {
  Loop l(shipped());
  for (int k = 0; k < 5; ++k) l.step(Eigen::Vector3d::Zero());
  l.adm.events().take();
  // A nominal reference beyond kNominalMaxPosition: refused, the last one kept.
  TrajectoryPoint far;
  far.p_W = Eigen::Vector3d(2.0 * kNominalMaxPosition, 0, 0);
  l.adm.nominal(l.t, far);
  std::vector<ParticipantEvent> ev = l.adm.events().take();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].key, "nominal");
  EXPECT_NE(ev[0].text.find("absurd; keeping the last one"), std::string::npos) << ev[0].text;
  // An estimate above admittance/max_force (50 N) is zero where it is used.
  l.step(Eigen::Vector3d(60.0, 0, 0));  // answers t_k, delivers the estimate of t_k
  l.adm.answer(l.t, l.nominal.p_W, Eigen::Matrix3d::Identity());
  EXPECT_EQ(l.adm.admittance().appliedForce_W().norm(), 0.0);
  ev = l.adm.events().take();
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].key, "estimate_absurd");
  EXPECT_NE(ev[0].text.find("admittance/max_force 50 N"), std::string::npos) << ev[0].text;
  // A non-finite estimate and one in a foreign frame count as zero, named.
  BodyWrench nan;
  nan.force_B.y() = std::nan("");
  l.adm.estimate(l.t, nan, "hex/base_link");
  BodyWrench w;
  w.force_B.x() = 1.0;
  l.adm.estimate(l.t + kPeriodNs, w, "world");
  ev = l.adm.events().take();
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NE(ev[0].text.find("wrench/estimate.wrench.force.y is not finite"), std::string::npos) << ev[0].text;
  EXPECT_NE(ev[1].text.find("`world` is not the body frame"), std::string::npos) << ev[1].text;
}

TEST(AdmittanceParticipant, LiveChangesApplyAtTheirPeriodBoundary) {
  const AdmittanceSettings s = shipped();
  Loop l(s);
  for (int k = 0; k < 50; ++k) l.step(Eigen::Vector3d::Zero());
  for (int k = 0; k * kDt < 6.0; ++k) l.step(Eigen::Vector3d(1.5, 0, 0));
  // K_x 30 -> 15 from a given state on: before it F/30, after it settles at F/15.
  const int64_t at = l.t + 10 * kPeriodNs;
  ASSERT_TRUE(l.adm.liveTuning().request({{"K_x", 15.0}}, {}, at).accepted);
  double x = 0.0;
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(l.step(Eigen::Vector3d(1.5, 0, 0)).p_W.x(), 0.05, 1e-4);
  for (int k = 0; k * kDt < 8.0; ++k) x = l.step(Eigen::Vector3d(1.5, 0, 0)).p_W.x();
  EXPECT_NEAR(x, 0.1, 1e-3);
  // compliant false (the ~compliant service): stiff, the displacement decays to the nominal.
  ASSERT_TRUE(l.adm.liveTuning().request({}, {{"compliant", false}}, 0).accepted);
  for (int k = 0; k * kDt < 8.0; ++k) x = l.step(Eigen::Vector3d(1.5, 0, 0)).p_W.x();
  EXPECT_FALSE(l.adm.compliant());
  EXPECT_LT(std::abs(x), 1e-3);
  // A refused value names the parameter and changes nothing.
  const auto r = l.adm.liveTuning().request({{"K_x", -5.0}}, {}, 0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("admittance/stiffness[0]"), std::string::npos) << r.message;
}

TEST(AdmittanceSettings, ReaderNamesTheKey) {
  auto message = [](const std::string& key, const std::string& value) {
    YamlParamSource src = shippedSource();
    if (!key.empty()) src.set(key, value);
    try {
      readAdmittanceSettings(src);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("", ""), "");
  EXPECT_NE(message("mass", "[3, 3, 0, 0.2, 0.2, 0.2]").find("`admittance/mass[2]` must be > 0"), std::string::npos);
  EXPECT_NE(message("stiffness", "[30, 30, 30]").find("`admittance/stiffness` needs 6 values"), std::string::npos);
  EXPECT_NE(message("estimate_timeout", "0").find("`estimate_timeout` must be in (0, 1] s, got 0"),
            std::string::npos);
  EXPECT_NE(message("airborne_height", "0").find("`airborne_height` must be in (0, 10] m, got 0"), std::string::npos);
  EXPECT_NE(message("compliant", "0.5").find("compliant"), std::string::npos);
  // The shipped values as the node reads them (no default stands in for a file's value).
  YamlParamSource src = shippedSource();
  const AdmittanceSettings s = readAdmittanceSettings(src);
  EXPECT_EQ(s.engagement.engage_after, 8.0);
  EXPECT_EQ(s.estimate_wait, 0.25);
  EXPECT_EQ(s.params.stiffness(0), 30.0);
  EXPECT_TRUE(src.unreadOverrides().empty());
}

// One reader for the node and the batch runner: every key of every shipped file is one it reads
// (the node and the runner cannot disagree on a key or a default: there is no second copy).
TEST(AdmittanceSettings, EveryShippedKeyIsRead) {
  for (const char* vehicle : {"hexarotor_tilted", "octorotor_tilted", "crazyflie_plus", "crazyflie_x"}) {
    YamlParamSource src;
    src.load(std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/" + vehicle + "_admittance.yaml");
    test::RecordingParamSource rec(src);
    EXPECT_NO_THROW(readAdmittanceSettings(rec)) << vehicle;
    for (const std::string& k : rec.unasked()) ADD_FAILURE() << vehicle << "_admittance.yaml: `" << k << "` is read by no one";
  }
}

}  // namespace
}  // namespace lockstep
}  // namespace aerial_phri
