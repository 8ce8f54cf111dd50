#pragma once
/**
 * @file controllability.h
 * @brief What a rotor geometry can do: rank of [F; H], conditioning of J, hover feasibility,
 *        and the wrench envelope at hover.
 */
#include <array>
#include <string>
#include <vector>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/model/allocation_matrix.h"
#include "aerial_phri/model/static_wrench_solver.h"
#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {

/// Names of the six wrench axes, body frame: force x, y, z (N); torque x, y, z (N m).
extern const std::array<const char*, 6> kWrenchAxisNames;

struct ControllabilityReport {
  int n = 0;                 ///< rotors
  int rank = 0;              ///< rank of [F; H] (numerical, relative tolerance 1e-9)
  /// cond(J) at hover (Rajappa's thesis eq. 6.7, R = I): sigma_max / sigma_min over the `rank` non-zero
  /// singular values (for a quadrotor: of its 4 controllable DoF).
  double condition_J = 0.0;
  double condition_allocation = 0.0;  ///< the same for [F; H] itself (mixed units N, N m)
  bool fully_actuated = false;        ///< rank 6
  /// Wrench axes (kWrenchAxisNames) whose unit wrench lies in the range of [F; H].
  std::vector<std::string> controllable_axes;
  StaticWrenchSolution hover;         ///< level hover solution
  bool hover_feasible() const { return hover.feasible(); }
};

ControllabilityReport analyzeControllability(const VehicleParams& params, double gravity = kGravity);

/// For one wrench axis: the extreme values reachable within the rotor limits while the other
/// five components hold their hover values (force N or torque N m, body frame; for a force axis
/// the value is the total, i.e. m g included on z). `feasible` false: no hover at all.
struct AxisRange {
  double min = 0.0;
  double max = 0.0;
  bool feasible = false;
};

/// Per axis (kWrenchAxisNames order). Exact: vertex enumeration of the polytope
/// {u in [u_min, u_max] : the five other rows of [F; H] u hold hover}, which is small for the
/// airframes here (dimension n - 5 for a fully-actuated vehicle). Throws ModelError if the
/// enumeration would exceed a few million vertices (n > 14).
std::array<AxisRange, 6> hoverWrenchEnvelope(const VehicleParams& params, double gravity = kGravity);

}  // namespace aerial_phri
