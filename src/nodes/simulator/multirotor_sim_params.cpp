// multirotor_sim: parameter parsing and validation (every failure names the full parameter).
#include <cmath>
#include <stdexcept>
#include <string>

#include "multirotor_sim.h"

#include "aerial_phri/model/model_error.h"
#include "aerial_phri/model/static_wrench_solver.h"
#include "aerial_phri/model/urdf_loader.h"

namespace aerial_phri {
namespace {

using XmlRpc::XmlRpcValue;

[[noreturn]] void fail(const std::string& msg) { throw std::runtime_error(msg); }

bool isNumber(const XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeDouble || v.getType() == XmlRpcValue::TypeInt;
}
double toDouble(const XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeInt ? static_cast<double>(static_cast<int>(v))
                                             : static_cast<double>(v);
}

double getNumber(XmlRpcValue& s, const char* key, double def, const std::string& where) {
  if (!s.hasMember(key)) return def;
  if (!isNumber(s[key])) fail(where + "/" + key + " must be a number");
  return toDouble(s[key]);
}

Eigen::VectorXd getVector(XmlRpcValue& v, const std::string& where, int size = -1) {
  if (v.getType() != XmlRpcValue::TypeArray) fail(where + " must be a list of numbers");
  if (size >= 0 && v.size() != size) fail(where + " must have " + std::to_string(size) + " numbers");
  Eigen::VectorXd out(v.size());
  for (int i = 0; i < v.size(); ++i) {
    if (!isNumber(v[i])) fail(where + "[" + std::to_string(i) + "] must be a number");
    out(i) = toDouble(v[i]);
  }
  return out;
}

Eigen::Vector3d getVector3(XmlRpcValue& s, const char* key, const Eigen::Vector3d& def, const std::string& where) {
  if (!s.hasMember(key)) return def;
  return getVector(s[key], where + "/" + key, 3);
}

std::string getString(XmlRpcValue& s, const char* key, const std::string& where) {
  if (!s.hasMember(key) || s[key].getType() != XmlRpcValue::TypeString)
    fail(where + "/" + key + " must be given as a string");
  return static_cast<std::string>(s[key]);
}

}  // namespace

void MultirotorSim::readParams() {
  const auto P = [this](const char* key) { return pnh_.resolveName(key); };  // full name in messages
  // Typed getters: a value of the wrong type stops the node instead of silently using the default.
  const auto intParam = [&](const char* key, int def) {
    XmlRpcValue v;
    if (!pnh_.getParam(key, v)) return def;
    if (v.getType() != XmlRpcValue::TypeInt) fail(P(key) + " must be an integer");
    return static_cast<int>(v);
  };
  const auto numParam = [&](const char* key, double def) {
    XmlRpcValue v;
    if (!pnh_.getParam(key, v)) return def;
    if (!isNumber(v)) fail(P(key) + " must be a number");
    return toDouble(v);
  };
  control_rate_ = pnh_.param("control_rate", 500.0);
  const double physics_rate = pnh_.param("physics_rate", 1000.0);
  if (!std::isfinite(control_rate_) || control_rate_ <= 0.0 || control_rate_ > 1e5)
    fail(P("control_rate") + " must be in (0, 1e5] Hz");
  if (!std::isfinite(physics_rate) || physics_rate <= 0.0 || physics_rate > 1e5)
    fail(P("physics_rate") + " must be in (0, 1e5] Hz");
  const double ratio = physics_rate / control_rate_;
  steps_per_period_ = static_cast<int>(std::lround(ratio));
  if (steps_per_period_ < 1 || std::abs(ratio - steps_per_period_) > 1e-9)
    fail(P("physics_rate") + " must be an integer multiple of ~control_rate");
  period_ns_ = secondsToNs(1.0 / control_rate_);
  if (period_ns_ % steps_per_period_ != 0)
    fail(P("control_rate") + ": the period must be a whole number of physics steps in ns");
  world_params_.physics_dt_ns = period_ns_ / steps_per_period_;
  lockstep_ = pnh_.param("lockstep", true);
  real_time_factor_ = numParam("real_time_factor", 0.0);
  if (!std::isfinite(real_time_factor_) || real_time_factor_ < 0.0 || real_time_factor_ > 1000.0)
    fail(P("real_time_factor") + " must be in [0, 1000] (0 = as fast as possible; 1 = paced to the wall clock)");
  if (!lockstep_ && real_time_factor_ != 0.0 && real_time_factor_ != 1.0)
    fail(P("real_time_factor") + " = " + std::to_string(real_time_factor_) +
         " needs ~lockstep true (paced lockstep); free-running real time (~lockstep false) runs at 1");
  if (lockstep_ && real_time_factor_ > 0.0) {
    sim::RealTimePacerParams pp;
    pp.target = real_time_factor_;
    pp.period_ns = period_ns_;
    const std::string perr = pp.validate();
    if (!perr.empty()) fail(P("real_time_factor") + ": " + perr);
    pacer_ = std::make_unique<sim::RealTimePacer>(pp);
  }
  {
    // docs/executor.md: inline (the loop thread runs the manager's participants) needs lockstep.
    XmlRpcValue v;
    std::string executor = lockstep_ ? "inline" : "threads";
    if (pnh_.getParam("executor", v)) {
      if (v.getType() != XmlRpcValue::TypeString) fail(P("executor") + " must be the string inline or threads");
      if (!static_cast<std::string>(v).empty()) executor = static_cast<std::string>(v);
    }
    if (executor != "inline" && executor != "threads")
      fail(P("executor") + " must be inline or threads, got '" + executor + "'");
    if (executor == "inline" && !lockstep_)
      fail(P("executor") + ": inline needs ~lockstep true (real time paces the loop to the wall clock: use threads)");
    executor_inline_ = executor == "inline";
  }
  timeout_s_ = numParam("lockstep_timeout", 1.0);
  if (!std::isfinite(timeout_s_) || timeout_s_ <= 0.0) fail(P("lockstep_timeout") + " must be > 0 s");
  const double delay = numParam("command_delay", -1.0);
  if (!std::isfinite(delay) || (delay < 0.0 && delay != -1.0) || delay > 1.0)
    fail(P("command_delay") + " must be in [0, 1] s (or -1 = one control period)");
  command_delay_ns_ = delay == -1.0 ? period_ns_ : secondsToNs(delay);
  max_missed_answers_ = intParam("max_missed_answers", 3);
  if (max_missed_answers_ < 1 || max_missed_answers_ > 1000)
    fail(P("max_missed_answers") + " must be in [1, 1000] consecutive lockstep timeouts");
  const double cmd_timeout = numParam("command_timeout", 0.2);
  if (!std::isfinite(cmd_timeout) || cmd_timeout < 0.0 || cmd_timeout > 100.0)
    fail(P("command_timeout") + " must be in [0, 100] s sim (0 = never)");
  command_timeout_ns_ = secondsToNs(cmd_timeout);
  command_timeout_speed_ = numParam("command_timeout_speed", 0.0);
  if (!std::isfinite(command_timeout_speed_) || command_timeout_speed_ < 0.0 || command_timeout_speed_ > 1e4)
    fail(P("command_timeout_speed") + " must be in [0, 1e4] rad/s (0 = rotors off)");
  max_queued_commands_ = intParam("max_queued_commands", 1000);
  // Commands arrive at most once per control period from a participant: the queue must hold a
  // whole delay's worth, or it would drop commands that are still to act.
  const int64_t needed = command_delay_ns_ / period_ns_ + 2;
  if (max_queued_commands_ < needed || max_queued_commands_ > 1000000)
    fail(P("max_queued_commands") + " must be in [" + std::to_string(needed) +
         ", 1e6]: it must hold ~command_delay worth of commands (one per control period) plus 2");
  world_params_.gravity = pnh_.param("gravity", kGravity);
  world_params_.ground = pnh_.param("ground/enabled", true);
  world_params_.contact_frequency = pnh_.param("ground/contact_frequency", world_params_.contact_frequency);
  world_params_.contact_damping_ratio = pnh_.param("ground/damping_ratio", world_params_.contact_damping_ratio);
  world_params_.friction = pnh_.param("ground/friction", world_params_.friction);
  world_params_.ground_z = pnh_.param("ground/z", world_params_.ground_z);
  world_params_.max_correcting_velocity =
      pnh_.param("ground/max_correcting_velocity", world_params_.max_correcting_velocity);
  world_params_.surface_layer = pnh_.param("ground/surface_layer", world_params_.surface_layer);
  std::string err = world_params_.validate();
  if (!err.empty()) fail(err);
  // Pushes (DESIGN.md "A push is a hand"): the force and torque bounds are per vehicle.
  for (const char* key : {"push/max_force", "push/max_torque"})
    if (pnh_.hasParam(key))
      fail(P(key) + " is per vehicle: set vehicles[i]/" + key + ", or scale every vehicle's default with " +
           P(key) + (std::string(key) == "push/max_force" ? "_per_weight" : "_per_authority"));
  sim::PushLimitRatios& push_ratios = push_ratios_;
  push_ratios.force_per_weight = numParam("push/max_force_per_weight", push_ratios.force_per_weight);
  push_ratios.torque_per_authority = numParam("push/max_torque_per_authority", push_ratios.torque_per_authority);
  err = push_ratios.validate();
  if (!err.empty()) fail(pnh_.resolveName(err.substr(0, err.find(' '))) + err.substr(err.find(' ')));
  sim::PushLimits push_base;
  push_base.max_point = numParam("push/max_point", push_base.max_point);
  push_base.max_duration = numParam("push/max_duration", push_base.max_duration);
  push_base.contact_stroke = numParam("push/contact_stroke", push_base.contact_stroke);
  noise_ = pnh_.param("noise", true);
  const int seed = pnh_.param("noise_seed", 1);
  stop_after_ = pnh_.param("stop_after", 0.0);
  stats_file_ = pnh_.param("stats_file", std::string());

  XmlRpcValue list;
  if (!pnh_.getParam("vehicles", list) || list.getType() != XmlRpcValue::TypeArray || list.size() == 0)
    fail(pnh_.resolveName("vehicles") + " must be a non-empty list of {name, urdf, ...}");
  for (int i = 0; i < list.size(); ++i) {
    XmlRpcValue& v = list[i];
    std::string where = pnh_.resolveName("vehicles") + "[" + std::to_string(i) + "]";
    if (v.getType() != XmlRpcValue::TypeStruct) fail(where + " must be a dictionary");
    sim::SimVehicleConfig c;
    c.name = getString(v, "name", where);
    where += "(" + c.name + ")";
    for (const auto& other : configs_)
      if (other.name == c.name) fail(where + "/name is used twice");
    const std::string urdf = getString(v, "urdf", where);
    try {
      c.params = loadVehicleFromUrdfFile(urdf);
      c.shape = sim::loadCollisionShapeFromUrdfFile(urdf, c.params.base_link);
    } catch (const ModelError& e) {
      fail(where + "/urdf: " + e.what());
    }
    c.initial_position_W = getVector3(v, "initial_position", Eigen::Vector3d::Zero(), where);
    c.initial_rpy = getVector3(v, "initial_rpy", Eigen::Vector3d::Zero(), where);
    c.initial_velocity_W = getVector3(v, "initial_velocity", Eigen::Vector3d::Zero(), where);
    if (v.hasMember("initial_rotor_speeds")) {
      XmlRpcValue& r = v["initial_rotor_speeds"];
      if (r.getType() == XmlRpcValue::TypeString && static_cast<std::string>(r) == "hover") {
        const StaticWrenchSolution h = solveHover(c.params, world_params_.gravity);
        if (!h.feasible()) fail(where + "/initial_rotor_speeds: hover is not feasible: " + h.reason);
        c.initial_rotor_speeds = h.omega;
      } else {
        c.initial_rotor_speeds = getVector(r, where + "/initial_rotor_speeds", c.params.n());
      }
    }
    if (v.hasMember("hand")) {
      XmlRpcValue& h = v["hand"];
      const std::string hw = where + "/hand";
      if (h.getType() != XmlRpcValue::TypeStruct) fail(hw + " must be a dictionary");
      c.hand.stiffness = getNumber(h, "stiffness", c.hand.stiffness, hw);
      c.hand.damping = getNumber(h, "damping", c.hand.damping, hw);
      c.hand.rotational_stiffness = getNumber(h, "rotational_stiffness", c.hand.rotational_stiffness, hw);
      c.hand.rotational_damping = getNumber(h, "rotational_damping", c.hand.rotational_damping, hw);
      c.hand.handle_point_B = getVector3(h, "handle_point", c.hand.handle_point_B, hw);
      c.hand.max_force = getNumber(h, "max_force", c.hand.max_force, hw);
      c.hand.max_torque = getNumber(h, "max_torque", c.hand.max_torque, hw);
      c.hand.timeout = getNumber(h, "timeout", c.hand.timeout, hw);
      const double pending = getNumber(h, "max_pending", c.hand.max_pending, hw);  // poses buffered ahead
      c.hand.max_pending = std::isfinite(pending) && pending >= 1.0 && pending <= 1e6 ? static_cast<int>(pending) : 0;
    }
    {
      // Push limits: derived from the vehicle, then its own vehicles[i]/push/... if given.
      sim::PushLimits pl;
      try {
        pl = sim::pushLimitsForVehicle(c.params, push_ratios, push_base);
      } catch (const ModelError& e) {
        fail(where + "/push: " + e.what());
      }
      if (v.hasMember("push")) {
        XmlRpcValue& pv = v["push"];
        const std::string w = where + "/push";
        if (pv.getType() != XmlRpcValue::TypeStruct) fail(w + " must be a dictionary {max_force, max_torque, contact_stroke}");
        for (auto it = pv.begin(); it != pv.end(); ++it)
          if (it->first != "max_force" && it->first != "max_torque" && it->first != "contact_stroke")
            fail(w + "/" + it->first + " is not a push setting (max_force, max_torque, contact_stroke)");
        pl.max_force = getNumber(pv, "max_force", pl.max_force, w);
        pl.max_torque = getNumber(pv, "max_torque", pl.max_torque, w);
        pl.contact_stroke = getNumber(pv, "contact_stroke", pl.contact_stroke, w);
      }
      const std::string perr = pl.validate();
      if (!perr.empty()) fail(where + "/" + perr);
      ROS_INFO("multirotor_sim: %s/push limits: |force| <= %.4g N (%.3g x its weight %.4g N), |torque| <= %.4g N m, "
               "contact stroke %.3g m%s", c.name.c_str(), pl.max_force, pl.max_force / (c.params.mass * kGravity),
               c.params.mass * kGravity, pl.max_torque, pl.contact_stroke, pl.contact_stroke > 0 ? "" : " (unbounded)");
      push_limits_.push_back(pl);
      push_limits_where_.push_back(where + "/push/");
    }
    c.noise.enabled = noise_;
    c.noise.seed = static_cast<uint64_t>(seed);
    err = c.validate();
    if (!err.empty()) fail(where + ": " + err);
    if (v.hasMember("participants")) {
      XmlRpcValue& ps = v["participants"];
      if (ps.getType() != XmlRpcValue::TypeArray)
        fail(where + "/participants must be a list of {name, topic, node, required}");
      for (int j = 0; j < ps.size(); ++j) {
        const std::string pw = where + "/participants[" + std::to_string(j) + "]";
        if (ps[j].getType() != XmlRpcValue::TypeStruct)
          fail(pw + " must be a dictionary {name, topic, node, required}");
        Participant p;
        p.name = getString(ps[j], "name", pw);
        p.topic = getString(ps[j], "topic", pw);
        if (p.topic.empty() || p.topic[0] == '/' || p.topic[0] == '~')
          fail(pw + "/topic must be relative to the vehicle namespace, got '" + p.topic + "'");
        if (ps[j].hasMember("node")) {
          p.node = getString(ps[j], "node", pw);
          if (p.node.empty() || p.node[0] != '/')
            fail(pw + "/node must be the publisher's full node name (e.g. /flight_manager), got '" + p.node + "'");
        }
        if (ps[j].hasMember("required")) {
          if (ps[j]["required"].getType() != XmlRpcValue::TypeBoolean) fail(pw + "/required must be true or false");
          p.required = static_cast<bool>(ps[j]["required"]);
        }
        for (const Participant& o : participants_)
          if (o.vehicle == i && o.topic == p.topic)
            fail(pw + "/topic: " + p.topic + " is already answered by participant " + o.name);
        p.vehicle = i;
        p.barrier_index = static_cast<int>(participants_.size());
        participants_.push_back(p);
      }
    }
    configs_.push_back(c);
  }
  if (!lockstep_ && !participants_.empty())
    ROS_INFO("multirotor_sim: real-time mode, participants are not awaited");
  for (const Participant& p : participants_) {
    if (p.node.empty())
      ROS_INFO("multirotor_sim: participant %s/%s (%s) declares no node: any publisher's message may answer",
               configs_[p.vehicle].name.c_str(), p.name.c_str(), p.topic.c_str());
  }
  barrier_.resize(lockstep_ ? static_cast<int>(participants_.size()) : 0);
}

}  // namespace aerial_phri
