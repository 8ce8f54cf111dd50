#include "aerial_phri/control/super_twisting_controller.h"

#include <algorithm>
#include <cmath>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/attitude_error.h"
#include "exact_linearization.h"
#include "integrator_clamp.h"

namespace aerial_phri {
namespace {
double sign(double s) { return (s > 0.0) - (s < 0.0); }
}  // namespace

AdaptiveSuperTwisting::AdaptiveSuperTwisting(const Params& p) : p_(p), k1_(p.k1_init) {}

void AdaptiveSuperTwisting::reset() {
  k1_ = p_.k1_init;
  z_ = 0.0;
}

// Super-twisting with adaptive gains, Shtessel, Taleb, Plestan, "A novel adaptive-gain
// supertwisting sliding mode controller: methodology and application", Automatica 48 (2012)
// 759-769 (their §3, the law and gain adaptation of their main theorem):
//   u = -alpha |s|^1/2 sign(s) + v,   v_dot = -beta sign(s)
//   alpha_dot = omega_1 sqrt(gamma_1 / 2) sign(|s| - mu)   if alpha > alpha_m
//             = eta                                         if alpha <= alpha_m
//   beta      = 2 epsilon alpha (+ constant terms, below)
// with alpha = k1, beta = k2, v = z here; mu > 0 is their boundary layer: inside it the gain
// decreases, so it is not overestimated ("non-overestimating", their abstract). Applied per DoF
// to a multirotor as in Rajappa, Masone, Buelthoff, Stegagno, ICRA 2016 (Rajappa's thesis ch. 4 and 6).
// (The search corpus held only the paper's abstract and introduction; the law is the one their
// §3 states and that the multirotor papers quote.)
//
// Departures from the paper, each deliberate:
//  1. A linear term -kp s is added to the control (SuperTwistingController::computeWrench, not
//     here). Why: the paper's law has only the |s|^1/2 and integral terms; with the rotor lag and
//     a one-period delay a pure super-twisting loop needs a large k1 to reject a fast push, and a
//     large k1 chatters into a limit cycle. The linear term gives the reaching phase a
//     bandwidth of its own (kp, 1/s) and leaves the adaptive part to the lumped perturbation.
//  2. eta is fixed: eta = omega_1 sqrt(gamma_1 / 2), the same rate as the gain growth. Why: one
//     parameter fewer; the paper only asks eta > 0 small, and with k1_min as floor the branch is
//     only a re-start from the floor.
//  3. alpha is clamped to [k1_min, k1_max]. Why: the paper's alpha is unbounded above (its proof
//     assumes a perturbation with a bounded derivative and continuous time); in discrete time,
//     with actuator saturation and delay, |s| can stay above mu for reasons no gain removes, and
//     alpha would run away. k1_max is a safeguard, not part of the paper.
//  4. beta = 2 epsilon alpha only. Why: the paper's relation carries additional positive
//     constants (from its Lyapunov proof; in the CDC 2010 predecessor beta = 2 epsilon alpha +
//     lambda + 4 epsilon^2); they only enlarge beta, i.e. the integral's switching amplitude, and
//     so the chattering with the rotor lag -- epsilon is tuned per axis instead.
//  5. v and alpha are integrated with forward Euler at the control rate, sign(s) held over the
//     period (the paper is continuous-time). Why: that is what a 500 Hz loop can do; the
//     resulting O(beta dt) chattering of z is the reason for the boundary layer mu.
//  6. Adaptation holds (advance == false) while the law's own output bound clips (angular
//     acceleration alpha_max, linear a_max) or the allocation saturates. Why: the paper assumes
//     the control is applied as computed; while it is clipped, |s| > mu says nothing about the
//     gain being too small, and integrating would wind z and alpha up -- the same rule as the
//     feedback_linearization integrals.
double AdaptiveSuperTwisting::output(double s) const {
  return -k1_ * std::sqrt(std::abs(s)) * sign(s) + z_;
}

void AdaptiveSuperTwisting::advance(double s, double dt) {
  if (!(dt > 0.0)) return;
  const double rate = p_.omega * std::sqrt(p_.gamma / 2.0);
  const double k1_dot = k1_ > p_.k1_min ? rate * sign(std::abs(s) - p_.mu) : rate;
  z_ += -2.0 * p_.epsilon * k1_ * sign(s) * dt;
  k1_ = std::clamp(k1_ + k1_dot * dt, p_.k1_min, p_.k1_max);
}

double AdaptiveSuperTwisting::update(double s, double dt, bool advance_gains) {
  const double out = output(s);
  if (advance_gains) advance(s, dt);
  return out;
}

SuperTwistingController::SuperTwistingController(const VehicleParams& model,
                                                 const SuperTwistingGains& gains)
    : WrenchController(model),
      gains_(gains),
      alpha_bound_(gains.attitude_alpha_max, gains.attitude_alpha_max_hold),
      mass_(model.mass),
      inertia_(model.inertia) {
  const SuperTwistingGains& g = gains_;
  for (int i = 0; i < 3; ++i) {
    channel_[i] = AdaptiveSuperTwisting({g.position_k1_init(i), g.position_k1_min(i),
                                         g.position_k1_max(i), g.position_omega(i),
                                         g.position_gamma(i), g.position_epsilon(i),
                                         g.position_mu(i)});
    channel_[3 + i] = AdaptiveSuperTwisting({g.attitude_k1_init(i), g.attitude_k1_min(i),
                                             g.attitude_k1_max(i), g.attitude_omega(i),
                                             g.attitude_gamma(i), g.attitude_epsilon(i),
                                             g.attitude_mu(i)});
  }
}

bool SuperTwistingController::computeWrench(const ControlState& x, const ControlReference& r,
                                            double dt, BodyWrench* wrench) {
  const SuperTwistingGains& g = gains_;
  const bool advance = dt > 0.0 && integrationEnabled();

  // Position (world): s = v - v_sp with the velocity setpoint v_sp = v_d - lambda e_p, i.e.
  // s = e_v + lambda e_p while unsaturated. v_sp is bounded by position/v_max and the commanded
  // acceleration by position/a_max (outer-loop saturation in the manner of PX4's
  // PositionControl), so a far reference is flown at v_max rather than at full authority.
  const Eigen::Vector3d e_p = x.p_W - r.p_W;
  const Eigen::Vector3d e_v = x.v_W - r.v_W;
  // Feedforward d(v_sp)/dt: a_d - lambda e_v unsaturated; along the braking curve its own
  // derivative; zero while v_max holds it (cruise).
  Eigen::Vector3d v_sp_dot;
  const Eigen::Vector3d v_sp = detail::saturatedVelocitySetpoint(
      r.v_W, e_p, g.position_lambda, g.position_v_max, g.position_a_max, r.a_W, e_v, &v_sp_dot);
  s_p_ = x.v_W - v_sp;
  Eigen::Vector3d a_c_raw = v_sp_dot - g.position_kp.cwiseProduct(s_p_);
  for (int i = 0; i < 3; ++i) a_c_raw(i) += channel_[i].output(s_p_(i));
  const Eigen::Vector3d a_c = detail::scaleToBox(a_c_raw, g.position_a_max);
  position_clipped_ = a_c != a_c_raw;
  if (advance && !position_clipped_) {
    for (int i = 0; i < 3; ++i) channel_[i].advance(s_p_(i), dt);
  }

  // Attitude (body): s = e_omega + lambda e_R; e_R_dot = C e_omega with
  // C = 1/2 (tr(R^T R_d) I - R^T R_d) (Lee, Leok, McClamroch 2010, proof of Prop. 1).
  const AttitudeError e = computeAttitudeError(r.R_W_B, r.omega_B, r.omega_dot_B, x.R_W_B, x.omega_B);
  const Eigen::Matrix3d RtRd = x.R_W_B.transpose() * r.R_W_B;
  const Eigen::Matrix3d C = 0.5 * (RtRd.trace() * Eigen::Matrix3d::Identity() - RtRd);
  s_R_ = e.e_omega + g.attitude_lambda.cwiseProduct(e.e_R);
  Eigen::Vector3d alpha_raw = e.omega_dot_ff_B - g.attitude_lambda.cwiseProduct(C * e.e_omega) -
                              g.attitude_kp.cwiseProduct(s_R_);
  for (int i = 0; i < 3; ++i) alpha_raw(i) += channel_[3 + i].output(s_R_(i));
  const Eigen::Vector3d alpha_c =
      detail::scaleToBox(alpha_raw, alpha_bound_.update(r.omega_B, r.omega_dot_B, dt));
  // Departure 6 (above): the attitude channels' k1 and z hold while the bound clips, as
  // feedback_linearization holds its attitude integral.
  attitude_clipped_ = alpha_c != alpha_raw;
  if (advance && !attitude_clipped_) {
    for (int i = 0; i < 3; ++i) channel_[3 + i].advance(s_R_(i), dt);
  }

  // The same exact inversion as feedback_linearization (Rajappa's thesis eq. 6.6-6.7).
  *wrench = detail::exactLinearization(mass_, inertia_, x, r, a_c, alpha_c, compensation_force_W_,
                                       compensation_torque_B_);
  R_c_ = r.R_W_B;  // fully actuated: the commanded attitude is the reference's
  omega_c_ = r.omega_B;

  e_p_W_ = e_p;
  e_R_ = e.e_R;
  attitude_error_angle_ = e.angle;
  roll_pitch_ignored_ = false;
  return true;
}

void SuperTwistingController::resetLaw() {
  alpha_bound_.reset();
  for (auto& c : channel_) c.reset();
  s_p_.setZero();
  s_R_.setZero();
  position_clipped_ = attitude_clipped_ = false;
}

}  // namespace aerial_phri
