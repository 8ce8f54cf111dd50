#pragma once
/**
 * @file admittance_params.h
 * @brief Parameters of the admittance shaper (config/<vehicle>_admittance.yaml, key prefix
 *        `admittance/`), checked by validate() with the key named.
 *
 * Six axes in this order: x, y, z (translation, world frame, m) then roll, pitch, yaw (rotation
 * about the axes of the shaped body frame, rad). Per axis M e'' + D e' + K e = w, with w the
 * estimated force in world (N) or the estimated body torque (N m).
 */
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace aerial_phri {

struct AdmittanceParams {
  using Vector6d = Eigen::Matrix<double, 6, 1>;

  /// admittance/mass: M, kg (x, y, z) and kg m^2 (roll, pitch, yaw), > 0.
  Vector6d mass = (Vector6d() << 2.0, 2.0, 2.0, 0.05, 0.05, 0.05).finished();
  /// admittance/stiffness: K, N/m and N m/rad, >= 0 (0: a pure damper, no return on release).
  Vector6d stiffness = (Vector6d() << 30.0, 30.0, 30.0, 2.0, 2.0, 2.0).finished();
  /// admittance/damping: D, N s/m and N m s/rad, >= 0. Default critically damped,
  /// D = 2 sqrt(K M) (see setDampingRatio; a YAML may give `damping_ratio` instead).
  Vector6d damping = (Vector6d() << 2 * std::sqrt(60.0), 2 * std::sqrt(60.0), 2 * std::sqrt(60.0),
                      2 * std::sqrt(0.1), 2 * std::sqrt(0.1), 2 * std::sqrt(0.1)).finished();
  /// admittance/force_deadband: |force_W| below this is no push (estimation noise, the residual
  /// after the tare), N, >= 0. Above it the force passes unchanged, so F/K holds.
  double force_deadband = 0.3;
  /// admittance/torque_deadband: the same for |torque_B|, N m, >= 0.
  double torque_deadband = 0.03;
  /// admittance/max_displacement: |e| per axis, m and rad, > 0 (rotation <= pi/2). The state is
  /// clamped there and its velocity towards the limit zeroed: saturation without windup.
  Vector6d max_displacement = (Vector6d() << 0.5, 0.5, 0.3, 0.25, 0.25, 1.0).finished();
  /// admittance/max_velocity: |e'| per axis, m/s and rad/s, > 0.
  Vector6d max_velocity = (Vector6d() << 1.0, 1.0, 0.5, 1.0, 1.0, 1.5).finished();
  /// admittance/max_force: a |force| above this is absurd (a broken estimate), rejected, N, > 0.
  double max_force = 50.0;
  /// admittance/max_torque: the same for |torque|, N m, > 0.
  double max_torque = 10.0;
  /// false (underactuated vehicles): only x, y, z and yaw are shaped; roll and pitch torques
  /// are ignored. The node sets it from the URDF (fully actuated iff rank [F; H] = 6).
  bool shape_roll_pitch = true;

  /// Empty if valid, else e.g. "`admittance/mass[2]` must be > 0, got 0".
  std::string validate() const;

  /// D_i = 2 zeta_i sqrt(K_i M_i) for the current mass and stiffness.
  void setDampingRatio(const Vector6d& zeta);
  /// zeta_i = D_i / (2 sqrt(K_i M_i)) (infinite where K_i = 0).
  Vector6d dampingRatio() const;

  /**
   * Overwrites the members present in `values` (keys without the `admittance/` prefix: mass,
   * stiffness, damping, damping_ratio (applied after mass and stiffness; not with damping),
   * force_deadband, torque_deadband, max_displacement, max_velocity, max_force, max_torque).
   * Returns an error naming the key for unknown keys or wrong lengths, else "".
   */
  std::string fromMap(const std::map<std::string, std::vector<double>>& values);

  /// The member behind YAML key `key` (mass, damping, stiffness, force_deadband, ...) at `index`
  /// (0 for a scalar); nullptr for an unknown key or index. For live tuning (live_tuning.h).
  double* member(const std::string& key, int index);
};

}  // namespace aerial_phri
