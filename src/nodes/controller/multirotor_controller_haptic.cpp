// multirotor_controller: the haptic mode's ROS glue (docs/haptics.md). The mode itself -- loose
// hold, rendering through HapticRenderer, the hand-hold detector from the IMU, the release hover --
// is lockstep::ControllerHaptic (include/aerial_phri/lockstep/controller_haptic.h), composed by the
// participant. Here: the lockstep input, ~haptic_source, the message frames, the latched
// haptic/rendered_mask, and the start-up check of the virtual environment's stiffness against the
// force-mode stability limit (it reads the environment node's parameters).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <std_msgs/String.h>

#include "aerial_phri/control/geometric_controller.h"
#include "aerial_phri/interaction/force_mode_stability.h"
#include "common/log_throttle.h"
#include "common/multirotor_controller_topics.h"
#include "multirotor_controller.h"

namespace aerial_phri {

void MultirotorController::setupHaptic(ros::NodeHandle& pnh) {
  const HapticRenderer& renderer = core_->haptic()->renderer();
  const HapticRendererParams& hp = renderer.params();
  checkForceModeLimit(pnh, hp);
  haptic_in_.name = topics::kHapticWrenchDesired;
  haptic_in_.lockstep = params_.haptic_lockstep;
  haptic_in_.timeout = core_->settings().haptic.timeout;
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  haptic_sub_ = LockstepSubscriber::subscribe(nh_, topics::kHapticWrenchDesired, 10,
                                              &MultirotorController::onHapticWrench, this, hints);
  haptic_imu_sub_ = LockstepSubscriber::subscribe(nh_, topics::kImu, 10, &MultirotorController::onHapticImu, this, hints);
  // Which components the hand will feel, latched (YAML: f_x: true, ...).
  haptic_mask_pub_ = nh_.advertise<std_msgs::String>(topics::kHapticRenderedMask, 1, true);
  std_msgs::String mask;
  std::ostringstream os;
  for (int i = 0; i < 6; ++i)
    os << (i ? ", " : "{") << HapticRenderer::kComponentNames[i] << ": " << (renderer.renderedMask()[i] ? "true" : "false");
  os << "}";
  mask.data = os.str();
  haptic_mask_pub_.publish(mask);
  ROS_INFO("multirotor_controller: haptic mode from t = %.3f s: renders %s on the hand at handle point (%.3f, %.3f, "
           "%.3f) m (body), %s", core_->settings().haptic.start, haptic_sub_.getTopic().c_str(), hp.handle_point_B.x(),
           hp.handle_point_B.y(), hp.handle_point_B.z(), mask.data.c_str());
  if (!renderer.unrenderedNames().empty())
    ROS_WARN("multirotor_controller: haptic: %s is underactuated (thrust along body z only): %s of %s are NOT "
             "rendered (`%s` = %s; the pseudostatics of Flying robots used as haptic interfaces: f_x OR m_y, f_y OR "
             "m_x)", core_->law().name().c_str(), renderer.unrenderedNames().c_str(), haptic_sub_.getTopic().c_str(),
             pnh.resolveName("haptic_quad_lateral").c_str(),
             hp.quad_lateral == HapticRendererParams::QuadLateral::kForce ? "force" : "moment");
}

namespace {
double xmlNumber(XmlRpc::XmlRpcValue& v, const char* key, double fallback) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct || !v.hasMember(key)) return fallback;
  XmlRpc::XmlRpcValue& x = v[key];
  if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(x);
  if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(x);
  return fallback;  // the environment node names a bad value itself
}
}  // namespace

