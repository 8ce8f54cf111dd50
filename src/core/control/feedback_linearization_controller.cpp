#include "aerial_phri/control/feedback_linearization_controller.h"

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/attitude_error.h"
#include "exact_linearization.h"
#include "integrator_clamp.h"

namespace aerial_phri {

FeedbackLinearizationController::FeedbackLinearizationController(
    const VehicleParams& model, const FeedbackLinearizationGains& gains)
    : WrenchController(model),
      gains_(gains),
      alpha_bound_(gains.attitude_alpha_max, gains.attitude_alpha_max_hold),
      mass_(model.mass),
      inertia_(model.inertia) {}

bool FeedbackLinearizationController::computeWrench(const ControlState& x,
                                                    const ControlReference& r, double dt,
                                                    BodyWrench* wrench) {
  const FeedbackLinearizationGains& g = gains_;
  // Position loop (world): PID-type outer loop of Rajappa's thesis §5.3 (K_p1 D, K_p2 P, K_p3 I), written
  // in the cascaded form of PX4's PositionControl so that it can be saturated:
  //   v_sp = sat(v_d - (kp / kd) e_p, v_max),  a_c = sat(a_d - kd (v - v_sp) - ki int e_p, a_max)
  // (with the feedback part of v_sp on a braking curve, detail::saturatedVelocitySetpoint)
  // Unsaturated this is exactly a_d - kd e_v - kp e_p - ki int e_p; saturated, a far reference is
  // flown at v_max and never with more than a_max (instead of the rotors' full lateral authority).
  const Eigen::Vector3d e_p = x.p_W - r.p_W;
  const Eigen::Vector3d slope = g.position_kp.cwiseQuotient(g.position_kd);
  const Eigen::Vector3d v_sp_raw = r.v_W - slope.cwiseProduct(e_p);
  const Eigen::Vector3d v_sp = detail::saturatedVelocitySetpoint(r.v_W, e_p, slope, g.position_v_max,
                                                                 g.position_a_max);
  // The integral advances first (so a repeated state, dt = 0, reproduces the output exactly);
  // anti-windup: it is put back if either bound is active (the error it would integrate is the
  // one the bound imposes), as it holds while the allocation saturates.
  const Eigen::Vector3d int_e_p_prev = int_e_p_;
  if (dt > 0.0 && integrationEnabled()) {
    detail::integrateClamped(&int_e_p_, e_p, dt, g.position_ki, g.position_i_limit);
  }
  const Eigen::Vector3d a_c_raw = r.a_W - g.position_kd.cwiseProduct(x.v_W - v_sp) -
                                  g.position_ki.cwiseProduct(int_e_p_);
  const Eigen::Vector3d a_c = detail::scaleToBox(a_c_raw, g.position_a_max);
  outer_loop_saturated_ = (v_sp - v_sp_raw).norm() > 1e-12 || a_c != a_c_raw;
  if (outer_loop_saturated_) int_e_p_ = int_e_p_prev;

  // Attitude loop (body): the same structure on the SO(3) errors (K_R1 D, K_R2 P, K_R3 I).
  const AttitudeError e = computeAttitudeError(r.R_W_B, r.omega_B, r.omega_dot_B, x.R_W_B, x.omega_B);
  const Eigen::Vector3d int_e_R_prev = int_e_R_;
  if (dt > 0.0 && integrationEnabled()) {
    const Eigen::Vector3d e_in =
        (e.e_R.cwiseAbs().array() < g.attitude_i_band.array()).select(e.e_R, 0.0);
    detail::integrateClamped(&int_e_R_, e_in, dt, g.attitude_ki, g.attitude_i_limit);
  }
  const Eigen::Vector3d alpha_raw = e.omega_dot_ff_B - g.attitude_kd.cwiseProduct(e.e_omega) -
                                    g.attitude_kp.cwiseProduct(e.e_R) -
                                    g.attitude_ki.cwiseProduct(int_e_R_);
  const Eigen::Vector3d alpha_c =
      detail::scaleToBox(alpha_raw, alpha_bound_.update(r.omega_B, r.omega_dot_B, dt));
  // Anti-windup: while the angular-acceleration bound is active the integral holds.
  if (alpha_c != alpha_raw) int_e_R_ = int_e_R_prev;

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

void FeedbackLinearizationController::resetLaw() {
  alpha_bound_.reset();
  int_e_p_.setZero();
  int_e_R_.setZero();
  outer_loop_saturated_ = false;
}

}  // namespace aerial_phri
