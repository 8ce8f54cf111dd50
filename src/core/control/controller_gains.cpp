#include "aerial_phri/control/controller_gains.h"

#include "aerial_phri/common/live_param_table.h"

#include <cmath>
#include <functional>
#include <sstream>
#include <vector>

namespace aerial_phri {
namespace {

// One gain key: where it lives, how many values, and its allowed range. lo_strict: value must be
// > lo (else >= lo). validate() and fromMap() are generated from the same table, so the YAML
// keys, the messages and the checks cannot drift apart.
struct Key {
  const char* name;
  double* data;
  int size;
  double lo;
  bool lo_strict;
  double hi;
};

// The range of <law>/<name> from the shared table (include/aerial_phri/common/live_param_table.h,
// also read by the dynamic_reconfigure .cfg files). A key missing there refuses every value.
Key withRange(const char* law, const char* name, double* data, int size) {
  const LiveParamRow* row = findLiveParamRow(law, name, 0);
  if (!row) return Key{name, data, size, INFINITY, true, -INFINITY};
  return Key{name, data, size, row->lo, row->lo_open, row->hi};
}
Key vec(const char* law, const char* name, Eigen::Vector3d& v) { return withRange(law, name, v.data(), 3); }
Key scalar(const char* law, const char* name, double& v) { return withRange(law, name, &v, 1); }

std::string checkKeys(const char* law, const std::vector<Key>& keys) {
  for (const Key& k : keys) {
    for (int i = 0; i < k.size; ++i) {
      const double v = k.data[i];
      std::ostringstream path;
      path << "`" << law << "/" << k.name;
      if (k.size > 1) path << "[" << i << "]";
      path << "`";
      std::ostringstream os;
      if (!std::isfinite(v)) {
        os << path.str() << " must be finite, got " << v;
        return os.str();
      }
      if (k.lo_strict ? !(v > k.lo) : !(v >= k.lo)) {
        os << path.str() << " must be " << (k.lo_strict ? "> " : ">= ") << k.lo << ", got " << v;
        return os.str();
      }
      if (v > k.hi) {
        os << path.str() << " must be <= " << k.hi << ", got " << v;
        return os.str();
      }
    }
  }
  return "";
}

std::string readKeys(const char* law, const std::vector<Key>& keys, const GainMap& values) {
  for (const auto& kv : values) {
    const Key* match = nullptr;
    for (const Key& k : keys) {
      if (kv.first == k.name) match = &k;
    }
    if (!match) return std::string("unknown gain `") + law + "/" + kv.first + "`";
    if (static_cast<int>(kv.second.size()) != match->size) {
      std::ostringstream os;
      os << "`" << law << "/" << kv.first << "` needs " << match->size << " value"
         << (match->size > 1 ? "s" : "") << ", got " << kv.second.size();
      return os.str();
    }
    for (int i = 0; i < match->size; ++i) match->data[i] = kv.second[i];
  }
  return checkKeys(law, keys);
}

std::vector<Key> keysOf(CascadedPidGains& g) {
  return {vec(g.kLaw, "position/kp", g.position_kp),
          vec(g.kLaw, "position/v_max", g.velocity_max),
          vec(g.kLaw, "velocity/kp", g.velocity_kp),
          vec(g.kLaw, "velocity/ki", g.velocity_ki),
          vec(g.kLaw, "velocity/kd", g.velocity_kd),
          scalar(g.kLaw, "velocity/d_cutoff", g.velocity_d_cutoff),
          vec(g.kLaw, "velocity/i_limit", g.velocity_i_limit),
          scalar(g.kLaw, "velocity/max_tilt", g.max_tilt),
          vec(g.kLaw, "attitude/kp", g.attitude_kp),
          vec(g.kLaw, "attitude/rate_max", g.rate_max),
          vec(g.kLaw, "rate/kp", g.rate_kp),
          vec(g.kLaw, "rate/ki", g.rate_ki),
          vec(g.kLaw, "rate/kd", g.rate_kd),
          scalar(g.kLaw, "rate/d_cutoff", g.rate_d_cutoff),
          vec(g.kLaw, "rate/i_limit", g.rate_i_limit)};
}

std::vector<Key> keysOf(GeometricGains& g) {
  return {vec(g.kLaw, "position/kp", g.position_kp),
          vec(g.kLaw, "position/kd", g.position_kd),
          vec(g.kLaw, "position/ki", g.position_ki),
          vec(g.kLaw, "position/i_limit", g.position_i_limit),
          vec(g.kLaw, "position/i_band", g.position_i_band),
          vec(g.kLaw, "position/i_v_band", g.position_i_v_band),
          scalar(g.kLaw, "position/max_tilt", g.max_tilt),
          vec(g.kLaw, "attitude/kp", g.attitude_kp),
          vec(g.kLaw, "attitude/kd", g.attitude_kd)};
}

std::vector<Key> keysOf(FeedbackLinearizationGains& g) {
  return {vec(g.kLaw, "position/kp", g.position_kp),
          vec(g.kLaw, "position/kd", g.position_kd),
          vec(g.kLaw, "position/ki", g.position_ki),
          vec(g.kLaw, "position/i_limit", g.position_i_limit),
          vec(g.kLaw, "position/v_max", g.position_v_max),
          vec(g.kLaw, "position/a_max", g.position_a_max),
          vec(g.kLaw, "attitude/kp", g.attitude_kp),
          vec(g.kLaw, "attitude/kd", g.attitude_kd),
          vec(g.kLaw, "attitude/ki", g.attitude_ki),
          vec(g.kLaw, "attitude/i_limit", g.attitude_i_limit),
          vec(g.kLaw, "attitude/i_band", g.attitude_i_band),
          vec(g.kLaw, "attitude/alpha_max", g.attitude_alpha_max),
          vec(g.kLaw, "attitude/alpha_max_hold", g.attitude_alpha_max_hold)};
}

std::vector<Key> keysOf(SuperTwistingGains& g) {
  return {vec(g.kLaw, "position/lambda", g.position_lambda),
          vec(g.kLaw, "position/kp", g.position_kp),
          vec(g.kLaw, "position/k1_init", g.position_k1_init),
          vec(g.kLaw, "position/k1_min", g.position_k1_min),
          vec(g.kLaw, "position/k1_max", g.position_k1_max),
          vec(g.kLaw, "position/omega", g.position_omega),
          vec(g.kLaw, "position/gamma", g.position_gamma),
          vec(g.kLaw, "position/epsilon", g.position_epsilon),
          vec(g.kLaw, "position/mu", g.position_mu),
          vec(g.kLaw, "position/v_max", g.position_v_max),
          vec(g.kLaw, "position/a_max", g.position_a_max),
          vec(g.kLaw, "attitude/lambda", g.attitude_lambda),
          vec(g.kLaw, "attitude/kp", g.attitude_kp),
          vec(g.kLaw, "attitude/k1_init", g.attitude_k1_init),
          vec(g.kLaw, "attitude/k1_min", g.attitude_k1_min),
          vec(g.kLaw, "attitude/k1_max", g.attitude_k1_max),
          vec(g.kLaw, "attitude/omega", g.attitude_omega),
          vec(g.kLaw, "attitude/gamma", g.attitude_gamma),
          vec(g.kLaw, "attitude/epsilon", g.attitude_epsilon),
          vec(g.kLaw, "attitude/mu", g.attitude_mu),
          vec(g.kLaw, "attitude/alpha_max", g.attitude_alpha_max),
          vec(g.kLaw, "attitude/alpha_max_hold", g.attitude_alpha_max_hold)};
}

GainMap mapOf(const std::vector<Key>& keys) {
  GainMap out;
  for (const Key& k : keys) out[k.name] = std::vector<double>(k.data, k.data + k.size);
  return out;
}

// Ordering constraints k1_min <= k1_init <= k1_max, per axis.
std::string checkK1Order(const char* group, const Eigen::Vector3d& k_min,
                         const Eigen::Vector3d& k_init, const Eigen::Vector3d& k_max) {
  for (int i = 0; i < 3; ++i) {
    if (!(k_min(i) <= k_init(i) && k_init(i) <= k_max(i))) {
      std::ostringstream os;
      os << "`super_twisting/" << group << "/k1_init[" << i << "]` must lie in [k1_min, k1_max] = ["
         << k_min(i) << ", " << k_max(i) << "], got " << k_init(i);
      return os.str();
    }
  }
  return "";
}

}  // namespace

GainMap CascadedPidGains::toMap() const {
  CascadedPidGains copy = *this;
  return mapOf(keysOf(copy));
}
std::string CascadedPidGains::validate() const {
  CascadedPidGains copy = *this;
  return checkKeys(kLaw, keysOf(copy));
}
std::string CascadedPidGains::fromMap(const GainMap& values) {
  return readKeys(kLaw, keysOf(*this), values);
}

GainMap GeometricGains::toMap() const {
  GeometricGains copy = *this;
  return mapOf(keysOf(copy));
}
std::string GeometricGains::validate() const {
  GeometricGains copy = *this;
  return checkKeys(kLaw, keysOf(copy));
}
std::string GeometricGains::fromMap(const GainMap& values) {
  return readKeys(kLaw, keysOf(*this), values);
}

FeedbackLinearizationGains FeedbackLinearizationGains::table52() {
  // Seed 000 Table 5.2: K_p1 derivative, K_p2 proportional, K_p3 integral position gains;
  // K_R1, K_R2, K_R3 the same for the orientation error.
  FeedbackLinearizationGains g;
  g.position_kd = Eigen::Vector3d(8, 8, 5);
  g.position_kp = Eigen::Vector3d(10, 10, 10);
  g.position_ki = Eigen::Vector3d(1, 1, 2);
  g.attitude_kd = Eigen::Vector3d(14, 16, 12);
  g.attitude_kp = Eigen::Vector3d(30, 37, 20);
  g.attitude_ki = Eigen::Vector3d(4, 8, 5);
  return g;
}
GainMap FeedbackLinearizationGains::toMap() const {
  FeedbackLinearizationGains copy = *this;
  return mapOf(keysOf(copy));
}
std::string FeedbackLinearizationGains::validate() const {
  FeedbackLinearizationGains copy = *this;
  return checkKeys(kLaw, keysOf(copy));
}
std::string FeedbackLinearizationGains::fromMap(const GainMap& values) {
  return readKeys(kLaw, keysOf(*this), values);
}

GainMap SuperTwistingGains::toMap() const {
  SuperTwistingGains copy = *this;
  return mapOf(keysOf(copy));
}
std::string SuperTwistingGains::validate() const {
  SuperTwistingGains copy = *this;
  std::string e = checkKeys(kLaw, keysOf(copy));
  if (e.empty()) e = checkK1Order("position", position_k1_min, position_k1_init, position_k1_max);
  if (e.empty()) e = checkK1Order("attitude", attitude_k1_min, attitude_k1_init, attitude_k1_max);
  return e;
}
std::string SuperTwistingGains::fromMap(const GainMap& values) {
  std::string e = readKeys(kLaw, keysOf(*this), values);
  return e.empty() ? validate() : e;
}

}  // namespace aerial_phri
