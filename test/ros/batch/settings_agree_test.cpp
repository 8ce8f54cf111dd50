// The nodes and the batch runner read the same settings (settings_agree.test): per participant,
// the struct a node builds from the parameters a launch file set (RosParamSource) against the one
// the batch runner's loadScenario builds for the same scenario (YamlParamSource over the same YAML
// files, the launch defaults as ScenarioOptions holds them), field by field.
//
// Adding a participant's settings is one line: a TEST with expectAgree(<node's namespace>, <its
// reader>, <the batch scenario's struct>, AGREE_FIELDS(s.<field>, s.<field>, ...)); fields of any
// type fmt() prints (numbers to the bit, bools, strings, Eigen vectors and matrices, lists).
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <ros/ros.h>

#include "aerial_phri/lockstep/admittance_settings.h"
#include "aerial_phri/lockstep/controller_settings.h"
#include "aerial_phri/lockstep/observer_settings.h"
#include "aerial_phri/lockstep/trajectory_settings.h"
#include "aerial_phri/lockstep/virtual_environment_settings.h"
#include "aerial_phri/ros/ros_param_source.h"
#include "batch_scenario.h"

namespace aerial_phri {
namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;

// Every value as text that differs if the value differs (doubles with 17 digits).
std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}
std::string fmt(int v) { return std::to_string(v); }
std::string fmt(bool v) { return v ? "true" : "false"; }
std::string fmt(const std::string& v) { return "'" + v + "'"; }
template <class Derived>
std::string fmt(const Eigen::DenseBase<Derived>& m) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < m.size(); ++i) s += (i ? ", " : "") + fmt(static_cast<double>(m.derived().data()[i]));
  return s + "]";
}
std::string fmt(const Eigen::Quaterniond& q) { return fmt(q.coeffs()); }
template <class T>
std::string fmt(const std::vector<T>& v);

// A wall of the virtual environment (a list element of VirtualEnvironmentParams).
std::string fmt(const VirtualWallParams& w) {
  return "{" + fmt(w.point_W) + ", " + fmt(w.normal_W) + ", " + fmt(w.stiffness) + ", " + fmt(w.damping) + "}";
}
template <class T>
std::string fmt(const std::vector<T>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt(v[i]);
  return s + "]";
}

// "s.a, s.b.c" + the values -> {("s.a", fmt(a)), ("s.b.c", fmt(c))}.
inline void addFields(Fields*, std::vector<std::string>::const_iterator) {}
template <class T, class... Rest>
void addFields(Fields* f, std::vector<std::string>::const_iterator name, const T& v, const Rest&... rest) {
  f->emplace_back(*name, fmt(v));
  addFields(f, name + 1, rest...);
}
inline std::vector<std::string> splitNames(const char* names) {
  std::vector<std::string> out;
  std::stringstream ss(names);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(' '));
    out.push_back(item);
  }
  return out;
}
#define AGREE_FIELDS(...)                                  \
  [](const auto& s) {                                      \
    Fields f;                                              \
    const std::vector<std::string> n = splitNames(#__VA_ARGS__); \
    addFields(&f, n.cbegin(), __VA_ARGS__);                \
    return f;                                              \
  }

/// The node's settings (its reader over the parameters at `ns`) vs the batch scenario's, field by field.
template <class Settings, class Reader, class List>
void expectAgree(const std::string& ns, Reader read, const Settings& batch, List fields) {
  ros::NodeHandle nh(ns);
  ASSERT_TRUE(ros::master::check());
  // The launch sets the parameters before it starts the nodes: they are there.
  const Settings node = read(RosParamSource(nh));
  const Fields a = fields(node), b = fields(batch);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].second, b[i].second) << ns << ": `" << a[i].first << "`: the node reads " << a[i].second
                                        << ", the batch runner " << b[i].second;
    std::printf("%s %-36s node %s  batch %s\n", a[i].second == b[i].second ? "same" : "DIFF", a[i].first.c_str(),
                a[i].second.c_str(), b[i].second.c_str());
  }
}

std::string param(const char* key) {
  std::string v;
  ros::NodeHandle("~").getParam(key, v);
  return v;
}

