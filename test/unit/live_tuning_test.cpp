// Live tuning (include/aerial_phri/common/live_tuning.h, docs/live_tuning.md): a change is
// validated with the YAML validation, refused changes keep the old values with the parameter and
// the number named, accepted ones apply only at the period boundary at or after their apply time.
#include <gtest/gtest.h>

#include "aerial_phri/common/live_param_table.h"
#include "aerial_phri/common/live_tuning.h"
#include "aerial_phri/estimation/wrench_observer_params.h"
#include "aerial_phri/interaction/admittance.h"
#include "aerial_phri/interaction/admittance_params.h"

namespace aerial_phri {
namespace {

constexpr int64_t kMs = 1000000;  // ns

LiveTuning<AdmittanceParams> admittanceTuning(const AdmittanceParams& p = AdmittanceParams()) {
  return LiveTuning<AdmittanceParams>(
      "admittance", p, [](AdmittanceParams& s, const std::string& key, int i) { return s.member(key, i); });
}

TEST(LiveParamTable, NamesAndRowsAreUniqueAndCoverTheKeys) {
  // Every live name maps back to exactly its own (key, index).
  for (std::size_t r = 0; r < liveParamRowCount(); ++r) {
    const LiveParamRow& row = liveParamRows()[r];
    EXPECT_LE(row.lo, row.hi) << row.group << "/" << row.key;
    EXPECT_TRUE(liveParamInRange(row, row.default_value)) << row.group << "/" << row.key << " default";
    for (int i = row.first; i < row.first + row.count; ++i) {
      int index = -1;
      EXPECT_EQ(findLiveParamRowByName(row.group, liveParamName(row, i), &index), &row);
      EXPECT_EQ(index, i);
      EXPECT_EQ(findLiveParamRow(row.group, row.key, i), &row);
    }
  }
  EXPECT_EQ(liveParamName(*findLiveParamRow("admittance", "stiffness", 0), 0), "K_x");
  EXPECT_EQ(liveParamName(*findLiveParamRow("admittance", "mass", 5), 5), "M_yaw");
  EXPECT_EQ(liveParamName(*findLiveParamRow("observer", "momentum/gain", 2), 2), "momentum_gain_fz");
}

TEST(LiveParamTable, EveryLiveRowIsAMemberOfItsSettings) {
  AdmittanceParams a;
  WrenchObserverParams o;
  for (std::size_t r = 0; r < liveParamRowCount(); ++r) {
    const LiveParamRow& row = liveParamRows()[r];
    for (int i = row.first; i < row.first + row.count; ++i) {
      if (std::string(row.group) == "admittance" && row.live) EXPECT_NE(a.member(row.key, i), nullptr) << row.key;
      if (std::string(row.group) == "observer" && row.live) EXPECT_NE(o.member(row.key, i), nullptr) << row.key;
    }
  }
}

TEST(LiveTuning, AcceptedChangeAppliesAtTheFirstBoundaryAtOrAfterItsTime) {
  // Given K_x = 30, when K_x = 20 is requested for t = 10 s,
  auto t = admittanceTuning();
  const auto r = t.request({{"K_x", 20.0}}, {}, 10000 * kMs);
  ASSERT_TRUE(r.accepted) << r.message;
  EXPECT_NE(r.message.find("K_x 30 -> 20 from t = 10 s"), std::string::npos) << r.message;
  // then the client is shown 20 at once, but the settings in use stay 30 until t = 10 s.
  EXPECT_EQ(t.value("K_x"), 20.0);
  EXPECT_FALSE(t.takeDue(9998 * kMs));
  EXPECT_EQ(t.current().stiffness(0), 30.0);
  std::string note;
  EXPECT_TRUE(t.takeDue(10000 * kMs, &note));
  EXPECT_EQ(t.current().stiffness(0), 20.0);
  EXPECT_FALSE(t.pending());
}

TEST(LiveTuning, ApplyAtZeroIsTheNextBoundaryAndQueuedChangesApplyInOrder) {
  auto t = admittanceTuning();
  ASSERT_TRUE(t.request({{"K_x", 20.0}}, {}, 0).accepted);
  ASSERT_TRUE(t.request({{"K_x", 40.0}}, {}, 5000 * kMs).accepted);
  EXPECT_TRUE(t.takeDue(2 * kMs));
  EXPECT_EQ(t.current().stiffness(0), 20.0);
  EXPECT_TRUE(t.takeDue(5000 * kMs));
  EXPECT_EQ(t.current().stiffness(0), 40.0);
}

TEST(LiveTuning, RefusedChangeKeepsTheOldValueAndNamesParameterAndNumber) {
  auto t = admittanceTuning();
  auto r = t.request({{"K_x", -5.0}}, {}, 0);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.message, "K_x = -5 refused: `admittance/stiffness[0]` must be >= 0, got -5; keeping K_x = 30");
  EXPECT_EQ(t.value("K_x"), 30.0);
  EXPECT_FALSE(t.pending());
  // An open end (mass > 0) and a cross-field rule (deadband < max_force) are refused as well.
  EXPECT_FALSE(t.request({{"M_x", 0.0}}, {}, 0).accepted);
  r = t.request({{"force_deadband", 60.0}}, {}, 0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("force_deadband` must be < `admittance/max_force"), std::string::npos) << r.message;
  // One bad value refuses the whole request (never half of it).
  EXPECT_FALSE(t.request({{"K_x", 10.0}, {"K_y", -1.0}}, {}, 0).accepted);
  EXPECT_EQ(t.value("K_x"), 30.0);
  // Unknown and YAML-only names are refused.
  EXPECT_FALSE(t.request({{"K_w", 1.0}}, {}, 0).accepted);
  EXPECT_FALSE(t.request({{"zeta_x", 1.0}}, {}, 0).accepted);
}

TEST(LiveTuning, ObserverGainRangeIsTheYamlOne) {
  WrenchObserverParams p;
  LiveTuning<WrenchObserverParams> t(
      "observer", p, [](WrenchObserverParams& s, const std::string& key, int i) { return s.member(key, i); });
  auto r = t.request({{"momentum_gain_fx", 2000.0}}, {}, 0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("`momentum/gain[0]` must be in (0, 1000] rad/s, got 2000"), std::string::npos) << r.message;
  EXPECT_TRUE(t.request({{"momentum_gain_fx", 1000.0}}, {}, 0).accepted);
}

TEST(Admittance, SetParamsChangesTheSteadyStateKeepsTheStateAndRefusesInvalid) {
  // Given a 1-D push F = 1.5 N along x on K = 30 N/m: x -> F/K = 5 cm; after K = 20: 7.5 cm.
  AdmittanceParams p;
  Admittance a(p);
  a.setCompliant(true);
  a.setNominal(TrajectoryPoint());
  a.setWrench(Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(a.update(0.002));
  EXPECT_NEAR(a.displacement_W().x(), 1.5 / 30.0, 1e-6);
  const double before = a.displacement_W().x();
  AdmittanceParams q = p;
  q.stiffness(0) = 20.0;
  EXPECT_EQ(a.setParams(q), "");
  EXPECT_EQ(a.displacement_W().x(), before);  // no jump at the change
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(a.update(0.002));
  EXPECT_NEAR(a.displacement_W().x(), 1.5 / 20.0, 1e-6);
  q.stiffness(0) = -1.0;
  EXPECT_EQ(a.setParams(q), "`admittance/stiffness[0]` must be >= 0, got -1");
  EXPECT_EQ(a.params().stiffness(0), 20.0);
}

}  // namespace
}  // namespace aerial_phri