void MultirotorController::checkForceModeLimit(ros::NodeHandle& pnh, const HapticRendererParams& hp) {
  // Force mode only: a fully actuated vehicle renders lateral forces with its rotors' tilt, not by
  // tilting itself, and moment mode renders none (docs/haptics.md).
  if (hp.fully_actuated || hp.quad_lateral != HapticRendererParams::QuadLateral::kForce) return;
  std::string env_key = "virtual_environment/virtual_environment";
  pnh.param<std::string>("haptic_environment", env_key, env_key);
  const std::string where = nh_.resolveName(env_key);
  const auto* geometric = dynamic_cast<const GeometricController*>(&core_->law());
  if (!geometric) {
    ROS_WARN("multirotor_controller: haptic: the force-mode stability limit is derived for the geometric law only "
             "(docs/haptics.md); with %s the stiffness of %s is not checked", core_->law().name().c_str(), where.c_str());
    return;
  }
  ForceModeLoop loop;
  loop.mass = core_->model().mass;
  for (const Rotor& r : core_->model().rotors) loop.motor_time_constant = std::max(loop.motor_time_constant, r.time_constant);
  pnh.param("haptic_hand_stiffness", loop.grip_stiffness, loop.grip_stiffness);
  pnh.param("haptic_hand_damping", loop.grip_damping, loop.grip_damping);
  double period = 0.002, margin = kForceModeStiffnessMargin;
  pnh.param("haptic_control_period", period, period);
  pnh.param("haptic_stiffness_margin", margin, margin);
  if (!(period > 0.0 && period <= 0.1))
    throw std::runtime_error("`" + pnh.resolveName("haptic_control_period") + "` must be in (0, 0.1] s");
  if (!(margin >= 1.0 && margin <= 100.0))
    throw std::runtime_error("`" + pnh.resolveName("haptic_stiffness_margin") + "` must be in [1, 100]");
  loop.command_delay = 1.5 * period;  // one period's command delay plus half a period's hold
  loop.environment_delay = period;    // the environment's answer to t_{k-1}
  const GeometricGains& g = geometric->gains();
  loop.attitude_kp = g.attitude_kp(1);  // validated here; set per axis below
  loop.attitude_kd = g.attitude_kd(1);
  loop.position_kp = g.position_kp(0);
  loop.position_kd = g.position_kd(0);
  const std::string le = loop.validate();
  if (!le.empty())
    throw std::runtime_error("haptic force-mode stability check: " + le + " (`" +
                             pnh.resolveName("haptic_hand_stiffness") + "`, `haptic_hand_damping`)");
  XmlRpc::XmlRpcValue env;
  if (!nh_.getParam(env_key, env) || env.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    ROS_WARN("multirotor_controller: haptic: no virtual environment parameters at %s (`%s`): its stiffness is not "
             "checked against the force-mode stability limit", where.c_str(), pnh.resolveName("haptic_environment").c_str());
    return;
  }
  // The worst case along one axis: the spring (and the viscous field) everywhere, plus one wall.
  struct Case {
    std::string key;
    double stiffness, damping;
  };
  double k_s = 0.0, d_s = 0.0;
  if (env.hasMember("spring")) {
    k_s = xmlNumber(env["spring"], "stiffness", 0.0);
    d_s = xmlNumber(env["spring"], "damping", 0.0);
  }
  if (env.hasMember("viscous")) d_s += xmlNumber(env["viscous"], "damping", 0.0);
  std::vector<Case> cases{{where + "/spring", k_s, d_s}};
  if (env.hasMember("walls") && env["walls"].getType() == XmlRpc::XmlRpcValue::TypeArray)
    for (int i = 0; i < env["walls"].size(); ++i)
      cases.push_back({where + "/walls[" + std::to_string(i) + "]", k_s + xmlNumber(env["walls"][i], "stiffness", 0.0),
                       d_s + xmlNumber(env["walls"][i], "damping", 0.0)});
  for (const Case& c : cases) {
    if (c.stiffness <= 0.0 && c.damping <= 0.0) continue;
    double k_lim = 1e9, d_lim = 1e9;
    for (int axis = 0; axis < 2; ++axis) {  // roll and pitch: the worse
      ForceModeLoop l = loop;
      l.attitude_kp = g.attitude_kp(axis);
      l.attitude_kd = g.attitude_kd(axis);
      l.position_kp = g.position_kp(1 - axis);  // pitch tilts towards x, roll towards y
      l.position_kd = g.position_kd(1 - axis);
      l.damping = c.damping;
      d_lim = std::min(d_lim, forceModeDampingLimit(l, 0.0) / margin);
      k_lim = std::min(k_lim, forceModeStiffnessLimit(l, 0.0) / margin);
    }
    // The stiffness is named first; the damping when it is beyond the limit alone (then no
    // stiffness is stable) or the stiffness is fine.
    if (k_lim >= 0.0 && c.stiffness > k_lim) {
      std::ostringstream k;
      k << "`" << c.key << "/stiffness` " << c.stiffness << " N/m exceeds the " << core_->model().name
        << " force-mode limit " << k_lim << " N/m (at damping " << c.damping << " N s/m, grip " << loop.grip_stiffness
        << " N/m, " << loop.grip_damping << " N s/m, margin " << margin << "; docs/haptics.md)";
      throw std::runtime_error(k.str());
    }
    if (c.damping > d_lim) {
      std::ostringstream e;
      e << "`" << c.key << "/damping` (with the spring's and the viscous field's) " << c.damping
        << " N s/m exceeds the " << core_->model().name << " force-mode damping limit " << d_lim << " N s/m (grip "
        << loop.grip_stiffness << " N/m, " << loop.grip_damping << " N s/m, margin " << margin << "; docs/haptics.md)";
      throw std::runtime_error(e.str());
    }
    ROS_INFO("multirotor_controller: haptic: %s: stiffness %.3g N/m, damping %.3g N s/m within the %s force-mode limits "
             "%.3g N/m, %.3g N s/m (grip %.3g N/m, %.3g N s/m, margin %.3g; docs/haptics.md)", c.key.c_str(),
             c.stiffness, c.damping, core_->model().name.c_str(), k_lim, d_lim, loop.grip_stiffness, loop.grip_damping, margin);
  }
}

