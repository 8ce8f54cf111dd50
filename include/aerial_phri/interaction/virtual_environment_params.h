#pragma once
/**
 * @file virtual_environment_params.h
 * @brief Parameters of the virtual environment of the flying haptic interface (config/
 *        *haptic*.yaml, key prefix `virtual_environment/`), checked by validate() with the key
 *        named. Every quantity is in the world frame, SI units, rad.
 *
 * The environment is a sum of effects acting on the hand (the handle point): any number of
 * one-sided walls, at most one 6-DoF spring to an anchor pose, and a viscous field.
 */
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aerial_phri {

/// A one-sided virtual wall: the half-space behind the plane (point_W, normal_W) is solid.
struct VirtualWallParams {
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< m, a point on the plane
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitX();  ///< unit vector into free space (normalised by validate's caller)
  double stiffness = 200.0;  ///< N/m, >= 0
  double damping = 0.0;      ///< N s/m, >= 0 (acts only while in contact, never pulls)
};

/// A 6-DoF spring-damper from the hand to an anchor pose.
struct VirtualSpringParams {
  Eigen::Vector3d anchor_position_W = Eigen::Vector3d::Zero();  ///< m
  Eigen::Quaterniond anchor_orientation_W = Eigen::Quaterniond::Identity();  ///< unit
  double stiffness = 0.0;             ///< N/m, >= 0
  double damping = 0.0;               ///< N s/m, >= 0
  double rotational_stiffness = 0.0;  ///< N m/rad, >= 0 (on log(R_anchor R_hand^T))
  double rotational_damping = 0.0;    ///< N m s/rad, >= 0
};

struct VirtualEnvironmentParams {
  std::vector<VirtualWallParams> walls;  ///< virtual_environment/walls
  bool spring_enabled = false;           ///< virtual_environment/spring present
  VirtualSpringParams spring;            ///< virtual_environment/spring
  double viscous_damping = 0.0;          ///< virtual_environment/viscous/damping, N s/m, >= 0
  double viscous_rotational_damping = 0.0;  ///< .../viscous/rotational_damping, N m s/rad, >= 0
  /// virtual_environment/max_force, max_torque: the rendered wrench saturates here (the hand
  /// and the vehicle have limits; a deep penetration must not ask for more), N / N m, > 0.
  double max_force = 20.0;
  double max_torque = 2.0;

  /// Empty if valid, else e.g. "`virtual_environment/walls[0]/stiffness` must be >= 0, got -1".
  /// Wall normals must have a norm in [0.5, 2] (they are normalised), the anchor orientation a
  /// norm within 0.1 of 1.
  std::string validate() const;
};

}  // namespace aerial_phri
