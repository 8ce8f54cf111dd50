// multirotor_controller: the haptic mode (docs/haptics.md). The vehicle is held by a hand at its
// handle; a virtual environment asks, on haptic/wrench_desired, for the wrench the vehicle shall
// exert ON THE HAND at the handle point. From ~haptic_start on, for state t_k the controller:
//  - holds the pose loosely: the reference becomes the measured position at rest (and, fully
//    actuated, the measured attitude; a quadrotor keeps its measured heading), so the law only
//    damps velocity and body rate and its position/attitude stiffness adds nothing the hand would
//    feel -- the hand (and the virtual environment's springs) position the vehicle, as in seed
//    001's pseudostatics where the hand constrains the vehicle;
//  - renders the haptic/wrench_desired stamped t_{k-1} through HapticRenderer (the haptic-interface paper
//    pseudostatics, docs/conventions.md's corrected signs): the rotors add F and tau = M + P x F,
//    fed to the law as a compensation wrench (the law's own weight model carries the vehicle);
//    a quadrotor renders only the components of renderedMask() (published, latched, on
//    haptic/rendered_mask, and named in a warning at start-up).
// The hand may let go: the accelerometer then no longer feels the hand's reaction to the rendered
// force (< 30 % for ~haptic_release_dwell, HandHoldDetector; ~haptic_release_force,
// ~haptic_release_filter); the controller renders nothing and hovers, level, where it was let go,
// until a hand pushes against it as the environment would (>= 70 % for the same dwell).
// A stale (> ~haptic_timeout), non-finite, absurd (> ~haptic_max_force, max_torque) or
// foreign-frame wrench renders zero with a throttled warning naming the field; one from a node
// other than ~haptic_source (if set, e.g. /haptic_manager) is ignored and counted.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <std_msgs/String.h>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/geometric_controller.h"
#include "aerial_phri/interaction/force_mode_stability.h"
#include "common/log_throttle.h"
#include "multirotor_controller.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {
constexpr size_t kHapticDepth = lockstep::kControllerInputDepth;  // periods kept to pick "stamped before t_k"
}  // namespace

