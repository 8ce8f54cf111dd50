#pragma once
// Private helper of the quadrotor laws (not installed): what both do with the reference attitude.
#include <Eigen/Dense>

#include "aerial_phri/control/attitude_error.h"
#include "aerial_phri/control/control_types.h"

namespace aerial_phri {
namespace detail {

/// Least vertical share of the force direction used for the commanded attitude, as a fraction
/// of m g: a thrust demand near zero must not turn a tiny horizontal residual into a full tilt.
constexpr double kMinVerticalFraction = 0.3;

/// A quadrotor cannot hold a roll/pitch while holding position (the haptic-interface paper): only the heading of
/// R_ref is tracked. True if R_ref asks for a tilt the law will ignore.
inline bool asksForTilt(const Eigen::Matrix3d& R_ref) { return tiltAngle(R_ref) > 1e-3; }

/// Reference heading rate about world z, rad/s: the world-z part of R_ref omega_ref.
inline double headingRate(const ControlReference& r) { return (r.R_W_B * r.omega_B).z(); }

}  // namespace detail
}  // namespace aerial_phri
