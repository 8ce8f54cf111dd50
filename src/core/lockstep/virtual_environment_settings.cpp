// The virtual environment server's settings reader (virtual_environment_settings.h): the same
// rules the node applied to its XmlRpc dictionary, over the YAML tree any ParamSource gives.
#include "aerial_phri/lockstep/virtual_environment_settings.h"

#include <set>
#include <stdexcept>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/lockstep/trajectory_settings.h"  // failSetting

namespace aerial_phri {
namespace lockstep {

namespace {

// Names `key` (relative to src) in the host's words (failSetting).
struct Reader {
  const ParamSource& src;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const { failSetting(src, key, what); }

  double number(const YAML::Node& v, const std::string& key) const {
    // rosparam: an int or a double (true, false or text is not a number).
    if (v.IsScalar()) {
      try {
        return v.as<double>();
      } catch (const YAML::Exception&) {
      }
    }
    fail(key, "must be a number");
  }

  Eigen::Vector3d vector3(const YAML::Node& v, const std::string& key) const {
    if (!v.IsSequence() || v.size() != 3) fail(key, "must be a list of 3 numbers");
    return Eigen::Vector3d(number(v[0], key + "[0]"), number(v[1], key + "[1]"), number(v[2], key + "[2]"));
  }

  // A dictionary whose keys must all be in `allowed` (a typo must not silently do nothing).
  void checkKeys(const YAML::Node& v, const std::string& key, const std::set<std::string>& allowed) const {
    if (!v.IsMap()) fail(key, "must be a dictionary");
    for (const auto& kv : v) {
      const std::string k = kv.first.as<std::string>();
      if (allowed.count(k)) continue;
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(key + "/" + k, "is not a known key (known: " + list + ")");
    }
  }

  void getNumber(const YAML::Node& v, const char* name, const std::string& key, double* out) const {
    if (v[name]) *out = number(v[name], key + "/" + name);
  }
};

}  // namespace

VirtualEnvironmentParams readVirtualEnvironmentParams(const ParamSource& src, const std::string& root) {
  const Reader r{src};
  VirtualEnvironmentParams p;
  YAML::Node v;
  if (!src.getTree(root, &v)) r.fail(root, "is required (walls, spring, viscous, max_force, max_torque)");
  r.checkKeys(v, root, {"walls", "spring", "viscous", "max_force", "max_torque"});
  if (v["walls"]) {
    const YAML::Node ws = v["walls"];
    if (!ws.IsSequence()) r.fail(root + "/walls", "must be a list of {point, normal, stiffness, damping}");
    for (size_t i = 0; i < ws.size(); ++i) {
      const std::string w = root + "/walls[" + std::to_string(i) + "]";
      r.checkKeys(ws[i], w, {"point", "normal", "stiffness", "damping"});
      VirtualWallParams wall;
      if (!ws[i]["point"] || !ws[i]["normal"]) r.fail(w, "needs `point` and `normal`");
      wall.point_W = r.vector3(ws[i]["point"], w + "/point");
      wall.normal_W = r.vector3(ws[i]["normal"], w + "/normal");
      r.getNumber(ws[i], "stiffness", w, &wall.stiffness);
      r.getNumber(ws[i], "damping", w, &wall.damping);
      p.walls.push_back(wall);
    }
  }
  if (v["spring"]) {
    const YAML::Node s = v["spring"];
    const std::string w = root + "/spring";
    r.checkKeys(s, w, {"anchor_position", "anchor_rpy", "stiffness", "damping", "rotational_stiffness",
                       "rotational_damping"});
    p.spring_enabled = true;
    if (!s["anchor_position"]) r.fail(w, "needs `anchor_position`");
    p.spring.anchor_position_W = r.vector3(s["anchor_position"], w + "/anchor_position");
    if (s["anchor_rpy"]) {
      const Eigen::Vector3d rpy = r.vector3(s["anchor_rpy"], w + "/anchor_rpy");
      p.spring.anchor_orientation_W = Eigen::Quaterniond(rotationFromRollPitchYaw(rpy(0), rpy(1), rpy(2)));
    }
    r.getNumber(s, "stiffness", w, &p.spring.stiffness);
    r.getNumber(s, "damping", w, &p.spring.damping);
    r.getNumber(s, "rotational_stiffness", w, &p.spring.rotational_stiffness);
    r.getNumber(s, "rotational_damping", w, &p.spring.rotational_damping);
  }
  if (v["viscous"]) {
    r.checkKeys(v["viscous"], root + "/viscous", {"damping", "rotational_damping"});
    r.getNumber(v["viscous"], "damping", root + "/viscous", &p.viscous_damping);
    r.getNumber(v["viscous"], "rotational_damping", root + "/viscous", &p.viscous_rotational_damping);
  }
  r.getNumber(v, "max_force", root, &p.max_force);
  r.getNumber(v, "max_torque", root, &p.max_torque);
  const std::string e = p.validate();  // "`virtual_environment/x` must ..." (relative to the node)
  if (!e.empty()) {
    const size_t end = e.find('`', 1);
    std::string key = e.substr(1, end - 1);
    const std::string prefix = "virtual_environment/";
    if (root != "virtual_environment" && key.compare(0, prefix.size(), prefix) == 0)
      key = root + "/" + key.substr(prefix.size());
    r.fail(key, e.substr(end + 2));
  }
  return p;
}

VirtualEnvironmentSettings readVirtualEnvironmentSettings(const ParamSource& src) {
  VirtualEnvironmentSettings s;
  std::vector<double> hp;
  if (src.get("handle_point", &hp)) {
    if (hp.size() != 3) failSetting(src, "handle_point", "must be a list of 3 numbers (m, body frame)");
    s.handle_point_B = Eigen::Vector3d(hp[0], hp[1], hp[2]);
    if (!s.handle_point_B.allFinite() || s.handle_point_B.norm() > 2.0)
      failSetting(src, "handle_point", "must be finite, within 2 m of the CoM");
  }
  src.get("world_frame", &s.world_frame);
  src.get("warn_throttle_period", &s.warn_throttle_period);
  if (!(s.warn_throttle_period > 0.0 && s.warn_throttle_period <= 60.0))
    failSetting(src, "warn_throttle_period", "must be in (0, 60] s");
  s.environment = readVirtualEnvironmentParams(src, "virtual_environment");
  return s;
}

}  // namespace lockstep
}  // namespace aerial_phri
