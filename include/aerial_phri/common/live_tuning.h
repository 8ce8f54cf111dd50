#pragma once
/**
 * @file live_tuning.h
 * @brief Live parameter changes (dynamic_reconfigure, docs/live_tuning.md) for a settings struct
 *        with validate(): validate -> queue until a period boundary, or refuse and keep the old
 *        values with a message naming the parameter and the number. No ROS: the node converts the
 *        dynamic_reconfigure message into the name -> value maps used here.
 *
 * Names are the dynamic_reconfigure names of live_param_table.h (K_x, momentum_gain_fz, ...) of
 * one table group, plus the booleans the owner declares (e.g. the admittance's `compliant`).
 *
 * Determinism (lockstep): a request never changes the settings in use. It is validated against
 * latest() (the settings once every queued change applied) and queued with its apply time; the
 * owner calls takeDue(t_k) when it computes its answer to the state stamped t_k, which applies,
 * in order, every queued change with apply_at <= t_k (apply_at 0: the next answer). A change
 * requested while the simulator waits for the requester (a lockstep participant) with
 * apply_at = T > t_k therefore applies at the first state stamped >= T in every run.
 */
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "aerial_phri/common/live_param_table.h"

namespace aerial_phri {

template <class Settings>
class LiveTuning {
 public:
  /// The member behind table key `key`, index `index` (nullptr: not tunable here).
  using NumberField = std::function<double*(Settings&, const std::string& key, int index)>;
  /// The boolean member called `name` (nullptr: none).
  using FlagField = std::function<bool*(Settings&, const std::string& name)>;

  struct Result {
    bool accepted = false;
    /// Accepted: "K_x 30 -> 20 from t = 12 s"; refused: "K_x = -5 refused: `admittance/stiffness[0]`
    /// must be >= 0, got -5; keeping K_x = 30".
    std::string message;
  };

  /// groups: the table groups whose live rows are served (e.g. {"super_twisting", "reference_limits"}).
  LiveTuning(std::vector<std::string> groups, const Settings& current, NumberField number, FlagField flag = nullptr)
      : groups_(std::move(groups)), current_(current), latest_(current), number_(std::move(number)),
        flag_(std::move(flag)) {}
  LiveTuning(const std::string& group, const Settings& current, NumberField number, FlagField flag = nullptr)
      : LiveTuning(std::vector<std::string>{group}, current, std::move(number), std::move(flag)) {}

  /**
   * One request: numbers and flags by name; apply_at_ns: sim time (ns) of the first state the
   * change applies to, 0 = the next one. Unknown names, non-tunable ones and values validate()
   * refuses leave everything unchanged (Result::accepted false, message naming them).
   */
  Result request(const std::map<std::string, double>& numbers, const std::map<std::string, bool>& flags,
                 int64_t apply_at_ns) {
    Result r;
    Settings next = latest_;
    std::ostringstream changed, refused_names;
    for (const auto& kv : numbers) {
      int index = 0;
      const LiveParamRow* row = find(kv.first, &index);
      double* field = (row && row->live) ? number_(next, row->key, index) : nullptr;
      if (!field) {
        r.message = "`" + kv.first + "` is not a live parameter of " + groups_.front();
        return r;
      }
      if (*field != kv.second) changed << (changed.tellp() > 0 ? ", " : "") << kv.first << " " << *field << " -> " << kv.second;
      refused_names << (refused_names.tellp() > 0 ? ", " : "") << kv.first << " = " << kv.second;
      *field = kv.second;
    }
    for (const auto& kv : flags) {
      bool* field = flag_ ? flag_(next, kv.first) : nullptr;
      if (!field) {
        r.message = "`" + kv.first + "` is not a live parameter of " + groups_.front();
        return r;
      }
      if (*field != kv.second)
        changed << (changed.tellp() > 0 ? ", " : "") << kv.first << " " << (*field ? "true" : "false") << " -> "
                << (kv.second ? "true" : "false");
      *field = kv.second;
    }
    const std::string error = next.validate();
    if (!error.empty()) {
      std::ostringstream os;
      os << refused_names.str() << " refused: " << error << "; keeping";
      for (const auto& kv : numbers) os << " " << kv.first << " = " << value(kv.first);
      r.message = os.str();
      return r;
    }
    r.accepted = true;
    std::ostringstream os;
    os << (changed.tellp() > 0 ? changed.str() : std::string("no change"));
    if (apply_at_ns > 0) os << " from t = " << apply_at_ns * 1e-9 << " s";
    else os << " from the next period";
    r.message = os.str();
    latest_ = next;
    queue_.push_back({apply_at_ns, next, r.message});
    return r;
  }

  /// Applies every queued change due at the state stamped t_ns (apply_at <= t_ns) to current();
  /// returns true if one did, with what it changed in *note (for the log).
  bool takeDue(int64_t t_ns, std::string* note = nullptr) {
    bool any = false;
    while (!queue_.empty() && queue_.front().apply_at_ns <= t_ns) {
      current_ = queue_.front().settings;
      if (note) *note = queue_.front().note;
      queue_.pop_front();
      any = true;
    }
    return any;
  }

  /// The settings in use (changed only by takeDue).
  const Settings& current() const { return current_; }
  /// The settings once every queued change applied (what a dynamic_reconfigure client is shown).
  const Settings& latest() const { return latest_; }
  bool pending() const { return !queue_.empty(); }
  /// The value of `name` in latest(); NaN for an unknown name.
  double value(const std::string& name) const {
    int index = 0;
    const LiveParamRow* row = find(name, &index);
    Settings copy = latest_;
    double* field = row ? number_(copy, row->key, index) : nullptr;
    return field ? *field : std::nan("");
  }
  bool flag(const std::string& name) const {
    Settings copy = latest_;
    bool* field = flag_ ? flag_(copy, name) : nullptr;
    return field ? *field : false;
  }
  const std::vector<std::string>& groups() const { return groups_; }

 private:
  const LiveParamRow* find(const std::string& name, int* index) const {
    for (const std::string& g : groups_)
      if (const LiveParamRow* row = findLiveParamRowByName(g, name, index)) return row;
    return nullptr;
  }
  struct Change {
    int64_t apply_at_ns;
    Settings settings;
    std::string note;
  };
  std::vector<std::string> groups_;
  Settings current_, latest_;
  NumberField number_;
  FlagField flag_;
  std::deque<Change> queue_;
};

}  // namespace aerial_phri
