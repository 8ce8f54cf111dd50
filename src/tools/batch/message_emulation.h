#pragma once
/**
 * @file message_emulation.h
 * @brief What a ROS message hop does to the numbers, without ROS: the batch runner reproduces the
 *        lockstep ROS run bit for bit, so every value a node reads from a message must go through
 *        the same arithmetic here as in src/ros/conversions.cpp and src/ros/reference_conversions.cpp
 *        (which cannot be linked: they include message headers).
 *
 *  - ros::Duration::toSec() is sec + 1e-9 nsec (nsec in [0, 1e9)): every dt a node computes
 *    from two stamps is that, never 1e-9 * ns.
 *  - A reference (MultiDOFJointTrajectory) carries the attitude as a quaternion: the reader gets
 *    Quaterniond(R).normalized().toRotationMatrix(), not R; time_from_start is rounded to ns.
 *  - Odometry carries the (noisy) quaternion; every reader normalises it again.
 * Keep this file in step with those two .cpp files (the reproduction rostest
 * test/ros/batch/batch_reproduces_ros.test fails when they drift apart).
 */
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "aerial_phri/control/control_types.h"
#include "aerial_phri/lockstep/stamp.h"
#include "aerial_phri/sim/sensor_noise.h"
#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {
namespace batch {

using lockstep::durationRoundTrip;  // aerial_phri/lockstep/stamp.h: the nodes' own
using lockstep::durationSec;

/// toReferenceMsg() then fromReferenceMsg(): false where the reader would reject the message.
inline bool referenceRoundTrip(const TrajectoryPoint& in, TrajectoryPoint* out) {
  if (!in.p_W.allFinite() || !in.v_W.allFinite() || !in.omega_W.allFinite() || !in.a_W.allFinite() ||
      !in.omega_dot_W.allFinite() || !in.jerk_W.allFinite() || !in.snap_W.allFinite())
    return false;
  const Eigen::Quaterniond q_sent(in.R_W_B);
  const Eigen::Quaterniond q(q_sent.w(), q_sent.x(), q_sent.y(), q_sent.z());
  if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-3) return false;
  TrajectoryPoint o;
  o.v_W = in.v_W;
  o.omega_W = in.omega_W;
  o.a_W = in.a_W;
  o.omega_dot_W = in.omega_dot_W;
  o.jerk_W = in.jerk_W;  // sent in points[1] only when non-zero: the same values either way
  o.snap_W = in.snap_W;
  o.t = durationRoundTrip(std::max(0.0, in.t));
  o.p_W = in.p_W;
  o.R_W_B = q.normalized().toRotationMatrix();
  *out = o;
  return true;
}

/// The pose and body twist every odometry reader gets (ros_conv::fromOdometryMsg): false for a
/// message it would reject (non-finite, |q| not within 1e-2 of 1).
inline bool readOdometry(const sim::SensorReading& r, Eigen::Vector3d* p_W, Eigen::Matrix3d* R_W_B,
                         Eigen::Vector3d* v_B, Eigen::Vector3d* omega_B) {
  const Eigen::Quaterniond q(r.q_W_B.w(), r.q_W_B.x(), r.q_W_B.y(), r.q_W_B.z());
  if (!r.p_W.allFinite() || !q.coeffs().allFinite() || !r.v_B.allFinite() || !r.omega_B.allFinite())
    return false;
  if (std::abs(q.norm() - 1.0) > 1e-2) return false;
  *p_W = r.p_W;
  *R_W_B = q.normalized().toRotationMatrix();
  *v_B = r.v_B;
  *omega_B = r.omega_B;
  return true;
}

}  // namespace batch
}  // namespace aerial_phri
