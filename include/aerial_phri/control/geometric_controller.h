#pragma once
/**
 * @file geometric_controller.h
 * @brief Geometric tracking control of a quadrotor on SE(3): Lee, Leok, McClamroch, CDC 2010.
 *
 * World z up (Lee uses z down; signs adapted). With e_x = p - p_d, e_v = v - v_d:
 *   A    = -k_x e_x - k_v e_v - k_i int sat(e_x, i_band) + m a_d + m g e_z + force_ff
 *          - compensation_force                                                (eq. 15's vector)
 *   b3_c = A / |A| (tilt limited),  b1_c from the reference heading (§III-B)
 *   f    = A . R e_z                                                           (eq. 15)
 *   M    = -k_R e_R - k_Omega e_Omega + Omega x I Omega
 *          - I (hat(Omega) R^T R_c Omega_c - R^T R_c Omega_c_dot)              (eq. 16)
 * k_x = m position/kp, k_R = I attitude/kp (diagonal). Omega_c and Omega_c_dot are the full
 * ones: R_c differentiated twice through A_dot and A_ddot, which need the reference's jerk and
 * snap (ControlReference::jerk_W, snap_W) and the expected acceleration and jerk of the vehicle
 * (the .cpp says how). Dropping them (heading rate only) took the Crazyflie lateral loop's
 * phase margin from about 70 deg to 34 deg (the hardening issue's linearised analysis: shipped
 * gains, motor lag, one-period delay) and made the attitude lag any commanded-attitude ramp; on
 * a 0.5 m / 4 s circle the position error was 60 mm RMS, with them 1.0 mm
 * (test/unit/control_geometric_test.cpp). While b3_c sits on the tilt limit (or the minimum vertical part) only the heading rate
 * is kept, since A's derivative is then not b3_c's.
 * An underactuated law: a roll/pitch in the reference attitude is ignored and reported.
 */
#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/control/wrench_controller.h"

namespace aerial_phri {

class GeometricController : public WrenchController {
 public:
  GeometricController(const VehicleParams& model, const GeometricGains& gains);

  std::string name() const override { return GeometricGains::kLaw; }
  bool isUnderactuated() const override { return true; }
  const GeometricGains& gains() const { return gains_; }
  /// Live tuning (docs/live_tuning.md): gains from the next update() on; the law's state
  /// (integrators, filters, adaptive gains) is kept. The caller validated them.
  void setGains(const GeometricGains& gains) {
    gains_ = gains;
  }
  /// The commanded body angular acceleration Omega_c_dot of the last update, rad/s^2, body_c.
  const Eigen::Vector3d& commandedBodyAcceleration() const { return omega_dot_c_; }

 protected:
  bool computeWrench(const ControlState& x, const ControlReference& r, double dt,
                     BodyWrench* wrench) override;
  void resetLaw() override;

 private:
  GeometricGains gains_;
  double mass_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d int_e_x_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_dot_c_ = Eigen::Vector3d::Zero();
};

}  // namespace aerial_phri
