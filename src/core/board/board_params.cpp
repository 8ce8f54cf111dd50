// PX4-named parameters of the board controller, see board_params.h.
#include "aerial_phri/board/board_params.h"

#include <cmath>
#include <cstdio>

#include <yaml-cpp/yaml.h>

namespace aerial_phri {
namespace board {

namespace {
using P = BoardParams;
P::Entry vec(const char* name, Eigen::Vector3d P::*v, int axis, double lo, double hi, bool open, const char* unit) {
  return P::Entry{name, nullptr, v, axis, lo, hi, open, unit};
}
P::Entry sca(const char* name, double P::*s, double lo, double hi, bool open, const char* unit) {
  return P::Entry{name, s, nullptr, -1, lo, hi, open, unit};
}
}  // namespace

const std::vector<BoardParams::Entry>& BoardParams::entries() {
  static const std::vector<Entry> e = {
      vec("MC_ROLL_P", &P::attitude_p, 0, 0.0, 100.0, true, "1/s"),
      vec("MC_PITCH_P", &P::attitude_p, 1, 0.0, 100.0, true, "1/s"),
      vec("MC_YAW_P", &P::attitude_p, 2, 0.0, 100.0, true, "1/s"),
      sca("MC_YAW_WEIGHT", &P::yaw_weight, 0.0, 1.0, false, ""),
      sca("MC_REF_W_N", &P::ref_w_n, 0.0, 200.0, false, "rad/s"),
      sca("MC_REF_FF", &P::ref_ff, 0.0, 1.0, false, ""),
      sca("MC_REF_FF_MAX", &P::ref_ff_max, 0.0, 100.0, false, "rad/s"),
      sca("BOARD_SP_RATE_FF", &P::setpoint_rate_ff, 0.0, 1.0, false, ""),
      vec("MC_ROLLRATE_MAX", &P::rate_max, 0, 0.0, 100.0, true, "rad/s"),
      vec("MC_PITCHRATE_MAX", &P::rate_max, 1, 0.0, 100.0, true, "rad/s"),
      vec("MC_YAWRATE_MAX", &P::rate_max, 2, 0.0, 100.0, true, "rad/s"),
      vec("MC_ROLLRATE_P", &P::rate_p, 0, 0.0, 10000.0, false, "1/s"),
      vec("MC_PITCHRATE_P", &P::rate_p, 1, 0.0, 10000.0, false, "1/s"),
      vec("MC_YAWRATE_P", &P::rate_p, 2, 0.0, 10000.0, false, "1/s"),
      vec("MC_ROLLRATE_I", &P::rate_i, 0, 0.0, 100000.0, false, "1/s^2"),
      vec("MC_PITCHRATE_I", &P::rate_i, 1, 0.0, 100000.0, false, "1/s^2"),
      vec("MC_YAWRATE_I", &P::rate_i, 2, 0.0, 100000.0, false, "1/s^2"),
      vec("MC_ROLLRATE_D", &P::rate_d, 0, 0.0, 100.0, false, ""),
      vec("MC_PITCHRATE_D", &P::rate_d, 1, 0.0, 100.0, false, ""),
      vec("MC_YAWRATE_D", &P::rate_d, 2, 0.0, 100.0, false, ""),
      vec("MC_ROLLRATE_FF", &P::rate_ff, 0, 0.0, 10000.0, false, "1/s"),
      vec("MC_PITCHRATE_FF", &P::rate_ff, 1, 0.0, 10000.0, false, "1/s"),
      vec("MC_YAWRATE_FF", &P::rate_ff, 2, 0.0, 10000.0, false, "1/s"),
      vec("MC_ROLLRATE_K", &P::rate_k, 0, 0.0, 100.0, true, ""),
      vec("MC_PITCHRATE_K", &P::rate_k, 1, 0.0, 100.0, true, ""),
      vec("MC_YAWRATE_K", &P::rate_k, 2, 0.0, 100.0, true, ""),
      vec("MC_RR_INT_LIM", &P::rate_int_lim, 0, 0.0, 10000.0, false, "rad/s^2"),
      vec("MC_PR_INT_LIM", &P::rate_int_lim, 1, 0.0, 10000.0, false, "rad/s^2"),
      vec("MC_YR_INT_LIM", &P::rate_int_lim, 2, 0.0, 10000.0, false, "rad/s^2"),
      sca("IMU_DGYRO_CUTOFF", &P::d_cutoff_hz, 0.0, 10000.0, true, "Hz"),
  };
  return e;
}

namespace {
const BoardParams::Entry* find(const std::string& name) {
  for (const auto& e : BoardParams::entries())
    if (name == e.name) return &e;
  return nullptr;
}
double& ref(BoardParams& p, const BoardParams::Entry& e) {
  return e.scalar ? p.*(e.scalar) : (p.*(e.vector))(e.axis);
}
bool inRange(const BoardParams::Entry& e, double v) {
  return std::isfinite(v) && (e.min_open ? v > e.min : v >= e.min) && v <= e.max;
}
std::string rangeText(const BoardParams::Entry& e) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%s%g, %g]%s%s", e.min_open ? "(" : "[", e.min, e.max, *e.unit ? " " : "", e.unit);
  return buf;
}
}  // namespace

bool BoardParams::set(const std::string& name, double value, std::string* why) {
  const Entry* e = find(name);
  if (!e) {
    if (why) *why = name + " is not a board parameter (see board_params.h)";
    return false;
  }
  if (!inRange(*e, value)) {
    char buf[48];
    std::snprintf(buf, sizeof(buf), "%g", value);
    if (why) *why = name + " = " + buf + " must be in " + rangeText(*e);
    return false;
  }
  ref(*this, *e) = value;
  return true;
}

double BoardParams::get(const std::string& name) const {
  const Entry* e = find(name);
  if (!e) return NAN;
  return ref(const_cast<BoardParams&>(*this), *e);
}

std::string BoardParams::validate(const std::string& prefix) const {
  for (const auto& e : entries()) {
    const double v = get(e.name);
    if (!inRange(e, v)) {
      char buf[48];
      std::snprintf(buf, sizeof(buf), "%g", v);
      return prefix + e.name + " = " + buf + " must be in " + rangeText(e);
    }
  }
  return "";
}

std::string loadBoardParams(const std::string& path, BoardParams* params) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    return path + ": " + e.what();
  }
  const YAML::Node b = root["board"];
  if (!b || !b.IsMap()) return path + ": no `board:` map";
  BoardParams p = *params;
  for (const auto& kv : b) {
    const std::string key = kv.first.as<std::string>();
    double v = NAN;
    try {
      v = kv.second.as<double>();
    } catch (const std::exception&) {
      return path + ": board/" + key + " is not a number";
    }
    std::string why;
    if (!p.set(key, v, &why)) return path + ": board/" + why;
  }
  *params = p;
  return "";
}

}  // namespace board
}  // namespace aerial_phri
