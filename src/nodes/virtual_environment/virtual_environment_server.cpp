#include "virtual_environment_server.h"

#include <set>
#include <stdexcept>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/ros/conversions.h"
#include "common/log_throttle.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {

using XmlRpc::XmlRpcValue;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::runtime_error("`" + where + "` " + what);
}

double number(const XmlRpcValue& v, const std::string& where) {
  if (v.getType() == XmlRpcValue::TypeDouble) return static_cast<double>(v);
  if (v.getType() == XmlRpcValue::TypeInt) return static_cast<int>(v);
  fail(where, "must be a number");
}

Eigen::Vector3d vector3(const XmlRpcValue& v, const std::string& where) {
  if (v.getType() != XmlRpcValue::TypeArray || v.size() != 3) fail(where, "must be a list of 3 numbers");
  return Eigen::Vector3d(number(v[0], where + "[0]"), number(v[1], where + "[1]"), number(v[2], where + "[2]"));
}

// A dictionary whose keys must all be in `allowed` (a typo must not silently do nothing).
void checkKeys(XmlRpcValue& v, const std::string& where, const std::set<std::string>& allowed) {
  if (v.getType() != XmlRpcValue::TypeStruct) fail(where, "must be a dictionary");
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (allowed.count(it->first)) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(where + "/" + it->first, "is not a known key (known: " + list + ")");
  }
}

void getNumber(XmlRpcValue& v, const char* key, const std::string& where, double* out) {
  if (v.hasMember(key)) *out = number(v[key], where + "/" + key);
}

}  // namespace

VirtualEnvironmentParams loadVirtualEnvironmentParams(const ros::NodeHandle& pnh, const std::string& key) {
  VirtualEnvironmentParams p;
  const std::string root = pnh.resolveName(key);
  XmlRpcValue v;
  if (!pnh.getParam(key, v)) fail(root, "is required (walls, spring, viscous, max_force, max_torque)");
  checkKeys(v, root, {"walls", "spring", "viscous", "max_force", "max_torque"});
  if (v.hasMember("walls")) {
    XmlRpcValue& ws = v["walls"];
    if (ws.getType() != XmlRpcValue::TypeArray) fail(root + "/walls", "must be a list of {point, normal, stiffness, damping}");
    for (int i = 0; i < ws.size(); ++i) {
      const std::string w = root + "/walls[" + std::to_string(i) + "]";
      checkKeys(ws[i], w, {"point", "normal", "stiffness", "damping"});
      VirtualWallParams wall;
      if (!ws[i].hasMember("point") || !ws[i].hasMember("normal")) fail(w, "needs `point` and `normal`");
      wall.point_W = vector3(ws[i]["point"], w + "/point");
      wall.normal_W = vector3(ws[i]["normal"], w + "/normal");
      getNumber(ws[i], "stiffness", w, &wall.stiffness);
      getNumber(ws[i], "damping", w, &wall.damping);
      p.walls.push_back(wall);
    }
  }
  if (v.hasMember("spring")) {
    XmlRpcValue& s = v["spring"];
    const std::string w = root + "/spring";
    checkKeys(s, w, {"anchor_position", "anchor_rpy", "stiffness", "damping", "rotational_stiffness",
                     "rotational_damping"});
    p.spring_enabled = true;
    if (!s.hasMember("anchor_position")) fail(w, "needs `anchor_position`");
    p.spring.anchor_position_W = vector3(s["anchor_position"], w + "/anchor_position");
    if (s.hasMember("anchor_rpy")) {
      const Eigen::Vector3d rpy = vector3(s["anchor_rpy"], w + "/anchor_rpy");
      p.spring.anchor_orientation_W = Eigen::Quaterniond(rotationFromRollPitchYaw(rpy(0), rpy(1), rpy(2)));
    }
    getNumber(s, "stiffness", w, &p.spring.stiffness);
    getNumber(s, "damping", w, &p.spring.damping);
    getNumber(s, "rotational_stiffness", w, &p.spring.rotational_stiffness);
    getNumber(s, "rotational_damping", w, &p.spring.rotational_damping);
  }
  if (v.hasMember("viscous")) {
    checkKeys(v["viscous"], root + "/viscous", {"damping", "rotational_damping"});
    getNumber(v["viscous"], "damping", root + "/viscous", &p.viscous_damping);
    getNumber(v["viscous"], "rotational_damping", root + "/viscous", &p.viscous_rotational_damping);
  }
  getNumber(v, "max_force", root, &p.max_force);
  getNumber(v, "max_torque", root, &p.max_torque);
  const std::string e = p.validate();
  // "`virtual_environment/x` must ..." -> the full parameter name.
  if (!e.empty()) throw std::runtime_error("`" + pnh.resolveName("") + "/" + e.substr(1));
  return p;
}

