// Body-rate PID shaped like PX4's RateControl, see rate_control.h.
#include "aerial_phri/board/rate_control.h"

#include <algorithm>
#include <cmath>

namespace aerial_phri {
namespace board {

void RateControl::reset() {
  have_prev_ = false;
  omega_dot_filt_.setZero();
  integral_B_.setZero();
  alpha_B_.setZero();
}

bool RateControl::update(const Eigen::Vector3d& omega_B, const Eigen::Vector3d& rate_sp_B, double dt) {
  if (!omega_B.allFinite()) {
    reject_reason_ = "measured body rate is not finite";
    return false;
  }
  if (!rate_sp_B.allFinite()) {
    reject_reason_ = "body-rate setpoint is not finite";
    return false;
  }
  if (!std::isfinite(dt) || dt < 0.0) {
    reject_reason_ = "dt must be finite and >= 0";
    return false;
  }
  reject_reason_.clear();
  const BoardParams& p = params_;
  Eigen::Vector3d e = rate_sp_B - omega_B;

  // D on the measurement: differenced rate through a first-order low-pass (exact discretisation
  // of tau y' + y = u, tau = 1 / (2 pi f_c)).
  if (dt > 0.0 && have_prev_) {
    const double a = 1.0 - std::exp(-2.0 * M_PI * p.d_cutoff_hz * dt);
    omega_dot_filt_ += a * ((omega_B - omega_prev_) / dt - omega_dot_filt_);
  }
  if (dt > 0.0 || !have_prev_) {
    omega_prev_ = omega_B;
    have_prev_ = true;
  }

  // Output with the integral of the previous steps (PX4 integrates after computing the output).
  alpha_B_ = p.rate_k.cwiseProduct(p.rate_p.cwiseProduct(e) - p.rate_d.cwiseProduct(omega_dot_filt_)) +
             integral_B_ + p.rate_ff.cwiseProduct(rate_sp_B);

  if (integrate_ && dt > 0.0) {
    constexpr double kIFactorRate = 400.0 * M_PI / 180.0;  // rad/s: PX4's bounce-back guard scale
    for (int i = 0; i < 3; ++i) {
      double ei = e(i);
      if (sat_pos_(i)) ei = std::min(ei, 0.0);  // no further into a positive saturation
      if (sat_neg_(i)) ei = std::max(ei, 0.0);
      const double f = std::max(0.0, 1.0 - (ei / kIFactorRate) * (ei / kIFactorRate));
      const double next = integral_B_(i) + f * p.rate_k(i) * p.rate_i(i) * ei * dt;
      if (std::isfinite(next)) integral_B_(i) = std::clamp(next, -p.rate_int_lim(i), p.rate_int_lim(i));
    }
  }
  return true;
}

}  // namespace board
}  // namespace aerial_phri