// haptic.launch's scenario (settings_agree.test) as the batch runner builds it.
const batch::Scenario& hapticScenario() {
  static const batch::Scenario s = [] {
    batch::ScenarioOptions o;
    o.pkg_dir = param("pkg_dir");
    o.vehicle = "hexarotor_tilted";
    o.law = "feedback_linearization";  // haptic.launch's law for the hexarotor
    o.timeline_file = o.pkg_dir + "/config/timeline_haptic.yaml";
    o.pushes_file = "none";
    o.observer = "none";
    o.admittance = false;
    o.disturbance_feedback = false;
    o.model_scale = 1.0;
    o.haptic_environment = "wall";
    return batch::loadScenario(o);
  }();
  return s;
}

TEST(SettingsAgree, TrajectoryPlayer) {
  // state_source is not compared: the node is told the manager's name, a batch run has no publishers.
  expectAgree("/" + param("ns") + "/trajectory", lockstep::readTrajectorySettings, hapticScenario().trajectory,
              AGREE_FIELDS(s.timeline, s.frame_id, s.urdf, s.envelope.share, s.envelope.stretch,
                           s.envelope.max_stretch, s.envelope.samples_per_segment, s.future_stamp_tolerance,
                           s.clock_wait, s.future_clock_wait, s.max_state_step, s.time_jump_tolerance));
}

TEST(SettingsAgree, VirtualEnvironment) {
  expectAgree("/" + param("ns") + "/virtual_environment", lockstep::readVirtualEnvironmentSettings,
              hapticScenario().virtual_environment,
              AGREE_FIELDS(s.handle_point_B, s.world_frame, s.warn_throttle_period, s.environment.walls,
                           s.environment.spring_enabled, s.environment.spring.anchor_position_W,
                           s.environment.spring.anchor_orientation_W, s.environment.spring.stiffness,
                           s.environment.spring.damping, s.environment.spring.rotational_stiffness,
                           s.environment.spring.rotational_damping, s.environment.viscous_damping,
                           s.environment.viscous_rotational_damping, s.environment.max_force,
                           s.environment.max_torque));
}

// The controller's behaviour settings (its haptic mode aside: haptic.launch turns it on with
// controller_params the batch scenario has no option for yet).
TEST(SettingsAgree, Controller) {
  expectAgree("/" + param("ns") + "/controller", lockstep::readControllerSettings, hapticScenario().controller,
              AGREE_FIELDS(s.law, s.model_mass_scale, s.model_inertia_scale, s.stale_odometry_timeout, s.imu_timeout,
                           s.reference_timeout, s.blind_thrust_fraction, s.blind_duration, s.blind_rate_cancel_time,
                           s.descent_speed, s.touchdown_lag, s.nominal_fallback, s.time_jump_tolerance, s.disturbance_feedback,
                           s.estimate_timeout, s.estimate_max_force, s.estimate_max_torque, s.limits.max_speed,
                           s.limits.max_acceleration, s.limits.max_tilt, s.limits.workspace_min_W,
                           s.limits.workspace_max_W, s.geofence.enabled, s.geofence.margin, s.geofence.dwell,
                           s.loss_of_control.enabled, s.loss_of_control.max_tilt));
}

// The observer and the admittance: the main job's scenario (settings_agree_interaction.test:
// flight.launch as batch_reproduces_ros.test runs it) against ScenarioOptions' defaults.
const batch::Scenario& interactionScenario() {
  static const batch::Scenario s = [] {
    batch::ScenarioOptions o;
    o.pkg_dir = param("pkg_dir");
    return batch::loadScenario(o);
  }();
  return s;
}

TEST(SettingsAgree, Observer) {
  if (param("scenario") != "push_interaction") GTEST_SKIP() << "settings_agree_interaction.test compares it";
  expectAgree("/" + param("ns") + "/observer", lockstep::readObserverSettings, interactionScenario().observer,
              AGREE_FIELDS(s.params.mode, s.params.momentum_gain, s.params.acceleration_cutoff_hz, s.params.tare.automatic,
                           s.params.tare.min_altitude, s.params.tare.min_thrust_share, s.params.tare.max_speed,
                           s.params.tare.max_rate, s.params.tare.max_change_force, s.params.tare.max_change_torque,
                           s.params.tare.max_push_force, s.params.tare.max_push_torque, s.params.tare.hold_time,
                           s.params.tare.window, s.params.tare.force_frame, s.params.tare.residual_frame,
                           s.model_mass_scale, s.model_inertia_scale, s.stale_timeout));
}