VirtualEnvironmentServer::VirtualEnvironmentServer(ros::NodeHandle nh, ros::NodeHandle pnh) {
  std::vector<double> hp;
  if (pnh.getParam("handle_point", hp)) {
    if (hp.size() != 3) fail(pnh.resolveName("handle_point"), "must be a list of 3 numbers (m, body frame)");
    handle_point_B_ = Eigen::Vector3d(hp[0], hp[1], hp[2]);
    if (!handle_point_B_.allFinite() || handle_point_B_.norm() > 2.0)
      fail(pnh.resolveName("handle_point"), "must be finite, within 2 m of the CoM");
  }
  pnh.param<std::string>("world_frame", world_frame_, world_frame_);
  pnh.param("warn_throttle_period", warn_period_, warn_period_);
  if (!(warn_period_ > 0.0 && warn_period_ <= 60.0)) fail(pnh.resolveName("warn_throttle_period"), "must be in (0, 60] s");
  env_.reset(new VirtualEnvironment(loadVirtualEnvironmentParams(pnh, "virtual_environment")));
  answered_.header.frame_id = world_frame_;

  wrench_pub_ = LockstepPublisher<geometry_msgs::WrenchStamped>(nh, topics::kHapticWrenchDesired, 10);
  odometry_sub_ = LockstepSubscriber::subscribe(
      nh, topics::kOdometry, 10, &VirtualEnvironmentServer::onOdometry, this, ros::TransportHints().tcpNoDelay());
  const VirtualEnvironmentParams& p = env_->params();
  ROS_INFO("virtual_environment: %zu wall(s), spring %s, viscous %.2f N s/m; handle point (%.3f, %.3f, "
           "%.3f) m body; publishing %s", p.walls.size(), p.spring_enabled ? "on" : "off", p.viscous_damping,
           handle_point_B_.x(), handle_point_B_.y(), handle_point_B_.z(), wrench_pub_.getTopic().c_str());
}

void VirtualEnvironmentServer::answer(const ros::Time& stamp, const Eigen::Vector3d& force_W,
                                      const Eigen::Vector3d& torque_W) {
  answered_.header.stamp = stamp;
  answered_.wrench.force = ros_conv::toVector3Msg(force_W);
  answered_.wrench.torque = ros_conv::toVector3Msg(torque_W);
  wrench_pub_.publish(answered_);
  have_answer_ = true;
  answered_stamp_ = stamp;
}

void VirtualEnvironmentServer::onOdometry(const nav_msgs::OdometryConstPtr& msg) {
  const ros::Time stamp = msg->header.stamp;
  if (have_answer_ && stamp == answered_stamp_) {  // republished state: the same answer again
    wrench_pub_.publish(answered_);
    return;
  }
  if (have_answer_ && stamp < answered_stamp_) return;  // old (the controller handles time jumps)
  const double dt = have_answer_ ? (stamp - answered_stamp_).toSec() : 0.0;
  Eigen::Vector3d p_W, v_B, omega_B;
  Eigen::Matrix3d R;
  std::string why;
  if (!ros_conv::fromOdometryMsg(*msg, &p_W, &R, &v_B, &omega_B, &why)) {
    // fromOdometryMsg names the field
  } else if (msg->header.frame_id != world_frame_) {
    why = "odometry header.frame_id '" + msg->header.frame_id + "' is not '" + world_frame_ + "'";
  } else {
    // The handle's pose and velocity (rigid body): p + R P, v + R (omega x P), omega_W = R omega.
    env_->setHandPose(p_W + R * handle_point_B_, Eigen::Quaterniond(R));
    env_->setHandVelocity(R * (v_B + omega_B.cross(handle_point_B_)), R * omega_B);
    if (!env_->update(dt)) why = env_->rejectReason();
  }
  if (!why.empty()) {
    ++rejected_;
    AERIAL_PHRI_WARN_THROTTLE(warn_period_, "virtual_environment: %s; answering a zero wrench (%lu rejected so far)",
                              why.c_str(), static_cast<unsigned long>(rejected_));
    answer(stamp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    return;
  }
  bool contact = false;
  for (bool c : env_->wallContact()) contact = contact || c;
  if (contact && !contact_logged_)
    ROS_INFO("virtual_environment: the handle touches a wall at t = %.3f s", stamp.toSec());
  contact_logged_ = contact;
  if (env_->saturated())
    AERIAL_PHRI_WARN_THROTTLE(warn_period_, "virtual_environment: wrench saturated at max_force %.2f N / "
                              "max_torque %.2f N m", env_->params().max_force, env_->params().max_torque);
  answer(stamp, env_->force_W(), env_->torque_W());
}

}  // namespace aerial_phri