void MultirotorController::setupHaptic(ros::NodeHandle& pnh) {
  HapticRendererParams hp;
  hp.fully_actuated = !law_->isUnderactuated();
  std::vector<double> point;
  if (pnh.getParam("haptic_handle_point", point)) {
    if (point.size() != 3)
      throw std::runtime_error("`" + pnh.resolveName("haptic_handle_point") +
                               "` must be a list of 3 numbers (m, body frame, from the CoM)");
    hp.handle_point_B = Eigen::Vector3d(point[0], point[1], point[2]);
  }
  std::string lateral = "force";
  pnh.param<std::string>("haptic_quad_lateral", lateral, lateral);
  if (!hp.setQuadLateral(lateral))
    throw std::runtime_error("`" + pnh.resolveName("haptic_quad_lateral") + "` must be force or moment, got '" +
                             lateral + "'");
  pnh.param<std::string>("haptic_source", haptic_source_, "");
  if (!haptic_source_.empty() && haptic_source_[0] != '/') haptic_source_ = "/" + haptic_source_;
  pnh.param("haptic_max_force", hp.max_force, hp.max_force);
  pnh.param("haptic_max_torque", hp.max_torque, hp.max_torque);
  const std::string e = hp.validate();
  if (!e.empty()) throw std::runtime_error("`" + pnh.resolveName("") + "/" + e.substr(1));
  haptic_.reset(new HapticRenderer(hp));
  // Letting go and taking hold again need the share past its threshold for a dwell.
  HandHoldParams hold;
  pnh.param("haptic_release_dwell", hold.dwell, hold.dwell);
  pnh.param("haptic_release_share", hold.release_share, hold.release_share);
  pnh.param("haptic_hold_share", hold.hold_share, hold.hold_share);
  const std::string he = hold.validate();
  if (!he.empty()) throw std::runtime_error("`" + pnh.resolveName("") + "/" + he.substr(1));
  haptic_hold_ = HandHoldDetector(hold);
  checkForceModeLimit(pnh, hp);

  haptic_in_.name = topics::kHapticWrenchDesired;
  haptic_in_.lockstep = params_.haptic_lockstep;
  haptic_in_.timeout = params_.haptic_timeout;
  haptic_sub_ = LockstepSubscriber::subscribe(nh_, topics::kHapticWrenchDesired, 10, &MultirotorController::onHapticWrench,
                                              this, ros::TransportHints().tcpNoDelay());
  haptic_imu_sub_ = LockstepSubscriber::subscribe(
      nh_, topics::kImu, 10, &MultirotorController::onHapticImu, this, ros::TransportHints().tcpNoDelay());

  // Which components the hand will feel, latched (YAML: f_x: true, ...).
  haptic_mask_pub_ = nh_.advertise<std_msgs::String>(topics::kHapticRenderedMask, 1, true);
  std_msgs::String mask;
  std::ostringstream os;
  for (int i = 0; i < 6; ++i)
    os << (i ? ", " : "{") << HapticRenderer::kComponentNames[i] << ": "
       << (haptic_->renderedMask()[i] ? "true" : "false");
  os << "}";
  mask.data = os.str();
  haptic_mask_pub_.publish(mask);
  ROS_INFO("multirotor_controller: haptic mode from t = %.3f s: renders %s on the hand at handle point (%.3f, "
           "%.3f, %.3f) m (body), %s", params_.haptic_start, haptic_sub_.getTopic().c_str(),
           hp.handle_point_B.x(), hp.handle_point_B.y(), hp.handle_point_B.z(), mask.data.c_str());
  if (!haptic_->unrenderedNames().empty())
    ROS_WARN("multirotor_controller: haptic: %s is underactuated (thrust along body z only): %s of %s are NOT "
             "rendered (`%s` = %s; the pseudostatics of Flying robots used as haptic interfaces: f_x OR m_y, f_y OR m_x)", law_->name().c_str(),
             haptic_->unrenderedNames().c_str(), haptic_sub_.getTopic().c_str(),
             pnh.resolveName("haptic_quad_lateral").c_str(), lateral.c_str());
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
  const auto* geometric = dynamic_cast<const GeometricController*>(law_.get());
  if (!geometric) {
    ROS_WARN("multirotor_controller: haptic: the force-mode stability limit is derived for the geometric law only "
             "(docs/haptics.md); with %s the stiffness of %s is not checked", law_->name().c_str(), where.c_str());
    return;
  }
  ForceModeLoop loop;
  loop.mass = model_.mass;
  for (const Rotor& r : model_.rotors) loop.motor_time_constant = std::max(loop.motor_time_constant, r.time_constant);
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
      k << "`" << c.key << "/stiffness` " << c.stiffness << " N/m exceeds the " << model_.name
        << " force-mode limit " << k_lim << " N/m (at damping " << c.damping << " N s/m, grip " << loop.grip_stiffness
        << " N/m, " << loop.grip_damping << " N s/m, margin " << margin << "; docs/haptics.md)";
      throw std::runtime_error(k.str());
    }
    if (c.damping > d_lim) {
      std::ostringstream e;
      e << "`" << c.key << "/damping` (with the spring's and the viscous field's) " << c.damping
        << " N s/m exceeds the " << model_.name << " force-mode damping limit " << d_lim << " N s/m (grip "
        << loop.grip_stiffness << " N/m, " << loop.grip_damping << " N s/m, margin " << margin << "; docs/haptics.md)";
      throw std::runtime_error(e.str());
    }
    ROS_INFO("multirotor_controller: haptic: %s: stiffness %.3g N/m, damping %.3g N s/m within the %s force-mode limits "
             "%.3g N/m, %.3g N s/m (grip %.3g N/m, %.3g N s/m, margin %.3g; docs/haptics.md)", c.key.c_str(),
             c.stiffness, c.damping, model_.name.c_str(), k_lim, d_lim, loop.grip_stiffness, loop.grip_damping, margin);
  }
}

void MultirotorController::onHapticWrench(const ros::MessageEvent<geometry_msgs::WrenchStamped const>& event) {
  const geometry_msgs::WrenchStamped::ConstPtr& msg = event.getConstMessage();
  if (!haptic_source_.empty() && event.getPublisherName() != haptic_source_) {
    // Only the declared environment's answers count (lockstep: a foreign message never takes its slot).
    ++haptic_foreign_;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: foreign haptic/wrench_desired from %s ignored (~haptic_source is "
                              "%s; %lu so far)", event.getPublisherName().c_str(), haptic_source_.c_str(),
                              static_cast<unsigned long>(haptic_foreign_));
    return;
  }
  HapticWrench w;
  w.stamp = msg->header.stamp;
  w.force = Eigen::Vector3d(msg->wrench.force.x, msg->wrench.force.y, msg->wrench.force.z);
  w.torque = Eigen::Vector3d(msg->wrench.torque.x, msg->wrench.torque.y, msg->wrench.torque.z);
  const std::string& frame = msg->header.frame_id;
  std::string why;
  if (frame == params_.world_frame) w.world = true;
  else if (frame == base_frame_ || frame == "base_link") w.world = false;
  else why = "header.frame_id '" + frame + "' is neither " + params_.world_frame + " nor " + base_frame_;
  if (!why.empty()) {
    // It still answers its stamp (a lockstep state may wait for it), with zero.
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: haptic/wrench_desired rejected: %s; rendering zero", why.c_str());
    w.force.setZero();
    w.torque.setZero();
  }
  // Non-finite and absurd values are the renderer's to reject (named) when the wrench is used.
  if (!clockReached(w.stamp)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: haptic/wrench_desired stamped %.6f s is ahead of the clock "
                              "(%.6f s): ignored", w.stamp.toSec(), ros::Time::now().toSec());
    return;
  }
  if (!haptic_wrenches_.empty() && w.stamp < haptic_wrenches_.back().stamp) {
    if ((haptic_wrenches_.back().stamp - w.stamp).toSec() > params_.time_jump_tolerance &&
        clockWentBackFrom(haptic_wrenches_.back().stamp)) {
      haptic_wrenches_.clear();
    } else {
      return;
    }
  }
  if (!haptic_wrenches_.empty() && w.stamp == haptic_wrenches_.back().stamp) haptic_wrenches_.pop_back();
  haptic_wrenches_.push_back(w);
  while (haptic_wrenches_.size() > kHapticDepth) haptic_wrenches_.pop_front();
  haptic_in_.have = true;
  haptic_in_.newest = w.stamp;
  if (haptic_in_.late && (!have_answer_ || w.stamp >= answered_stamp_)) haptic_in_.late = false;
  tryPending();
}

