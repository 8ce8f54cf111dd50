#include "aerial_phri/control/reference_limits.h"

#include "aerial_phri/common/live_param_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace aerial_phri {

namespace {

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string ReferenceLimitsParams::validate() const {
  // Ranges: include/aerial_phri/common/live_param_table.h (shared with the controller's .cfg).
  auto check = [](const char* key, int i, double v) {
    return checkLiveParam("reference_limits", key, "reference_limits/", i, v);
  };
  for (int i = 0; i < 3; ++i) {
    for (const std::string& e : {check("workspace_min", i, workspace_min_W(i)), check("workspace_max", i, workspace_max_W(i))})
      if (!e.empty()) return e;
    const std::string idx = "[" + std::to_string(i) + "]";
    if (!(workspace_min_W(i) < workspace_max_W(i)))
      return "`reference_limits/workspace_min" + idx + "` (" + number(workspace_min_W(i)) +
             ") must be < `reference_limits/workspace_max" + idx + "` (" +
             number(workspace_max_W(i)) + ")";
  }
  for (const std::string& e : {check("max_speed", 0, max_speed), check("max_acceleration", 0, max_acceleration),
                               check("max_tilt", 0, max_tilt)})
    if (!e.empty()) return e;
  return "";
}

ReferenceLimits::ReferenceLimits(const ReferenceLimitsParams& params) : params_(params) {
  const std::string error = params_.validate();
  if (!error.empty()) throw std::invalid_argument(error);
}

bool ReferenceLimits::reject(const std::string& why) {
  reject_reason_ = why;
  ++rejected_;
  return false;
}

bool ReferenceLimits::accept(const TrajectoryPoint& point) {
  if (!point.allFinite()) return reject("reference has a non-finite member");
  for (int i = 0; i < 3; ++i) {
    if (point.p_W(i) < params_.workspace_min_W(i) || point.p_W(i) > params_.workspace_max_W(i))
      return reject("reference.p_W[" + std::to_string(i) + "] = " + number(point.p_W(i)) +
                    " m is outside the workspace [" + number(params_.workspace_min_W(i)) + ", " +
                    number(params_.workspace_max_W(i)) + "] m (`reference_limits/workspace_*`)");
  }
  const double speed = point.v_W.norm();
  if (speed > params_.max_speed)
    return reject("reference |v_W| = " + number(speed) + " m/s exceeds `reference_limits/max_speed` " +
                  number(params_.max_speed) + " m/s");
  const double accel = point.a_W.norm();
  if (accel > params_.max_acceleration)
    return reject("reference |a_W| = " + number(accel) +
                  " m/s^2 exceeds `reference_limits/max_acceleration` " +
                  number(params_.max_acceleration) + " m/s^2");
  if (fully_actuated_) {
    // Tilt = angle between the desired body z axis R e_z and world z: acos(R(2,2)).
    const double tilt = std::acos(std::max(-1.0, std::min(1.0, point.R_W_B(2, 2))));
    if (tilt > params_.max_tilt)
      return reject("reference tilt " + number(tilt) + " rad exceeds `reference_limits/max_tilt` " +
                    number(params_.max_tilt) + " rad");
  }
  reject_reason_.clear();
  ++accepted_;
  return true;
}

}  // namespace aerial_phri
