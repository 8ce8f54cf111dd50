#include "aerial_phri/ros/reference_conversions.h"

#include <cmath>

namespace aerial_phri {

namespace {

bool finiteVec(const geometry_msgs::Vector3& v, const std::string& name, std::string* error) {
  const char* axes[3] = {"x", "y", "z"};
  const double c[3] = {v.x, v.y, v.z};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c[i])) {
      if (error) *error = name + "." + axes[i] + " is not finite";
      return false;
    }
  }
  return true;
}

Eigen::Vector3d toEigen(const geometry_msgs::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

}  // namespace

trajectory_msgs::MultiDOFJointTrajectory toReferenceMsg(const TrajectoryPoint& point,
                                                        const ros::Time& stamp,
                                                        const std::string& frame_id) {
  trajectory_msgs::MultiDOFJointTrajectory msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame_id;
  msg.joint_names.push_back("base_link");
  trajectory_msgs::MultiDOFJointTrajectoryPoint p;
  geometry_msgs::Transform tf;
  tf.translation = toVector3(point.p_W);
  const Eigen::Quaterniond q(point.R_W_B);
  tf.rotation.w = q.w();
  tf.rotation.x = q.x();
  tf.rotation.y = q.y();
  tf.rotation.z = q.z();
  p.transforms.push_back(tf);
  geometry_msgs::Twist vel, acc;
  vel.linear = toVector3(point.v_W);
  vel.angular = toVector3(point.omega_W);
  acc.linear = toVector3(point.a_W);
  acc.angular = toVector3(point.omega_dot_W);
  p.velocities.push_back(vel);
  p.accelerations.push_back(acc);
  p.time_from_start = ros::Duration(std::max(0.0, point.t));
  msg.points.push_back(p);
  // Jerk and snap in points[1], points[2] (convention in the header): same pose and time, zero
  // velocities, the quantity in accelerations[0].linear. Only when either is non-zero: a hold
  // (most of the time) stays a one-point message, as small as before.
  if (point.jerk_W.isZero(0.0) && point.snap_W.isZero(0.0)) return msg;
  for (const Eigen::Vector3d* d : {&point.jerk_W, &point.snap_W}) {
    trajectory_msgs::MultiDOFJointTrajectoryPoint q;
    q.transforms.push_back(tf);
    q.velocities.push_back(geometry_msgs::Twist());
    geometry_msgs::Twist dd;
    dd.linear = toVector3(*d);
    q.accelerations.push_back(dd);
    q.time_from_start = p.time_from_start;
    msg.points.push_back(q);
  }
  return msg;
}

bool fromReferenceMsg(const trajectory_msgs::MultiDOFJointTrajectory& msg, TrajectoryPoint* point,
                      std::string* error) {
  if (!msg.header.frame_id.empty() && msg.header.frame_id != "world") {
    if (error) *error = "reference.header.frame_id must be `world`, got `" + msg.header.frame_id + "`";
    return false;
  }
  if (msg.points.empty()) {
    if (error) *error = "reference has 0 points";
    return false;
  }
  const auto& p = msg.points[0];
  if (p.transforms.empty()) {
    if (error) *error = "reference.points[0].transforms is empty";
    return false;
  }
  const std::string base = "reference.points[0].";
  const auto& tf = p.transforms[0];
  if (!finiteVec(tf.translation, base + "transforms[0].translation", error)) return false;
  const double qc[4] = {tf.rotation.w, tf.rotation.x, tf.rotation.y, tf.rotation.z};
  const char* qn[4] = {"w", "x", "y", "z"};
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(qc[i])) {
      if (error) *error = base + "transforms[0].rotation." + qn[i] + " is not finite";
      return false;
    }
  }
  Eigen::Quaterniond q(qc[0], qc[1], qc[2], qc[3]);
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    if (error) *error = base + "transforms[0].rotation has norm " + std::to_string(q.norm()) + ", need 1";
    return false;
  }
  TrajectoryPoint out;
  if (!p.velocities.empty()) {
    if (!finiteVec(p.velocities[0].linear, base + "velocities[0].linear", error)) return false;
    if (!finiteVec(p.velocities[0].angular, base + "velocities[0].angular", error)) return false;
    out.v_W = toEigen(p.velocities[0].linear);
    out.omega_W = toEigen(p.velocities[0].angular);
  }
  if (!p.accelerations.empty()) {
    if (!finiteVec(p.accelerations[0].linear, base + "accelerations[0].linear", error)) return false;
    if (!finiteVec(p.accelerations[0].angular, base + "accelerations[0].angular", error)) return false;
    out.a_W = toEigen(p.accelerations[0].linear);
    out.omega_dot_W = toEigen(p.accelerations[0].angular);
  }
  // Jerk and snap (points[1], points[2]; absent = zero).
  Eigen::Vector3d* higher[2] = {&out.jerk_W, &out.snap_W};
  for (size_t k = 1; k < 3 && k < msg.points.size(); ++k) {
    const auto& q = msg.points[k];
    if (q.accelerations.empty()) continue;
    const std::string name = "reference.points[" + std::to_string(k) + "].accelerations[0].linear";
    if (!finiteVec(q.accelerations[0].linear, name, error)) return false;
    *higher[k - 1] = toEigen(q.accelerations[0].linear);
  }
  out.t = p.time_from_start.toSec();
  out.p_W = toEigen(tf.translation);
  out.R_W_B = q.normalized().toRotationMatrix();
  *point = out;
  return true;
}

}  // namespace aerial_phri