// shape_roll_pitch is no setting: each host takes it from the URDF.
TEST(SettingsAgree, Admittance) {
  if (param("scenario") != "push_interaction") GTEST_SKIP() << "settings_agree_interaction.test compares it";
  expectAgree("/" + param("ns") + "/admittance", lockstep::readAdmittanceSettings, interactionScenario().admittance,
              AGREE_FIELDS(s.params.mass, s.params.stiffness, s.params.damping, s.params.force_deadband,
                           s.params.torque_deadband, s.params.max_displacement, s.params.max_velocity,
                           s.params.max_force, s.params.max_torque, s.compliant, s.engagement.engage_after,
                           s.engagement.wait_for_tare, s.engagement.require_controller_state,
                           s.engagement.airborne_height, s.engagement.ground_height, s.estimate_timeout,
                           s.estimate_wait, s.lockstep));
}

// The simulator's hand coupling (haptic.launch's sim_vehicle_params hand: {...} into the sim's
// ~vehicles[0]/hand, read as multirotor_sim_params.cpp does: a missing key keeps the
// HandCouplingParams default) vs the batch scenario's Scenario::hand (haptic.launch's hand_*
// defaults as hapticHandDefault holds them, handle_point, the rest the defaults).
double xmlNumber(XmlRpc::XmlRpcValue& v, const char* key, double fallback) {
  if (!v.hasMember(key)) return fallback;
  XmlRpc::XmlRpcValue& x = v[key];
  if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(x);
  return static_cast<double>(x);
}
TEST(SettingsAgree, HandCoupling) {
  if (param("scenario") == "push_interaction") GTEST_SKIP() << "settings_agree.test (haptic.launch) compares it";
  XmlRpc::XmlRpcValue vehicles;
  ASSERT_TRUE(ros::NodeHandle("/sim").getParam("vehicles", vehicles)) << "/sim/vehicles";
  ASSERT_EQ(vehicles.getType(), XmlRpc::XmlRpcValue::TypeArray);
  ASSERT_TRUE(vehicles[0].hasMember("hand")) << "/sim/vehicles[0]/hand: haptic.launch gives the simulator a grip";
  XmlRpc::XmlRpcValue& h = vehicles[0]["hand"];
  sim::HandCouplingParams node;
  node.stiffness = xmlNumber(h, "stiffness", node.stiffness);
  node.damping = xmlNumber(h, "damping", node.damping);
  node.rotational_stiffness = xmlNumber(h, "rotational_stiffness", node.rotational_stiffness);
  node.rotational_damping = xmlNumber(h, "rotational_damping", node.rotational_damping);
  if (h.hasMember("handle_point"))
    for (int i = 0; i < 3; ++i) {
      XmlRpc::XmlRpcValue& x = h["handle_point"][i];
      node.handle_point_B(i) = x.getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<int>(x) : static_cast<double>(x);
    }
  node.max_force = xmlNumber(h, "max_force", node.max_force);
  node.max_torque = xmlNumber(h, "max_torque", node.max_torque);
  node.timeout = xmlNumber(h, "timeout", node.timeout);
  node.max_pending = static_cast<int>(xmlNumber(h, "max_pending", node.max_pending));
  const auto fields = AGREE_FIELDS(s.stiffness, s.damping, s.rotational_stiffness, s.rotational_damping,
                                   s.handle_point_B, s.max_force, s.max_torque, s.timeout, s.max_pending);
  const Fields a = fields(node), b = fields(hapticScenario().hand);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].second, b[i].second) << "/sim/vehicles[0]/hand: `" << a[i].first << "`: the simulator reads "
                                        << a[i].second << ", the batch runner " << b[i].second;
    std::printf("%s %-36s node %s  batch %s\n", a[i].second == b[i].second ? "same" : "DIFF", a[i].first.c_str(),
                a[i].second.c_str(), b[i].second.c_str());
  }
}

}  // namespace
}  // namespace aerial_phri

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "settings_agree_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
