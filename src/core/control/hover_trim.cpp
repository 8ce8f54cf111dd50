// Hover thrust and trim torque learnt in flight (hover_trim.h).
#include "aerial_phri/control/hover_trim.h"

#include <cmath>
#include <stdexcept>

namespace aerial_phri {

HoverTrim::HoverTrim(double time_constant) : T_(time_constant) {
  if (!(time_constant > 0.0)) throw std::invalid_argument("HoverTrim: time_constant must be > 0 s");
}

void HoverTrim::update(double dt) {
  if (held_valid_ && dt > 0.0) {
    if (learnt_) {
      const double alpha = 1.0 - std::exp(-dt / T_);
      thrust_ += alpha * (held_thrust_ - thrust_);
      torque_B_ += alpha * (held_torque_B_ - torque_B_);
    } else {
      thrust_ = held_thrust_;
      torque_B_ = held_torque_B_;
      learnt_ = true;
    }
  }
  held_valid_ = false;
}

void HoverTrim::hold(double thrust, const Eigen::Vector3d& torque_B, bool valid) {
  held_thrust_ = thrust;
  held_torque_B_ = torque_B;
  held_valid_ = valid;
}

}  // namespace aerial_phri
