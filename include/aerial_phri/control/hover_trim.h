#pragma once
/**
 * @file hover_trim.h
 * @brief The hover thrust and trim torque a multirotor needs in steady flight, learnt in flight
 *        from what its rotors held: what a blind failsafe (no odometry, no IMU) commands open loop.
 *
 * The trim torque balances what the model misses (a centre-of-mass offset, unequal rotors). It is
 * a first-order low-pass (time constant T) of the torque the rotors held, each value weighted by
 * the time it was held (zero-order hold: alpha = 1 - exp(-dt / T) with dt the interval it acted
 * over, not the one before it). Same for the hover thrust (body z).
 *
 * Why the weighting matters: a controller starved of CPU answers after irregular gaps, and the
 * answer after a long gap is a large correction. Weighted by the gap before it (what this
 * replaces) that correction counts as if it had been held for the whole gap. In the core's
 * starved-controller test (noisy states, 78 Hz of irregular answers instead of 500 Hz) that made
 * the trim error 0.0028 N m (mean of 40 flights) against 0.0016 N m with this weighting.
 *
 * Not done, and why: subtracting the change of the body's angular momentum over each interval
 * (Euler's equation, J d(omega)/dt) would make the average exact in theory, but the gyro noise
 * and the rotors' own angular momentum (not in the model) made it worse in that test: 0.0009 N m
 * against 0.0004 N m for a regular 500 Hz loop.
 *
 * Use: update(dt) at each state (it closes the interval since the previous one and consumes the
 * held wrench), then hold(...) with what the rotors hold from this state on. An interval whose
 * wrench was not held with valid = true (clipped, not armed, no answer) is skipped.
 * Pure C++/Eigen. Units SI: N, N m, s; body frame (FLU).
 */
#include <Eigen/Dense>

namespace aerial_phri {

class HoverTrim {
 public:
  /// time_constant: T of the low-pass (s, > 0).
  explicit HoverTrim(double time_constant = 1.0);

  /// Closes the interval of length dt (s) that ends now: a sample if a valid wrench was held over
  /// it. The held wrench is consumed.
  void update(double dt);
  /// What the rotors hold from now on: body-z force (N) and torque (N m, body). valid false: not
  /// a hover sample (clipped, descending, ...).
  void hold(double thrust, const Eigen::Vector3d& torque_B, bool valid);

  bool learnt() const { return learnt_; }                        ///< at least one sample
  double thrust() const { return thrust_; }                      ///< N, body z; 0 before learnt()
  const Eigen::Vector3d& torque_B() const { return torque_B_; }  ///< N m, body; zero before learnt()

 private:
  double T_;
  bool learnt_ = false, held_valid_ = false;
  double thrust_ = 0.0, held_thrust_ = 0.0;
  Eigen::Vector3d torque_B_ = Eigen::Vector3d::Zero(), held_torque_B_ = Eigen::Vector3d::Zero();
};

}  // namespace aerial_phri
