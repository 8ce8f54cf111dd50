#include "aerial_phri/estimation/wrench_observer_params.h"

#include "aerial_phri/common/live_param_table.h"

#include <cmath>
#include <sstream>

namespace aerial_phri {


double WrenchObserverParams::slowestTimeConstant() const {
  if (mode == "acceleration") return 1.0 / (2.0 * M_PI * acceleration_cutoff_hz.minCoeff());
  return 1.0 / momentum_gain.minCoeff();
}

std::string WrenchObserverParams::validate() const {
  std::ostringstream os;
  if (mode != "momentum" && mode != "acceleration") {
    os << "`mode` must be `momentum` or `acceleration`, got `" << mode << "`";
    return os.str();
  }
  // Ranges: include/aerial_phri/common/live_param_table.h (shared with cfg/WrenchObserver.cfg).
  for (int j = 0; j < 6; ++j) {
    for (const std::string& e : {checkLiveParam("observer", "momentum/gain", "", j, momentum_gain(j)),
                                 checkLiveParam("observer", "acceleration/cutoff_hz", "", j,
                                                acceleration_cutoff_hz(j))})
      if (!e.empty()) return e;
  }
  const std::pair<const char*, double> tare_values[] = {
      {"tare/min_altitude", tare.min_altitude}, {"tare/max_speed", tare.max_speed},
      {"tare/max_rate", tare.max_rate},         {"tare/hold_time", tare.hold_time},
      {"tare/window", tare.window},
      {"tare/max_change_force", tare.max_change_force}, {"tare/max_change_torque", tare.max_change_torque},
      {"tare/max_push_force", tare.max_push_force},     {"tare/max_push_torque", tare.max_push_torque},
      {"tare/min_thrust_share", tare.min_thrust_share}};
  for (const auto& p : tare_values) {
    const std::string e = checkLiveParam("observer", p.first, "", 0, p.second);
    if (!e.empty()) return e;
  }
  if (tare.force_frame != "world" && tare.force_frame != "body") {
    os << "`tare/force_frame` must be `world` or `body`, got `" << tare.force_frame << "`";
    return os.str();
  }
  if (!tare.residual_frame.empty() && tare.residual_frame != "world" && tare.residual_frame != "body") {
    os << "`tare/residual_frame` must be empty (= tare/force_frame), `world` or `body`, got `"
       << tare.residual_frame << "`";
    return os.str();
  }
  // Averaging before the estimate has converged would tare part of the takeoff transient: after
  // 5 time constants less than e^-5 = 0.7 % of it is left.
  const double settle = 5.0 * slowestTimeConstant();
  if (tare.automatic && tare.hold_time < settle - 1e-9) {
    os << "`tare/hold_time` must be >= 5 time constants of the slowest " << mode << " axis ("
       << settle << " s), got " << tare.hold_time;
    return os.str();
  }
  return "";
}

}  // namespace aerial_phri
