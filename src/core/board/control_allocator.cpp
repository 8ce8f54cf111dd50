// Board allocation: (thrust, angular acceleration) -> rotor speeds, see control_allocator.h.
#include "aerial_phri/board/control_allocator.h"

#include <cmath>

namespace aerial_phri {
namespace board {

ControlAllocator::ControlAllocator(const VehicleParams& model)
    : allocator_(model), inertia_(model.inertia), omega_idle_(model.n()) {
  omega_idle_.setZero();
  idle();
}

bool ControlAllocator::allocate(const Eigen::Vector3d& thrust_B, const Eigen::Vector3d& alpha_B) {
  Vector6d w;
  w << thrust_B, inertia_ * alpha_B;
  if (!allocator_.allocate(w)) return false;
  demand_ = w;
  omega_ = allocator_.omega();
  achieved_ = allocator_.achievedWrench();
  const Vector6d& err = allocator_.axisError();  // achieved - demanded
  for (int i = 0; i < 3; ++i) {
    const bool clipped = allocator_.clipped()(3 + i);
    sat_pos_(i) = clipped && err(3 + i) < 0.0;
    sat_neg_(i) = clipped && err(3 + i) > 0.0;
  }
  return true;
}

void ControlAllocator::idle() {
  // Motors stopped, as a board stops them when disarmed (and as the direct controller's zero
  // command does); the allocator's lower limit omega_min applies only while flying.
  omega_ = omega_idle_;
  achieved_ = allocator_.allocationMatrix().wrench(omega_idle_.cwiseAbs2());
  demand_ = achieved_;
  sat_pos_.setConstant(false);
  sat_neg_.setConstant(false);
}

}  // namespace board
}  // namespace aerial_phri
