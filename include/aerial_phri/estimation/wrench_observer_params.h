#pragma once
/**
 * @file wrench_observer_params.h
 * @brief Settings of the wrench observer (config/<vehicle>_observer.yaml, loaded as the
 *        observer's private ROS parameters with the same names). Physical quantities come from
 *        the vehicle description, never from here.
 */
#include <string>

#include "aerial_phri/model/allocation_matrix.h"

namespace aerial_phri {

/// When and how the constant bias of a model error (false "push") is measured and removed; the
/// guards ("steady") are explained in bias_tare.h.
struct TareParams {
  /// Tare once, automatically, after the vehicle has hovered steadily (conditions below) for
  /// hold_time; the `tare` service tares again when steady, `tare/force` at any time.
  bool automatic = true;
  double min_altitude = 0.3;  ///< m above the ground reference (where the rotors last did not carry the vehicle), > 0
  /// Airborne: thrust along world z >= this share of the model's weight, in (0, 1].
  double min_thrust_share = 0.5;
  double max_speed = 0.05;    ///< |v|, m/s, > 0
  double max_rate = 0.05;     ///< |omega|, rad/s, > 0
  /// The raw estimate is "not changing": newer-half mean - older-half mean over the last window,
  /// any axis, below these (N; N m), > 0. Set well above the noise (several sigma of that
  /// difference) and below a push's step.
  double max_change_force = 0.1;
  double max_change_torque = 0.02;
  /// Once tared, a requested tare is refused while the tared estimate is at least this (N; N m,
  /// > 0): a push in progress (the admittance's deadband is the natural value).
  double max_push_force = 0.3;
  double max_push_torque = 0.03;
  double hold_time = 5.0;     ///< s of steady hover before averaging, >= 5 time constants
  double window = 1.0;        ///< s the raw estimate is averaged over, > 0
  /// Frame the force bias is held in: "world" (a model mass error is a weight error, fixed in
  /// world: it stays right when the vehicle later tilts) or "body" (errors that turn with the
  /// vehicle, e.g. a thrust-coefficient error). The torque bias is always held in the body frame.
  std::string force_frame = "world";
  /// Frame the force residual is filtered in: "" (the same as force_frame, the default),
  /// "world" or "body". A quadrotor's model-mass error is -(1 - scale) x its specific force, which
  /// follows the thrust (body z) through every manoeuvre: filtered in world, the filter's lag under
  /// fast rotation turns that 0.1 m g into a lateral estimate, which disturbance feedback's lead
  /// closes into a loop (the Crazyflie's Table 7 impulse +40 % instead of -29 %). Held in world
  /// (steady hover, pushed or tilted, where the error is world-vertical) and filtered in body is
  /// then the better pair for a quadrotor; a fully-actuated vehicle hovers tilted, where a body
  /// filter invents a force (0.33 N at 0.2 rad roll on the hexarotor): world/world.
  std::string residual_frame;
  /// The frame the residual is filtered in, resolved ("world" or "body").
  const std::string& residualFrame() const { return residual_frame.empty() ? force_frame : residual_frame; }
};

struct WrenchObserverParams {
  std::string mode = "momentum";  ///< "momentum" | "acceleration"
  /// Momentum observer gain K per axis (fx fy fz tx ty tz; the force axes are those of
  /// tare.force_frame, world by default, the torque axes body), rad/s, in (0, 1000].
  Vector6d momentum_gain = (Vector6d() << 1, 1, 1, 5, 5, 5).finished();
  /// Acceleration estimator cut-off per axis (fx fy fz in tare.force_frame, tx ty tz body), Hz, in (0, 100].
  Vector6d acceleration_cutoff_hz = (Vector6d() << 0.5, 0.5, 0.5, 1, 1, 1).finished();
  TareParams tare;

  /// Time constant (s) of the slowest axis of the selected mode.
  double slowestTimeConstant() const;

  /// Empty if valid, else one line naming the parameter, e.g.
  /// "`momentum/gain[2]` must be in (0, 1000] rad/s, got -1".
  std::string validate() const;

  /// The live member behind key `key` ("momentum/gain", "acceleration/cutoff_hz") at `index`;
  /// nullptr otherwise. For live tuning (live_tuning.h).
  double* member(const std::string& key, int index) {
    if (index < 0 || index >= 6) return nullptr;
    if (key == "momentum/gain") return &momentum_gain(index);
    if (key == "acceleration/cutoff_hz") return &acceleration_cutoff_hz(index);
    return nullptr;
  }
};

}  // namespace aerial_phri