void MultirotorController::onHapticWrench(const ros::MessageEvent<geometry_msgs::WrenchStamped const>& event) {
  const geometry_msgs::WrenchStamped& msg = *event.getConstMessage();
  if (!params_.haptic_source.empty() && event.getPublisherName() != params_.haptic_source) {
    // Only the declared environment's answers count (lockstep: a foreign message never takes its slot).
    ++haptic_foreign_;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: foreign haptic/wrench_desired from %s ignored (~haptic_source is "
                              "%s; %lu so far)", event.getPublisherName().c_str(), params_.haptic_source.c_str(),
                              static_cast<unsigned long>(haptic_foreign_));
    return;
  }
  lockstep::HapticWrench w;
  w.force = Eigen::Vector3d(msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z);
  w.torque = Eigen::Vector3d(msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z);
  const std::string& frame = msg.header.frame_id;
  if (frame == params_.world_frame) {
    w.world = true;
  } else if (frame == base_frame_ || frame == "base_link") {
    w.world = false;
  } else {
    // It still answers its stamp (a lockstep state may wait for it), with zero.
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: haptic/wrench_desired rejected: header.frame_id '%s' is neither "
                              "%s nor %s; rendering zero", frame.c_str(), params_.world_frame.c_str(),
                              base_frame_.c_str());
    w.force.setZero();
    w.torque.setZero();
  }
  // Non-finite and absurd values are the renderer's to reject (named) when the wrench is used.
  const ros::Time stamp = msg.header.stamp;
  if (!clockReached(stamp, "haptic/wrench_desired")) return;
  inputArrived(&haptic_in_, stamp, core_->hapticWrench(static_cast<int64_t>(stamp.toNSec()), w));
}

void MultirotorController::onHapticImu(const sensor_msgs::ImuConstPtr& msg) {
  const auto& f = msg->linear_acceleration;
  core_->hapticImu(static_cast<int64_t>(msg->header.stamp.toNSec()), Eigen::Vector3d(f.x, f.y, f.z));
}

}  // namespace aerial_phri
