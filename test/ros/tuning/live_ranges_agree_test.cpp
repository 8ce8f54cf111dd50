// The ranges dynamic_reconfigure serves (the descriptions generated from cfg/<Node>.cfg) are the
// ones the YAML validation enforces (docs/live_tuning.md): for every served number, the bounds are
// the table's (include/aerial_phri/common/live_param_table.h), a value just outside either bound
// is refused by the node's validation (through LiveTuning, as the node does) with the parameter
// named, a closed end is accepted and an open end refused. Fails if a .cfg stops reading the
// table, or a validate() gets a bound of its own.
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include <aerial_phri/AdmittanceConfig.h>
#include <aerial_phri/WrenchObserverConfig.h>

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

template <class Settings>
void checkAgreement(const std::string& group, const dynamic_reconfigure::ConfigDescription& descr,
                    const Settings& base, int expected_count) {
  const auto lo = doubles(descr.min), hi = doubles(descr.max);
  auto member = [](Settings& s, const std::string& key, int i) { return s.member(key, i); };
  int checked = 0;
  for (const auto& kv : lo) {
    const std::string& name = kv.first;
    if (name == "apply_at") continue;
    SCOPED_TRACE(group + " " + name);
    int index = -1;
    const LiveParamRow* row = findLiveParamRowByName(group, name, &index);
    ASSERT_NE(row, nullptr) << "served but not in live_param_table.h";
    ASSERT_TRUE(row->live);
    // The served bounds are the table's.
    EXPECT_EQ(kv.second, row->lo);
    EXPECT_EQ(hi.at(name), row->hi);
    const std::string where = "`" + std::string(group == "admittance" ? "admittance/" : "") + row->key;
    auto request = [&](double v) {
      LiveTuning<Settings> t(group, base, member);
      return t.request({{name, v}}, {}, 0);
    };
    // Just outside each finite bound: refused by the validation, which names the key.
    const double eps_lo = 1e-9 * std::max(1.0, std::abs(row->lo));
    auto r = request(row->lo - eps_lo);
    EXPECT_FALSE(r.accepted) << r.message;
    EXPECT_NE(r.message.find(where), std::string::npos) << r.message;
    // The lower end: accepted iff closed.
    r = request(row->lo);
    EXPECT_EQ(r.accepted, !row->lo_open) << r.message;
    if (std::isfinite(row->hi)) {
      r = request(row->hi + 1e-9 * std::max(1.0, std::abs(row->hi)));
      EXPECT_FALSE(r.accepted) << r.message;
      EXPECT_NE(r.message.find(where), std::string::npos) << r.message;
      r = request(row->hi);
      EXPECT_EQ(r.accepted, !row->hi_open) << r.message;
    }
    ++checked;
  }
  // Every live row of the table is served.
  int live = 0;
  for (std::size_t i = 0; i < liveParamRowCount(); ++i)
    if (group == liveParamRows()[i].group && liveParamRows()[i].live) live += liveParamRows()[i].count;
  EXPECT_EQ(checked, live);
  EXPECT_EQ(checked, expected_count);
  std::printf("[live_ranges_agree] %s: %d served ranges agree with the YAML validation\n", group.c_str(), checked);
}

TEST(LiveRangesAgree, Admittance) {
  checkAgreement("admittance", aerial_phri::AdmittanceConfig::__getDescriptionMessage__(), AdmittanceParams(),
                 6 * 5 + 4);
}

TEST(LiveRangesAgree, WrenchObserver) {
  WrenchObserverParams p;
  p.tare.automatic = false;  // the hold-time rule (5 time constants) is not a range
  checkAgreement("observer", aerial_phri::WrenchObserverConfig::__getDescriptionMessage__(), p, 12);
}

}  // namespace
}  // namespace aerial_phri
