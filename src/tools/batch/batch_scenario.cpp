// Scenario loading for the batch runner: the launch files' YAML files, read with yaml-cpp.
#include "batch_scenario.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "aerial_phri/common/yaml_param_source.h"
#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/model/controllability.h"
#include "aerial_phri/model/model_error.h"
#include "aerial_phri/model/static_wrench_solver.h"
#include "aerial_phri/model/urdf_loader.h"
#include "aerial_phri/model/wrench_envelope.h"

namespace aerial_phri {
namespace batch {

namespace {

[[noreturn]] void fail(const std::string& msg) { throw std::runtime_error(msg); }

YAML::Node loadYaml(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const std::exception& e) {
    fail(path + ": " + e.what());
  }
}

// A push file's vector (force, torque, point): 3 numbers, absent = 0.
Eigen::Vector3d vec3(const YAML::Node& n, const std::string& where) {
  if (!n) return Eigen::Vector3d::Zero();
  std::vector<double> v;
  try {
    if (n.IsSequence())
      for (const auto& x : n) v.push_back(x.as<double>());
  } catch (const YAML::Exception&) {
    fail(where + " must be 3 numbers");
  }
  if (v.size() != 3) fail(where + " must be 3 numbers");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// One node's YAML file as the node reads it (rosparam load into its namespace), with the
// scenario's overrides for that node (ScenarioOptions::overrides "<node>/<key>") set over it.
struct Leaves {
  std::string file;
  std::string node;
  YamlParamSource src;
  bool has(const std::string& k) const { return src.has(k); }
  // A number or a list of numbers.
  std::vector<double> nums(const std::string& k) const {
    std::vector<double> v;
    try {
      src.get(k, &v);
    } catch (const std::runtime_error&) {
      double x = 0.0;
      try {
        src.get(k, &x);
      } catch (const std::runtime_error&) {
        fail(file + ": `" + k + "` must be a number or a list of numbers");
      }
      v = {x};
    }
    return v;
  }
  double num(const std::string& k, double def) const {
    double v = def;
    src.get(k, &v);
    return v;
  }
  bool flag(const std::string& k, bool def) const {
    bool v = def;
    src.get(k, &v);
    return v;
  }
  std::string str(const std::string& k, const std::string& def) const {
    std::string v = def;
    src.get(k, &v);
    return v;
  }
  Vector6d vec6(const std::string& k, const Vector6d& def) const {
    if (!has(k)) return def;
    const std::vector<double> v = nums(k);
    if (v.size() != 6) fail(file + ": `" + k + "` must be a list of 6 numbers");
    return Eigen::Map<const Vector6d>(v.data());
  }
  Eigen::Vector3d vec3(const std::string& k, const Eigen::Vector3d& def) const {
    if (!has(k)) return def;
    const std::vector<double> v = nums(k);
    if (v.size() != 3) fail(file + ": `" + k + "` must be 3 numbers");
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  // After the node's settings were read: an override nobody read names no setting of this node.
  void checkOverridesRead() const {
    for (const std::string& k : src.unreadOverrides())
      fail("override `" + node + "/" + k + "`: " + file + " has no setting `" + k + "` that the " + node +
           " reads");
  }
};

const char* const kOverrideNodes[] = {"controller", "observer", "admittance", "trajectory", "virtual_environment"};

Leaves leaves(const std::string& path, const std::string& node, const ScenarioOptions& o) {
  Leaves l;
  l.file = path;
  l.node = node;
  l.src.load(path);
  const std::string prefix = node + "/";
  for (const auto& kv : o.overrides)
    if (kv.first.compare(0, prefix.size(), prefix) == 0) l.src.set(kv.first.substr(prefix.size()), kv.second);
  return l;
}

// What a launch file sets with <param> (flight.launch): before its <rosparam load> the file's key
// wins (after_yaml false), after it the <param> does; a scenario override of the key
// (ScenarioOptions::overrides, as a sweep's sampled value) wins over both.
template <class T>
void setLaunchParam(Leaves* l, const ScenarioOptions& o, const std::string& key, const T& value, bool after_yaml) {
  if (o.overrides.count(l->node + "/" + key) || (!after_yaml && l->src.has(key))) return;
  l->src.set(key, value);
}


}  // namespace

sim::Push makePush(double t, double duration, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                   const Eigen::Vector3d& point_B, bool world_frame, const sim::PushLimits& limits,
                   const std::string& what) {
  if (!std::isfinite(t) || t < 0.0 || !std::isfinite(duration) || duration < 0.0)
    fail(what + ": t and duration must be finite and >= 0");
  sim::Push p;
  p.force = force;
  p.torque = torque;
  p.point_B = point_B;
  // The simulator's own check (multirotor_sim onPush): the same per-vehicle limits, the same words.
  const std::string bad = limits.check(p, duration, "push/");
  if (!bad.empty()) fail(what + ": " + bad);
  // rospy.Time.from_sec: secs = int(t), nsecs = int((t - secs) * 1e9) (truncated).
  const int64_t secs = static_cast<int64_t>(t);
  const int64_t nsecs = static_cast<int64_t>((t - static_cast<double>(secs)) * 1e9);
  p.start_ns = secs * 1000000000 + nsecs;
  p.duration_ns = static_cast<int64_t>(std::llround(duration * 1e9));  // multirotor_sim secondsToNs
  p.world_frame = world_frame;
  return p;
}

Eigen::Vector3d hapticHandlePointDefault(const std::string& vehicle) {
  // launch/haptic.launch: <arg name="handle_point" default="$(eval {...}[vehicle])"/>
  if (vehicle == "hexarotor_tilted") return Eigen::Vector3d(0.0, 0.0, -0.10);
  if (vehicle == "crazyflie_x") return Eigen::Vector3d::Zero();
  fail("haptic: no handle point default for `" + vehicle + "` (haptic.launch runs hexarotor_tilted, crazyflie_x)");
}

sim::HandCouplingParams hapticHandDefault(const std::string& vehicle) {
  // launch/haptic.launch: <arg name="hand_stiffness" default="$(eval {...}[vehicle])"/> and the
  // three beside it (a firm grip for the hexarotor, a pivot for the Crazyflie).
  sim::HandCouplingParams h;
  if (vehicle == "hexarotor_tilted") {
    h.stiffness = 300.0;
    h.damping = 20.0;
    h.rotational_stiffness = 5.0;
    h.rotational_damping = 0.5;
  } else if (vehicle == "crazyflie_x") {
    h.stiffness = 20.0;
    h.damping = 0.3;
    h.rotational_stiffness = 0.0;
    h.rotational_damping = 0.0;
  } else {
    fail("haptic: no hand grip default for `" + vehicle + "` (haptic.launch runs hexarotor_tilted, crazyflie_x)");
  }
  return h;
}

Scenario loadScenario(const ScenarioOptions& o) {
  Scenario s;
  s.options = o;
  const std::string cfg = o.pkg_dir + "/config/";
  const std::string urdf = o.pkg_dir + "/urdf/" + o.vehicle + ".urdf";
  try {
    s.vehicle = loadVehicleFromUrdfFile(urdf);
    s.shape = sim::loadCollisionShapeFromUrdfFile(urdf, s.vehicle.base_link);
  } catch (const ModelError& e) {
    fail(urdf + ": " + e.what());
  }
  if (!(o.model_scale >= 0.2 && o.model_scale <= 5.0)) fail("model scale must be in [0.2, 5]");
  s.model = scaledModel(s.vehicle, o.model_scale, o.model_scale);
  if (!(o.duration > 0.0)) fail("duration must be > 0 s");
  // Push limits and contact stroke as multirotor_sim derives them (config/sim.yaml defaults).
  try {
    s.push_limits = sim::pushLimitsForVehicle(s.vehicle, sim::PushLimitRatios(), s.push_limits);
  } catch (const ModelError& e) {
    fail(urdf + ": " + e.what());
  }

  // --- controller: config/<vehicle>_<law>.yaml (the law's gains under <law>/, settings beside) ---
  for (const auto& kv : o.overrides) {
    const std::string node = kv.first.substr(0, kv.first.find('/'));
    bool known = false;
    for (const char* n : kOverrideNodes) known = known || node == n;
    if (!known || kv.first.size() <= node.size() + 1)
      fail("override `" + kv.first + "`: must be <node>/<key> with node controller, observer, admittance, trajectory "
           "or virtual_environment");
    if ((node == "observer" && o.observer == "none") || (node == "admittance" && !o.admittance) ||
        (node == "virtual_environment" && o.haptic_environment.empty()))
      fail("override `" + kv.first + "`: the scenario runs no " + node);
  }
  Leaves c = leaves(cfg + o.vehicle + "_" + o.law + ".yaml", "controller", o);
  for (const std::string& key : c.src.keys()) {
    const std::string prefix = o.law + "/";
    if (key.compare(0, prefix.size(), prefix) == 0) s.gains[key.substr(prefix.size())] = c.nums(key);
  }
  // flight.launch's <param>s from its arguments: the law, the model scale, disturbance_feedback.
  // Set before the YAML is loaded there, so a key of the file (or a --set) wins over them.
  auto launchParam = [&](const std::string& key, auto value) {
    if (!c.src.has(key)) c.src.set(key, value);
  };
  launchParam("law", "\"" + o.law + "\"");
  launchParam("model_mass_scale", o.model_scale);
  launchParam("model_inertia_scale", o.model_scale);
  launchParam("disturbance_feedback", o.disturbance_feedback);
  // The node's reader, the node's keys, defaults and bounds (controller_settings.h).
  s.controller = lockstep::readControllerSettings(c.src);
  c.checkOverridesRead();

  // --- observer: config/<vehicle>_observer.yaml, read by the node's own reader ------------------
  s.use_observer = o.observer != "none";
  if (s.use_observer) {
    if (o.observer != "momentum" && o.observer != "acceleration")
      fail("observer must be momentum, acceleration or none, got `" + o.observer + "`");
    Leaves b = leaves(cfg + o.vehicle + "_observer.yaml", "observer", o);
    // flight.launch's <param>s of the observer node (before its YAML): mode = $(arg observer),
    // the model scale of push_interaction.launch's model_scale (the controller's model).
    setLaunchParam(&b, o, "mode", o.observer, false);
    setLaunchParam(&b, o, "model_mass_scale", o.model_scale, false);
    setLaunchParam(&b, o, "model_inertia_scale", o.model_scale, false);
    try {
      s.observer = lockstep::readObserverSettings(b.src);
    } catch (const std::runtime_error& e) {
      fail(e.what());
    }
    b.checkOverridesRead();
  }

  // --- admittance: config/<vehicle>_admittance.yaml, read by the node's own reader ----------------
  if (o.admittance) {
    Leaves a = leaves(cfg + o.vehicle + "_admittance.yaml", "admittance", o);
    // flight.launch's <param>s of the admittance node (after its YAML): compliant = $(arg
    // compliant), wait_for_tare = $(arg use_observer), require_controller_state true; a run that
    // starts hovering engages after the observer's tare only (engage_after 0: no take-off to wait
    // for; the batch runner's own choice, no launch file has it).
    setLaunchParam(&a, o, "compliant", o.compliant, true);
    setLaunchParam(&a, o, "wait_for_tare", s.use_observer, true);
    setLaunchParam(&a, o, "require_controller_state", true, true);
    if (o.start_hovering) setLaunchParam(&a, o, "engage_after", 0.0, true);
    try {
      s.admittance = lockstep::readAdmittanceSettings(a.src);
    } catch (const std::runtime_error& e) {
      fail(e.what());
    }
    s.admittance.params.shape_roll_pitch = analyzeControllability(s.vehicle).fully_actuated;  // the node's URDF rule
    a.checkOverridesRead();
  }

  // --- trajectory: the <param>s flight.launch gives the player (urdf, envelope_share; the timeline
  // below), read by the node's own reader (lockstep/trajectory_settings.h) -------------------------
  {
    YamlParamSource t;
    t.set("urdf", urdf);
    t.set("envelope_share", o.envelope_share);
    for (const auto& kv : o.overrides)  // "trajectory/<key>", over the launch's <param>s
      if (kv.first.compare(0, 11, "trajectory/") == 0) t.set(kv.first.substr(11), kv.second);
    try {
      s.trajectory = lockstep::readTrajectorySettings(t);
    } catch (const std::runtime_error& e) {  // the keys are the launch's <param>s: no file to name
      std::string what = e.what();
      const std::string no_file = t.where() + ": ";
      if (what.compare(0, no_file.size(), no_file) == 0) what = what.substr(no_file.size());
      fail("trajectory: " + what);
    }
    for (const std::string& k : t.unreadOverrides())
      fail("override `trajectory/" + k + "`: the trajectory player has no setting `" + k + "`");
  }

  // --- timeline and start -------------------------------------------------------------------------
  if (o.start_hovering) {
    s.initial_position_W = Eigen::Vector3d(0.0, 0.0, o.hover_height);
    const StaticWrenchSolution h = solveHover(s.vehicle, s.world.gravity);
    if (!h.feasible()) fail(urdf + ": hover is not feasible: " + h.reason);
    s.initial_rotor_speeds = h.omega;
    s.timeline.name = "hold";
    s.timeline.end_time = o.duration;
    s.timeline.start_from_odometry = false;
    s.timeline.start_position_W = s.initial_position_W;
  } else {
    s.trajectory.timeline = o.timeline_file.empty() ? cfg + "timeline_push_interaction.yaml" : o.timeline_file;
    try {
      s.timeline = loadTimelineFile(s.trajectory.timeline);
    } catch (const TimelineError& e) {
      fail(s.trajectory.timeline + ": " + e.what());
    }
  }
  const std::string err = s.timeline.validate();
  if (!err.empty()) fail("timeline: " + err);
  // The player fits the timeline to the envelope of the vehicle flight.launch gives it (~urdf: the
  // URDF, unscaled), with the same function as the node (lockstep::fitTimelineToEnvelope).
  lockstep::ParticipantEvents fit_events;  // the node logs them; a batch run does not
  try {
    s.timeline = lockstep::fitTimelineToEnvelope(s.timeline, o.envelope_fit ? &s.vehicle : nullptr,
                                                 s.trajectory.envelope, &fit_events);
  } catch (const TimelineError& e) {
    fail(std::string("timeline: ") + e.what());
  }

  // --- virtual environment: haptic.launch's <rosparam load environment_file> + handle_point ------
  s.use_virtual_environment = !o.haptic_environment.empty();
  if (s.use_virtual_environment) {
    const std::string file = cfg + o.vehicle + "_haptic_" + o.haptic_environment + ".yaml";
    YamlParamSource v;
    v.load(file);
    const Eigen::Vector3d hp = o.handle_point_B.allFinite() ? o.handle_point_B : hapticHandlePointDefault(o.vehicle);
    std::ostringstream list;  // as <rosparam>handle_point: [x, y, z]</rosparam>, every digit kept
    list.precision(17);
    list << "[" << hp.x() << ", " << hp.y() << ", " << hp.z() << "]";
    v.set("handle_point", list.str());
    for (const auto& kv : o.overrides)  // "virtual_environment/<key>" over the file
      if (kv.first.compare(0, 20, "virtual_environment/") == 0) v.set(kv.first.substr(20), kv.second);
    s.virtual_environment = lockstep::readVirtualEnvironmentSettings(v);  // names the file and key
    for (const std::string& k : v.unreadOverrides())
      if (k != "handle_point") fail("override `virtual_environment/" + k + "`: " + file + " has no setting `" + k + "`");

    // The simulator's hand coupling: haptic.launch's sim_vehicle_params hand: {...} (its grip
    // arguments and handle_point; max_force, max_torque, timeout, max_pending multirotor_sim's).
    sim::HandCouplingParams& h = s.hand;
    const sim::HandCouplingParams d = hapticHandDefault(o.vehicle);
    auto pick = [](double v, double fallback) { return std::isnan(v) ? fallback : v; };
    h.stiffness = pick(o.hand_stiffness, d.stiffness);
    h.damping = pick(o.hand_damping, d.damping);
    h.rotational_stiffness = pick(o.hand_rotational_stiffness, d.rotational_stiffness);
    h.rotational_damping = pick(o.hand_rotational_damping, d.rotational_damping);
    h.handle_point_B = hp;
    const std::string he = h.validate();
    if (!he.empty()) fail("hand coupling (--hand-*, haptic.launch hand_*): " + he);
    s.use_hand = o.hand == "scripted";
    if (s.use_hand) s.hand_script = loadHandScript(file, hp);  // haptic_hand.py loads the same file
  }
  if (!o.hand.empty() && o.hand != "none" && o.hand != "scripted")
    fail("hand must be scripted or none, got `" + o.hand + "`");
  if (o.hand == "scripted" && !s.use_virtual_environment)
    fail("hand scripted needs a haptic environment (--haptic-environment: its file holds the hand_script)");

  // --- pushes: config/pushes_*.yaml (push_script.py ~pushes) ------------------------------------
  if (o.pushes_file != "none") {
    const std::string path = o.pushes_file.empty() ? cfg + "pushes_interaction.yaml" : o.pushes_file;
    const YAML::Node root = loadYaml(path);
    const YAML::Node list = root["pushes"];
    if (list && !list.IsSequence()) fail(path + ": `pushes` must be a list");
    std::vector<std::pair<double, sim::Push>> sorted;
    for (size_t i = 0; list && i < list.size(); ++i) {
      const YAML::Node e = list[i];
      const std::string where = path + ": pushes[" + std::to_string(i) + "]";
      if (!e["t"]) fail(where + " needs a time t (s)");
      const double t = e["t"].as<double>();
      const double d = e["duration"] ? e["duration"].as<double>() : 0.0;
      const std::string frame = e["frame"] ? e["frame"].as<std::string>() : "world";
      if (frame != "world" && frame != "base_link") fail(where + ".frame must be world or base_link");
      sorted.emplace_back(t, makePush(t, d, vec3(e["force"], where + ".force"), vec3(e["torque"], where + ".torque"),
                                      vec3(e["point"], where + ".point"), frame == "world", s.push_limits, where));
    }
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });  // push_script sorts by t
    for (const auto& p : sorted) s.pushes.push_back(p.second);
  }
  return s;
}

}  // namespace batch
}  // namespace aerial_phri
