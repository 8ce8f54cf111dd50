#pragma once
/**
 * @file so3.h
 * @brief Rotation helpers written once for the whole stack: hat/vee, SO(3) log and
 *        exp, Z-Y-X Euler extraction with our own atan2 code, angle wrapping.
 *
 * Convention (docs/conventions.md): R_W_B maps body (FLU) coordinates to world (ENU)
 * coordinates. Z-Y-X Euler angles (yaw psi, pitch theta, roll phi) satisfy
 * R_W_B = Rz(psi) * Ry(theta) * Rx(phi). Angles in rad.
 */
#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace aerial_phri {

/// Standard gravity used everywhere unless a world overrides it, m/s^2 (Rajappa's thesis Table 5.2).
constexpr double kGravity = 9.81;

/// [v]x: the skew-symmetric matrix with hat(a) * b == a.cross(b).
Eigen::Matrix3d hat(const Eigen::Vector3d& v);

/// Inverse of hat() for a skew-symmetric matrix (the skew part of any matrix).
Eigen::Vector3d vee(const Eigen::Matrix3d& S);

/// Rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix: log(R)^vee.
Eigen::Vector3d logSO3(const Eigen::Matrix3d& R);

/// Rotation matrix of a rotation vector: exp(hat(phi)).
Eigen::Matrix3d expSO3(const Eigen::Vector3d& phi);

/// Z-Y-X Euler angles as (roll phi, pitch theta, yaw psi), rad; pitch in [-pi/2, pi/2].
/// Eigen's eulerAngles(2,1,0) returns other branches; this does not.
Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& R_W_B);

/// R_W_B = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotationFromRollPitchYaw(double roll, double pitch, double yaw);

/// Wraps an angle to (-pi, pi].
double wrapAngle(double a);

/// Geodesic attitude error angle ||log(R_ref^T R)||, rad in [0, pi].
double geodesicAngle(const Eigen::Matrix3d& R_ref, const Eigen::Matrix3d& R);

/// Re-orthonormalises an almost-rotation matrix (polar projection via quaternion).
Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& R);

}  // namespace aerial_phri
