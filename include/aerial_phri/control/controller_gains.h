#pragma once
/**
 * @file controller_gains.h
 * @brief Gains of every law, one struct per law, each with validate() naming the offending key.
 *
 * Gains are acceleration-level (per unit mass / per unit inertia), so one set suits any vehicle
 * of a class: a law multiplies by the model's mass m (kg) and inertia I (kg m^2) itself. Keys are
 * "<group>/<name>", values per axis (x, y, z) in the body or world frame as stated. The ROS node
 * reads the parameters under "<law>/" of config/<vehicle>_<law>.yaml into a GainMap and calls
 * fromMap(); the shipped YAML files document unit and range per key.
 */
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace aerial_phri {

/// "position/kp" -> {x, y, z}; a scalar key has one value.
using GainMap = std::map<std::string, std::vector<double>>;

/**
 * @brief cascaded_pid (quadrotor): position P -> velocity PID -> (thrust, tilt) -> attitude P ->
 *        body-rate PID, as the Crazyflie firmware's controller_pid / position_controller_pid.
 */
struct CascadedPidGains {
  static constexpr const char* kLaw = "cascaded_pid";
  Eigen::Vector3d position_kp{2.0, 2.0, 2.0};  ///< position/kp: velocity setpoint per m, 1/s, world
  Eigen::Vector3d velocity_max{1.0, 1.0, 1.0}; ///< position/v_max: velocity setpoint limit, m/s
  Eigen::Vector3d velocity_kp{6.0, 6.0, 6.0};  ///< velocity/kp: acceleration per m/s, 1/s
  Eigen::Vector3d velocity_ki{4.0, 4.0, 4.0};  ///< velocity/ki: 1/s^2
  Eigen::Vector3d velocity_kd{0.0, 0.0, 0.0};  ///< velocity/kd: dimensionless (on d(v)/dt)
  /// velocity/d_cutoff: first-order low-pass on the measured acceleration d(v)/dt the D term
  /// acts on, Hz (the firmware filters its D terms; a raw difference of noisy velocity at 500 Hz
  /// is 500x the velocity noise).
  double velocity_d_cutoff = 20.0;
  /// velocity/i_limit: |ki * integral|, m/s^2. z holds the thrust a model up to 30 % light needs:
  /// g (1/0.7 - 1) = 4.2 m/s^2.
  Eigen::Vector3d velocity_i_limit{3.0, 3.0, 6.0};
  double max_tilt = 0.4;                       ///< velocity/max_tilt: rad, (0, 1.2]
  Eigen::Vector3d attitude_kp{10.0, 10.0, 6.0}; ///< attitude/kp: rate setpoint per rad, 1/s
  Eigen::Vector3d rate_max{10.0, 10.0, 5.0};   ///< attitude/rate_max: rate setpoint limit, rad/s
  Eigen::Vector3d rate_kp{40.0, 40.0, 20.0};   ///< rate/kp: angular accel per rad/s, 1/s
  Eigen::Vector3d rate_ki{0.0, 0.0, 0.0};      ///< rate/ki: 1/s^2
  Eigen::Vector3d rate_kd{0.0, 0.0, 0.0};      ///< rate/kd: dimensionless
  double rate_d_cutoff = 50.0;                 ///< rate/d_cutoff: low-pass on the D term, Hz
  Eigen::Vector3d rate_i_limit{5.0, 5.0, 5.0}; ///< rate/i_limit: |ki * integral|, rad/s^2

  std::string validate() const;
  /// Overwrites the members present in values; unknown keys and wrong sizes are errors.
  std::string fromMap(const GainMap& values);
  /// Every key with its values (the inverse of fromMap).
  GainMap toMap() const;
};

/**
 * @brief geometric (quadrotor): Lee, Leok, McClamroch, CDC 2010, eq. 15-16 (+ a position
 *        integral). k_x = m * position/kp etc.
 */
struct GeometricGains {
  static constexpr const char* kLaw = "geometric";
  Eigen::Vector3d position_kp{6.0, 6.0, 6.0};  ///< position/kp: k_x / m, 1/s^2, world
  Eigen::Vector3d position_kd{4.0, 4.0, 4.0};  ///< position/kd: k_v / m, 1/s, world
  /// position/ki: 1/s^3, world. Lateral 2 (the integral runs always now, and 4 added a slow tail
  /// to 0.5 m steps with a model 10 % light: settled in 4.8 s), z 4 (takes up a mass error).
  Eigen::Vector3d position_ki{2.0, 2.0, 4.0};
  /// position/i_limit: |ki * integral|, m/s^2; z covers a model up to 30 % light (4.2 m/s^2).
  Eigen::Vector3d position_i_limit{3.0, 3.0, 6.0};
  /// position/i_band: integrand saturation, m: the integral always runs, on e_x clamped to
  /// +-i_band per axis, so a step winds it up by at most i_band m s per second while a constant
  /// model error of any size is still removed. (It used to be a conditional band -- integrate
  /// only where |e_x| < i_band -- which a 10 % model error's 0.18 m offset never entered.)
  Eigen::Vector3d position_i_band{0.1, 0.1, 0.1};
  /// position/i_v_band: the integral advances only on axes with |e_v| < i_v_band, m/s: a
  /// steady offset (model error, constant force) has e_v ~ 0 and is integrated; a step's
  /// transient, flown at speed, mostly is not (0.5 m steps overshoot <= 4.5 %, 16 % without it).
  Eigen::Vector3d position_i_v_band{0.05, 0.05, 0.05};
  double max_tilt = 0.4;                        ///< position/max_tilt: rad, (0, 1.2]
  Eigen::Vector3d attitude_kp{150.0, 150.0, 40.0}; ///< attitude/kp: k_R / I, 1/s^2, body
  Eigen::Vector3d attitude_kd{25.0, 25.0, 12.0};   ///< attitude/kd: k_Omega / I, 1/s, body

  std::string validate() const;
  std::string fromMap(const GainMap& values);
  /// Every key with its values (the inverse of fromMap).
  GainMap toMap() const;
};

/**
 * @brief feedback_linearization (fully actuated): Rajappa's thesis §5.3. Outer loops
 *        a_c = a_d - kd e_v - kp e_p - ki int e_p and alpha_c = omega_dot_d - kd e_omega - kp e_R
 *        - ki int e_R, then exact inversion with J (Rajappa's thesis eq. 6.6-6.7).
 *        Rajappa's thesis Table 5.2: K_p1 (kd) = diag(8, 8, 5), K_p2 (kp) = diag(10, 10, 10),
 *        K_p3 (ki) = diag(1, 1, 2), K_R1 (kd) = diag(14, 16, 12), K_R2 (kp) = diag(30, 37, 20),
 *        K_R3 (ki) = diag(4, 8, 5). The defaults here are the shipped (faster) gains.
 */
struct FeedbackLinearizationGains {
  static constexpr const char* kLaw = "feedback_linearization";
  Eigen::Vector3d position_kp{36.0, 36.0, 36.0};  ///< position/kp: 1/s^2, world
  Eigen::Vector3d position_kd{12.0, 12.0, 12.0};  ///< position/kd: 1/s, world
  Eigen::Vector3d position_ki{20.0, 20.0, 20.0};  ///< position/ki: 1/s^3, world
  /// position/i_limit: |ki * int|, m/s^2; z covers a model up to 30 % light (4.2 m/s^2).
  Eigen::Vector3d position_i_limit{3.0, 3.0, 6.0};
  /// position/v_max: bound on the velocity setpoint v_d - (kp / kd) e_p, m/s, world (the vector
  /// is scaled, keeping its direction), as PX4's PositionControl: a far reference is flown at
  /// this speed instead of at full lateral authority.
  Eigen::Vector3d position_v_max{1.0, 1.0, 1.0};
  /// position/a_max: bound on the commanded acceleration a_c (feedforward included, gravity
  /// excluded), m/s^2, world, scaled keeping its direction; the position integral holds while
  /// either bound is active.
  Eigen::Vector3d position_a_max{1.5, 1.5, 8.0};
  Eigen::Vector3d attitude_kp{49.0, 49.0, 36.0};   ///< attitude/kp: 1/s^2, body
  Eigen::Vector3d attitude_kd{14.0, 14.0, 12.0};   ///< attitude/kd: 1/s, body
  Eigen::Vector3d attitude_ki{10.0, 10.0, 5.0};    ///< attitude/ki: 1/s^3, body
  Eigen::Vector3d attitude_i_limit{10.0, 10.0, 10.0};  ///< attitude/i_limit: rad/s^2
  /// attitude/i_band: the attitude integral advances only on axes with |e_R| < i_band
  /// (dimensionless, ~rad): an attitude step does not wind it up.
  Eigen::Vector3d attitude_i_band{0.05, 0.05, 0.05};
  /// attitude/alpha_max: bound on the commanded angular acceleration, rad/s^2, body (the vector
  /// is scaled, keeping its direction). Keeps an attitude step from taking the rotor range the
  /// force needs to hold position (a tilted hexarotor's lateral margin is small). Applies while
  /// the attitude reference moves (attitude_acceleration_bound.h).
  Eigen::Vector3d attitude_alpha_max{3.0, 3.0, 2.0};
  /// attitude/alpha_max_hold: the same bound in an attitude hold, rad/s^2, >= alpha_max: wide, so
  /// the law rejects an applied torque with the rotors' authority rather than I * alpha_max.
  Eigen::Vector3d attitude_alpha_max_hold{20.0, 20.0, 15.0};

  /// Rajappa's thesis Table 5.2 as published (the config hexarotor_tilted_table52_*.yaml).
  static FeedbackLinearizationGains table52();
  std::string validate() const;
  std::string fromMap(const GainMap& values);
  /// Every key with its values (the inverse of fromMap).
  GainMap toMap() const;
};

/**
 * @brief super_twisting (fully actuated): adaptive super-twisting sliding mode per DoF on
 *        s = e_v + lambda e_p (world) and s = e_omega + lambda e_R (body), Shtessel, Taleb, Plestan,
 *        Automatica 2012, eq. 4 and 8 (gain law), as applied by Rajappa, Masone, Buelthoff,
 *        Stegagno, ICRA 2016 (Rajappa's thesis ch. 4 and 6), on top of the same exact linearisation.
 *        v = -k1 |s|^1/2 sign(s) + z, dz/dt = -k2 sign(s), k2 = 2 epsilon k1 (departures from
 *        the paper are listed in super_twisting_controller.cpp).
 */
struct SuperTwistingGains {
  static constexpr const char* kLaw = "super_twisting";
  Eigen::Vector3d position_lambda{6.0, 6.0, 6.0};  ///< position/lambda: surface slope, 1/s
  Eigen::Vector3d position_kp{6.0, 6.0, 6.0};      ///< position/kp: linear term on s, 1/s
  Eigen::Vector3d position_k1_init{2.0, 2.0, 2.0}; ///< position/k1_init: (m/s)^1/2 / s
  Eigen::Vector3d position_k1_min{0.5, 0.5, 0.5};  ///< position/k1_min
  Eigen::Vector3d position_k1_max{30.0, 30.0, 30.0};  ///< position/k1_max
  Eigen::Vector3d position_omega{20.0, 20.0, 20.0}; ///< position/omega: adaptation rate omega_1
  Eigen::Vector3d position_gamma{4.0, 4.0, 4.0};    ///< position/gamma: gamma_1
  Eigen::Vector3d position_epsilon{1.0, 1.0, 1.0};  ///< position/epsilon: k2 = 2 epsilon k1
  Eigen::Vector3d position_mu{0.02, 0.02, 0.02};    ///< position/mu: boundary layer on |s|, m/s
  /// position/v_max, position/a_max: outer-loop saturation as FeedbackLinearizationGains (the
  /// velocity setpoint here is v_d - lambda e_p); the position channels' adaptation holds while
  /// a_max clips.
  Eigen::Vector3d position_v_max{1.0, 1.0, 1.0};
  Eigen::Vector3d position_a_max{1.5, 1.5, 8.0};
  Eigen::Vector3d attitude_lambda{7.0, 7.0, 6.0};
  Eigen::Vector3d attitude_kp{7.0, 7.0, 6.0};
  // Attitude channels: smaller, slower-adapting gains than position -- the rotor lag (0.03 s)
  // and the one-period delay make a large k1 on the attitude loop chatter into a limit cycle.
  Eigen::Vector3d attitude_k1_init{0.5, 0.5, 0.5};  ///< attitude/k1_init: rad^1/2/s^3/2
  Eigen::Vector3d attitude_k1_min{0.1, 0.1, 0.1};   ///< attitude/k1_min
  Eigen::Vector3d attitude_k1_max{3.0, 3.0, 3.0};   ///< attitude/k1_max
  Eigen::Vector3d attitude_omega{2.0, 2.0, 2.0};    ///< attitude/omega: omega_1
  Eigen::Vector3d attitude_gamma{2.0, 2.0, 2.0};    ///< attitude/gamma: gamma_1
  Eigen::Vector3d attitude_epsilon{0.5, 0.5, 0.5};  ///< attitude/epsilon: k2 = 2 epsilon k1
  Eigen::Vector3d attitude_mu{0.05, 0.05, 0.05};    ///< attitude/mu: rad/s
  Eigen::Vector3d attitude_alpha_max{3.0, 3.0, 2.0};  ///< attitude/alpha_max: rad/s^2 (as FL)
  Eigen::Vector3d attitude_alpha_max_hold{20.0, 20.0, 15.0};  ///< attitude/alpha_max_hold (as FL)

  std::string validate() const;
  std::string fromMap(const GainMap& values);
  /// Every key with its values (the inverse of fromMap).
  GainMap toMap() const;
};

}  // namespace aerial_phri
