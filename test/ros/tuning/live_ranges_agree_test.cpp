// The ranges dynamic_reconfigure serves (the descriptions generated from cfg/<Node>.cfg) are the
// ones the YAML validation enforces (docs/live_tuning.md): for every served number, the bounds are
// the table's (include/aerial_phri/common/live_param_table.h), a value just outside either bound
// is refused by the node's validation (through LiveTuning, as the node does) with the parameter
// named, a closed end is accepted and an open end refused. Fails if a .cfg stops reading the
// table, or a validate() gets a bound of its own.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <aerial_phri/AdmittanceConfig.h>
#include <aerial_phri/ControllerCascadedPidConfig.h>
#include <aerial_phri/ControllerFeedbackLinearizationConfig.h>
#include <aerial_phri/ControllerGeometricConfig.h>
#include <aerial_phri/ControllerSuperTwistingConfig.h>
#include <aerial_phri/WrenchObserverConfig.h>

#include "controller/controller_live_tuning.h"

#include "aerial_phri/common/live_param_table.h"
#include "aerial_phri/common/live_tuning.h"
#include "aerial_phri/estimation/wrench_observer_params.h"
#include "aerial_phri/interaction/admittance_params.h"

namespace aerial_phri {
namespace {

std::map<std::string, double> doubles(const dynamic_reconfigure::Config& c) {
  std::map<std::string, double> out;
  for (const auto& d : c.doubles) out[d.name] = d.value;
  return out;
}

// True if `message` refuses a value by the range of the key `where` names (not by another rule,
// such as super-twisting's k1_min <= k1_init <= k1_max or a deadband below its limit).
bool rangeRefusal(const std::string& message, const std::string& where) {
  const auto at = message.find(where);
  if (at == std::string::npos) return false;
  for (const char* phrase : {"must be >", "must be in", "must be <=", "must be finite"})
    if (message.find(phrase, at) != std::string::npos) return true;
  return false;
}

// prefix: how the validation names a key of each group ("admittance/", "", "<law>/", ...).
template <class Settings>
void checkAgreement(const std::vector<std::string>& groups, const std::map<std::string, std::string>& prefix,
                    const dynamic_reconfigure::ConfigDescription& descr, const Settings& base, int expected_count) {
  const auto lo = doubles(descr.min), hi = doubles(descr.max);
  auto member = [](Settings& s, const std::string& key, int i) { return s.member(key, i); };
  int checked = 0;
  for (const auto& kv : lo) {
    const std::string& name = kv.first;
    if (name == "apply_at") continue;
    SCOPED_TRACE(groups.front() + " " + name);
    int index = -1;
    const LiveParamRow* row = nullptr;
    for (const std::string& g : groups)
      if (!row) row = findLiveParamRowByName(g, name, &index);
    ASSERT_NE(row, nullptr) << "served but not in live_param_table.h";
    ASSERT_TRUE(row->live);
    // The served bounds are the table's.
    EXPECT_EQ(kv.second, row->lo);
    EXPECT_EQ(hi.at(name), row->hi);
    const std::string where = "`" + prefix.at(row->group) + row->key;
    auto request = [&](double v) {
      LiveTuning<Settings> t(groups, base, member);
      return t.request({{name, v}}, {}, 0);
    };
    // Just outside each finite bound: refused by the validation's range of this key.
    auto r = request(row->lo - 1e-9 * std::max(1.0, std::abs(row->lo)));
    EXPECT_FALSE(r.accepted) << r.message;
    EXPECT_TRUE(rangeRefusal(r.message, where)) << r.message;
    // The bound itself: an open end refused by the range, a closed one not.
    r = request(row->lo);
    if (row->lo_open) EXPECT_TRUE(!r.accepted && rangeRefusal(r.message, where)) << r.message;
    else EXPECT_TRUE(r.accepted || !rangeRefusal(r.message, where)) << r.message;
    if (std::isfinite(row->hi)) {
      r = request(row->hi + 1e-9 * std::max(1.0, std::abs(row->hi)));
      EXPECT_FALSE(r.accepted) << r.message;
      EXPECT_TRUE(rangeRefusal(r.message, where)) << r.message;
      r = request(row->hi);
      if (row->hi_open) EXPECT_TRUE(!r.accepted && rangeRefusal(r.message, where)) << r.message;
      else EXPECT_TRUE(r.accepted || !rangeRefusal(r.message, where)) << r.message;
    }
    ++checked;
  }
  // Every live row of the groups is served.
  int live = 0;
  for (std::size_t i = 0; i < liveParamRowCount(); ++i)
    for (const std::string& g : groups)
      if (g == liveParamRows()[i].group && liveParamRows()[i].live) live += liveParamRows()[i].count;
  EXPECT_EQ(checked, live);
  EXPECT_EQ(checked, expected_count);
  std::printf("[live_ranges_agree] %s: %d served ranges agree with the YAML validation\n", groups.front().c_str(),
              checked);
}

template <class Settings>
void checkAgreement(const std::string& group, const std::string& prefix,
                    const dynamic_reconfigure::ConfigDescription& descr, const Settings& base, int expected_count) {
  checkAgreement<Settings>(std::vector<std::string>{group}, {{group, prefix}}, descr, base, expected_count);
}

template <class Gains>
void checkController(const dynamic_reconfigure::ConfigDescription& descr, int gain_count) {
  ControllerLiveSettings s;
  s.law = Gains::kLaw;
  s.gains = Gains().toMap();
  checkAgreement<ControllerLiveSettings>({Gains::kLaw, "reference_limits"},
                                         {{Gains::kLaw, std::string(Gains::kLaw) + "/"},
                                          {"reference_limits", "reference_limits/"}},
                                         descr, s, gain_count + 3);
}

TEST(LiveRangesAgree, Admittance) {
  checkAgreement("admittance", "admittance/", aerial_phri::AdmittanceConfig::__getDescriptionMessage__(), AdmittanceParams(),
                 6 * 5 + 4);
}

TEST(LiveRangesAgree, WrenchObserver) {
  WrenchObserverParams p;
  p.tare.automatic = false;  // the hold-time rule (5 time constants) is not a range
  checkAgreement("observer", "", aerial_phri::WrenchObserverConfig::__getDescriptionMessage__(), p, 12);
}

TEST(LiveRangesAgree, Controller) {
  checkController<CascadedPidGains>(aerial_phri::ControllerCascadedPidConfig::__getDescriptionMessage__(), 39);
  checkController<GeometricGains>(aerial_phri::ControllerGeometricConfig::__getDescriptionMessage__(), 25);
  checkController<FeedbackLinearizationGains>(
      aerial_phri::ControllerFeedbackLinearizationConfig::__getDescriptionMessage__(), 39);
  checkController<SuperTwistingGains>(aerial_phri::ControllerSuperTwistingConfig::__getDescriptionMessage__(), 66);
}

}  // namespace
}  // namespace aerial_phri
