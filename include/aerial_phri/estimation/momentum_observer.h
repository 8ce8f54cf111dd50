#pragma once
/**
 * @file momentum_observer.h
 * @brief Momentum-based external wrench observer: the generalized-momentum residual of De Luca
 *        (De Luca, Mattone, ICRA 2003; De Luca et al., IROS 2006) as applied to VToL UAVs by
 *        Ruggiero, Cacace, Sadeghian, Lippiello, ICRA 2014 ("Impedance control of VToL UAVs with
 *        a momentum-based external generalized forces estimator", eq. 9-11), here in the body
 *        frame for both translation and rotation.
 *
 * Generalized momentum (body frame, at the CoM):
 *   q_B = [ m v_B ;  I omega_B + h_r ],   h_r = sum_i I_P s_i Omega_i a_i   (rotor momenta)
 * Its dynamics with the rotor model of docs/conventions.md (multirotor_dynamics.h):
 *   d/dt q_B = beta + w_ext,
 *   beta = [ F(Omega) - m g R^T e_z - omega x m v_B ;  H(Omega) - omega x (I omega + h_r) ]
 * where [F; H] u is the thrust/drag allocation (u = Omega^2). The rotor reaction torque
 * -s_i I_P dOmega_i/dt a_i is the derivative of h_r and the gyroscopic torque -omega x h_r is in
 * beta, so neither rotor nor body accelerations are needed (no velocity is differentiated).
 * Residual (Ruggiero eq. 10):
 *   r(t) = K ( q_B(t) - q_B(0) - int_0^t (beta + r) ds ),   so   dr/dt = K (w_ext - r):
 * every component follows the external wrench with first-order dynamics, gain K_j in rad/s
 * (time constant 1/K_j), r(0) = 0.
 *
 * Discretisation: with w_ext held over one period dt, the residual's ODE is solved exactly,
 *   r_k = e^{-K dt} r_{k-1} + (1 - e^{-K dt}) (q_k - q_{k-1} - int beta) / dt,
 * int beta by the trapezoid rule on the samples k-1, k (the momentum difference is the integral
 * form's telescoped sum, not a derivative estimate). A step wrench then gives exactly
 * 1 - e^{-K t} at the sample times.
 *
 * Force frame (wrench_estimator.h): with ForceFrame::kWorld the translational part is written in
 * world instead, q_W = m v_W, d/dt q_W = R F(Omega) - m g e_z + f_ext_W (no Coriolis term), the
 * residual r_W is filtered per world axis and the estimate is R^T r_W. The rotational part stays
 * in the body frame.
 *
 * Restart (WrenchEstimator::restart()): r is K times the momentum the model does not explain, so a
 * velocity sample's noise n_k enters r_k as K m n_k (white, 0.021 N per axis on the hexarotor) and
 * is cancelled by the next sample's difference. Across a gap that cancellation is lost twice: the
 * held r_k keeps its K m n_k, and the new anchor q(t0) puts -K m n_{t0} into the following samples;
 * each decays only with 1/K. So the restart holds the residual's recent mean (r smoothed over
 * kHoldSmoothing, its noise sqrt(dt / 2 T) of the sample's) and anchors the momentum on the mean of
 * the first kRestartAnchor s of samples, each carried to the present by the model (beta) and the
 * held wrench; the estimate holds meanwhile (50 ms). The anchor noise is then m sigma_v / sqrt(25).
 *
 * Noise: measured velocity noise sigma_v enters the force estimate as about K m sigma_v (RMS),
 * so the translational gains are lower than the rotational ones (config/<vehicle>_observer.yaml).
 */
#include "aerial_phri/estimation/wrench_estimator.h"

namespace aerial_phri {

class MomentumObserver : public WrenchEstimator {
 public:
  static constexpr double kHoldSmoothing = 0.05;  ///< s, time constant of the held residual's mean
  static constexpr double kRestartAnchor = 0.05;  ///< s of samples the restart's anchor averages

  /// gain_rad_s: K per axis (fx, fy, fz, tx, ty, tz of the body frame), rad/s, each > 0
  /// (checked by WrenchObserverParams::validate()).
  /// force_frame: the frame the force residual is filtered in (WrenchObserver: the tare's).
  MomentumObserver(const VehicleParams& model, const Vector6d& gain_rad_s, double gravity = kGravity,
                   ForceFrame force_frame = ForceFrame::kBody);

  std::string name() const override { return "momentum"; }
  const Vector6d& gain() const { return gain_; }
  /// Live tuning: K from the next step on (the momentum and residual are kept), rad/s, each > 0.
  void setGain(const Vector6d& gain_rad_s) { gain_ = gain_rad_s; }

 protected:
  void initialize(const ObserverMeasurement& m, bool keep_residual) override;
  void step(const ObserverMeasurement& m, double dt, BodyWrench* wrench) override;
  BodyWrench residual_B(const Eigen::Matrix3d& R_W_B) const override;

 private:
  Vector6d momentum(const ObserverMeasurement& m) const;
  Vector6d beta(const ObserverMeasurement& m) const;

  Vector6d gain_;
  Vector6d q_prev_ = Vector6d::Zero();
  Vector6d beta_prev_ = Vector6d::Zero();
  Vector6d r_ = Vector6d::Zero();  // residual: force in the force frame, torque in body
  Vector6d r_smooth_ = Vector6d::Zero();  // r over the last ~kHoldSmoothing: what a restart holds
  // Restart anchoring: samples averaged so far, their momenta carried to the newest sample.
  bool anchoring_ = false;
  int anchor_n_ = 0;
  double anchor_s_ = 0.0;
  Vector6d anchor_sum_ = Vector6d::Zero();
};

}  // namespace aerial_phri