void MultirotorController::onHapticImu(const sensor_msgs::ImuConstPtr& msg) {
  const auto& f = msg->linear_acceleration;
  const Eigen::Vector3d f_B(f.x, f.y, f.z);
  if (!f_B.allFinite()) return;  // onImu warns about it by name
  if (!haptic_imu_.empty() && msg->header.stamp <= haptic_imu_.back().first) {
    if (msg->header.stamp < haptic_imu_.back().first) haptic_imu_.clear();  // time went back
    else haptic_imu_.pop_back();
  }
  haptic_imu_.emplace_back(msg->header.stamp, f_B);
  while (haptic_imu_.size() > kHapticDepth) haptic_imu_.pop_front();
}

void MultirotorController::applyHaptic(const ros::Time& stamp, const ControlState& x, TrajectoryPoint* point) {
  const bool active = mode_ == Mode::kArmed && stamp.toSec() >= params_.haptic_start;
  if (!active) {
    if (haptic_engaged_) ROS_INFO("multirotor_controller: haptic rendering off at t = %.3f s", stamp.toSec());
    haptic_engaged_ = false;
    haptic_hold_.reset(stamp.toSec());
    have_hand_force_ = false;
    last_rendered_B_.setZero();
    law_->setWrenchCompensation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    return;
  }
  if (!haptic_engaged_) {
    ROS_INFO("multirotor_controller: haptic rendering on at t = %.3f s: holding the pose loosely at (%.3f, %.3f, "
             "%.3f) m", stamp.toSec(), x.p_W.x(), x.p_W.y(), x.p_W.z());
    haptic_hold_.reset(stamp.toSec());  // the hand's reaction builds up first: no release check yet
  }
  haptic_engaged_ = true;

  // --- does the hand hold the vehicle? The accelerometer (IMU t_{k-1}) feels the rotors' force
  // plus the hand's: F_hand = m f_imu - F_rotors (the law's last demand), low-passed.
  const double f_min = params_.haptic_release_force > 0.0 ? params_.haptic_release_force
                                                         : 0.02 * model_.mass * kGravity;
  for (auto it = haptic_imu_.rbegin(); it != haptic_imu_.rend(); ++it) {
    if (it->first >= stamp) continue;
    if (have_hand_force_ && it->first <= haptic_imu_stamp_) break;  // already used
    const double dt = have_hand_force_ ? (it->first - haptic_imu_stamp_).toSec() : 0.0;
    // The rotors deliver the law's force through the motors' first-order lag (thrust ~ Omega^2
    // lags like Omega for small changes): compare the accelerometer with that, not the demand.
    double tau_m = 0.0;
    for (const Rotor& r : model_.rotors) tau_m = std::max(tau_m, r.time_constant);
    if (!have_hand_force_) rotor_force_lag_B_ = law_->force_B();
    else rotor_force_lag_B_ += (1.0 - std::exp(-dt / std::max(tau_m, 1e-3))) * (law_->force_B() - rotor_force_lag_B_);
    const Eigen::Vector3d meas = model_.mass * it->second - rotor_force_lag_B_;
    const double alpha = have_hand_force_ ? 1.0 - std::exp(-dt / params_.haptic_release_filter) : 1.0;
    hand_force_B_ += alpha * (meas - hand_force_B_);
    have_hand_force_ = true;
    haptic_imu_stamp_ = it->first;
    break;
  }
  // Share of the reaction to `force_B` (what the rotors push the hand with) the hand returns.
  auto heldShare = [this](const Eigen::Vector3d& force_B) {
    return -hand_force_B_.dot(force_B) / force_B.squaredNorm();
  };
  if (haptic_hold_.held()) {
    const bool significant = have_hand_force_ && last_rendered_B_.norm() > f_min;
    const double share = significant ? heldShare(last_rendered_B_) : 0.0;
    if (haptic_hold_.update(stamp.toSec(), significant, share) == HandHoldDetector::Event::kLetGo) {
      haptic_hold_p_W_ = x.p_W;
      haptic_hold_yaw_ = rollPitchYaw(x.R_W_B)(2);
      ROS_WARN("multirotor_controller: haptic: the hand let go at t = %.3f s (the accelerometer felt below %.0f %% of "
               "the reaction to the rendered force for %.3f s, now %.0f %% of %.3f N): rendering nothing, hovering "
               "level at (%.3f, %.3f, %.3f) m until a hand pushes against it", stamp.toSec(),
               100.0 * haptic_hold_.params().release_share, haptic_hold_.params().dwell, 100.0 * share,
               last_rendered_B_.norm(), x.p_W.x(), x.p_W.y(), x.p_W.z());
    }
  }

  // --- the desired wrench on the hand, stamped t_{k-1} ---
  const HapticWrench* w = nullptr;
  for (auto it = haptic_wrenches_.rbegin(); it != haptic_wrenches_.rend(); ++it) {
    if (it->stamp < stamp) {  // t_{k-1}: the newest stamped strictly before t_k
      w = &*it;
      break;
    }
  }
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero(), torque_B = Eigen::Vector3d::Zero();
  if (w && (stamp - w->stamp).toSec() <= params_.haptic_timeout) {
    if (haptic_stale_) ROS_INFO("multirotor_controller: haptic/wrench_desired fresh again at t = %.3f s", stamp.toSec());
    haptic_stale_ = false;
    const Eigen::Matrix3d R_B_W = x.R_W_B.transpose();
    haptic_->setDesiredWrench(w->world ? Eigen::Vector3d(R_B_W * w->force) : w->force,
                              w->world ? Eigen::Vector3d(R_B_W * w->torque) : w->torque);
    if (haptic_->update()) {
      force_B = haptic_->rotorForce_B();
      torque_B = haptic_->rotorTorque_B();
      if (haptic_->droppedComponents())
        AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                                  "multirotor_controller: haptic/wrench_desired asks for %s, which %s cannot "
                                  "render: not rendered", haptic_->unrenderedNames().c_str(), law_->name().c_str());
    } else {
      AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                                "multirotor_controller: haptic/wrench_desired rejected: %s; rendering zero",
                                haptic_->rejectReason().c_str());
    }
  } else {
    if (!haptic_stale_)
      ROS_WARN("multirotor_controller: haptic/wrench_desired stale at t = %.3f s (none newer than ~haptic_timeout "
               "%.3f s): rendering zero", stamp.toSec(), params_.haptic_timeout);
    haptic_stale_ = true;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: haptic/wrench_desired stale: rendering zero");
  }

  // Released: take hold again once nothing needs the hand or the hand pushes against the hover
  // the way the environment resists (its reaction is >= 70 % of what would be rendered).
  if (!haptic_hold_.held()) {
    const bool idle = force_B.norm() <= f_min;
    const bool significant = have_hand_force_ && !idle;
    if (haptic_hold_.update(stamp.toSec(), significant, significant ? heldShare(force_B) : 0.0, idle) ==
        HandHoldDetector::Event::kHeld)
      ROS_INFO("multirotor_controller: haptic: held again at t = %.3f s: rendering", stamp.toSec());
  }
  if (!haptic_hold_.held()) {
    point->p_W = haptic_hold_p_W_;
    point->R_W_B = rotationFromRollPitchYaw(0.0, 0.0, haptic_hold_yaw_);
    force_B.setZero();
    torque_B.setZero();
  } else {
    point->p_W = x.p_W;  // loose hold: the hand positions the vehicle; the law only damps
    point->R_W_B = haptic_->params().fully_actuated ? x.R_W_B
                                                     : rotationFromRollPitchYaw(0.0, 0.0, rollPitchYaw(x.R_W_B)(2));
  }
  point->v_W.setZero();
  point->a_W.setZero();
  point->jerk_W.setZero();
  point->snap_W.setZero();
  point->omega_W.setZero();
  point->omega_dot_W.setZero();
  last_rendered_B_ = force_B;
  // The compensation is a wrench acting on the vehicle that the law cancels: minus what the
  // rotors must add (force in world, torque in body).
  law_->setWrenchCompensation(-(x.R_W_B * force_B), -torque_B);
}

}  // namespace aerial_phri
