#pragma once
/**
 * @file virtual_environment_settings.h
 * @brief The virtual environment server's settings (the `virtual_environment` node's private
 *        parameters: config/<vehicle>_haptic_<env>.yaml plus the launch's handle_point), read by
 *        one function from any ParamSource, so the node and the batch runner cannot disagree on a
 *        key or a default.
 *
 * Keys: handle_point [x, y, z] (m, body, from the CoM: the controller's ~haptic_handle_point and
 * the simulator's hand/handle_point; default 0, finite, within 2 m), world_frame (default world:
 * the frame odometry must be in and the answer is in), warn_throttle_period (s wall, (0, 60],
 * default 1), virtual_environment (required) = {walls: [{point, normal, stiffness, damping}],
 * spring: {anchor_position, anchor_rpy, stiffness, damping, rotational_stiffness,
 * rotational_damping}, viscous: {damping, rotational_damping}, max_force, max_torque}
 * (interaction/virtual_environment_params.h). An unknown key below virtual_environment is refused
 * (a typo must not silently do nothing).
 */
#include <string>

#include <Eigen/Core>

#include "aerial_phri/common/param_source.h"
#include "aerial_phri/interaction/virtual_environment_params.h"

namespace aerial_phri {
namespace lockstep {

struct VirtualEnvironmentSettings {
  Eigen::Vector3d handle_point_B = Eigen::Vector3d::Zero();  ///< m, body frame, from the CoM
  std::string world_frame = "world";
  double warn_throttle_period = 1.0;  ///< s wall
  VirtualEnvironmentParams environment;
};

/// Reads every key above; throws std::runtime_error naming the parameter in full
/// ("parameter `/hex/virtual_environment/virtual_environment/walls[0]/stiffness` must be a
/// number" for a ROS namespace, "<file>: `virtual_environment/walls[0]/stiffness` ..." for files).
VirtualEnvironmentSettings readVirtualEnvironmentSettings(const ParamSource& src);

/// The environment part alone, from the value at `key` of src (the controller's haptic check
/// reads the same dictionary); throws as above.
VirtualEnvironmentParams readVirtualEnvironmentParams(const ParamSource& src, const std::string& key);

}  // namespace lockstep
}  // namespace aerial_phri
