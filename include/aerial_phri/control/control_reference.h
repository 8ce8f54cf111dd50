#pragma once
/**
 * @file control_reference.h
 * @brief The laws' reference from a world-frame trajectory sample: angular rate and acceleration
 *        turned into the desired body frame (the laws track omega_B, the generators give omega_W).
 *        One definition for the controller participant, the ROS conversions and the tests.
 */
#include "aerial_phri/control/control_types.h"
#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {

inline ControlReference toControlReference(const TrajectoryPoint& point) {
  ControlReference ref;
  ref.p_W = point.p_W;
  ref.v_W = point.v_W;
  ref.a_W = point.a_W;
  ref.jerk_W = point.jerk_W;
  ref.snap_W = point.snap_W;
  ref.R_W_B = point.R_W_B;
  ref.omega_B = point.R_W_B.transpose() * point.omega_W;
  ref.omega_dot_B = point.R_W_B.transpose() * point.omega_dot_W;
  return ref;
}

}  // namespace aerial_phri
