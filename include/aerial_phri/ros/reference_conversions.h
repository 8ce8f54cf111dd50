#pragma once
/**
 * @file reference_conversions.h
 * @brief reference/nominal and reference (trajectory_msgs/MultiDOFJointTrajectory, one point:
 *        pose, twist, accel, all in `world`; docs/conventions.md topic contract) <-> the core's
 *        TrajectoryPoint, and TrajectoryPoint -> the controllers' ControlReference.
 *
 * Jerk and snap (the geometric law's commanded rate needs them): MultiDOFJointTrajectoryPoint
 * has no field for them, so by this convention
 *   points[1].accelerations[0].linear = jerk_W (m/s^3, world),
 *   points[2].accelerations[0].linear = snap_W (m/s^4, world),
 * both points repeating points[0]'s pose and time_from_start, with zero velocities and zero
 * angular parts (so a consumer that reads the message as waypoints sees one pose, held); they
 * are sent only while jerk or snap is non-zero (during a move), so a hold is one point.
 * Only points[0] is the reference proper: a one-point message (any other publisher, a hand-made
 * `rostopic pub`) is valid and means zero jerk and snap; a point without accelerations also
 * means zero.
 */
#include <string>

#include <ros/time.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include "aerial_phri/control/control_reference.h"
#include "aerial_phri/control/control_types.h"
#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {

/// Reference message stamped `stamp`, header.frame_id = frame_id, joint "base_link";
/// points[0] is the reference (time_from_start = the timeline time point.t, s), points[1] and
/// points[2] carry its jerk and snap if either is non-zero (convention above).
trajectory_msgs::MultiDOFJointTrajectory toReferenceMsg(const TrajectoryPoint& point,
                                                        const ros::Time& stamp,
                                                        const std::string& frame_id = "world");

/**
 * Reads points[0] of a reference message. Returns false, and leaves *point untouched, if the
 * message is unusable; *error (if non-null) then names the field, e.g.
 * "reference.points[0].transforms[0].translation.y is not finite", "reference has 0 points",
 * "reference.points[0].transforms[0].rotation has norm 0",
 * "reference.points[1].accelerations[0].linear.x is not finite" (jerk). A quaternion of norm
 * within 1e-3 of 1 is normalised; missing velocities / accelerations, and missing jerk / snap
 * points, mean zero. frame_id must be empty or "world".
 */
bool fromReferenceMsg(const trajectory_msgs::MultiDOFJointTrajectory& msg, TrajectoryPoint* point,
                      std::string* error = nullptr);

// toControlReference (world-frame sample -> the laws' reference, body rates in the desired body
// frame: omega_B = R^T omega_W and, exactly, omega_dot_B = R^T omega_dot_W) is core:
// aerial_phri/control/control_reference.h, included here for the nodes and tests that use it.

}  // namespace aerial_phri
