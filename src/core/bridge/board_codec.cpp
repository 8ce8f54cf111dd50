// Board values <-> topic contract values, checked (see board_codec.h).
#include "aerial_phri/bridge/board_codec.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "aerial_phri/bridge/frame_conversions.h"

namespace aerial_phri {
namespace bridge {
namespace {

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), f, a, b);
  return buf;
}

bool finiteAll(std::initializer_list<double> v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

bool checkVector(const char* name, const Eigen::Vector3d& v, double limit, const char* unit,
                 std::string* why) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v(i))) {
      *why = std::string(name) + "[" + std::to_string(i) + "] is not finite";
      return false;
    }
    if (std::abs(v(i)) > limit) {
      *why = std::string(name) + "[" + std::to_string(i) + "] = " + fmt("%g", v(i)) +
             " exceeds " + fmt("%g", limit) + " " + unit;
      return false;
    }
  }
  return true;
}

bool checkQuaternion(const char* name, const std::array<float, 4>& q, double tol,
                     Eigen::Quaterniond* out, std::string* why) {
  if (!finiteAll({q[0], q[1], q[2], q[3]})) {
    *why = std::string(name) + " is not finite";
    return false;
  }
  Eigen::Quaterniond qq(q[0], q[1], q[2], q[3]);
  const double n = qq.norm();
  if (std::abs(n - 1.0) > tol) {
    *why = std::string(name) + " is not a unit quaternion" + fmt(" (norm %g)", n);
    return false;
  }
  qq.normalize();
  *out = qq;
  return true;
}

}  // namespace

std::string BoardLimits::validate(const std::string& prefix) const {
  const std::pair<const char*, double> v[] = {{"max_position", max_position},
                                              {"max_velocity", max_velocity},
                                              {"max_body_rate", max_body_rate},
                                              {"max_acceleration", max_acceleration}};
  for (const auto& kv : v)
    if (!std::isfinite(kv.second) || kv.second <= 0.0) return prefix + "/" + kv.first + " must be > 0";
  if (!std::isfinite(quaternion_tolerance) || quaternion_tolerance <= 0.0 || quaternion_tolerance >= 0.5)
    return prefix + "/quaternion_tolerance must be in (0, 0.5)";
  return "";
}

std::string AttitudeLimits::validate(const std::string& prefix) const {
  if (!std::isfinite(max_body_rate) || max_body_rate <= 0.0)
    return prefix + "/max_body_rate must be > 0";
  if (!std::isfinite(quaternion_tolerance) || quaternion_tolerance <= 0.0 || quaternion_tolerance >= 0.5)
    return prefix + "/quaternion_tolerance must be in (0, 0.5)";
  return "";
}

std::string MotorMap::validate(const std::string& name, int max_outputs) const {
  if (motor_of_rotor.empty()) return name + " must list one board output per rotor";
  std::set<int> seen;
  for (size_t i = 0; i < motor_of_rotor.size(); ++i) {
    const int m = motor_of_rotor[i];
    if (m < 0 || m >= max_outputs)
      return name + "[" + std::to_string(i) + "] = " + std::to_string(m) + " must be in [0, " +
             std::to_string(max_outputs) + ")";
    if (!seen.insert(m).second)
      return name + "[" + std::to_string(i) + "] = " + std::to_string(m) + " is used twice";
  }
  return "";
}

bool decodeOdometry(const OdometryNed& in, const BoardLimits& limits, VehicleStateEnu* out,
                    std::string* why) {
  if (in.frame_id != kMavFrameLocalNed && in.frame_id != kMavFrameLocalFrd) {
    *why = "ODOMETRY.frame_id = " + std::to_string(in.frame_id) +
           " (only MAV_FRAME_LOCAL_NED 1 and MAV_FRAME_LOCAL_FRD 20 are supported)";
    return false;
  }
  if (in.child_frame_id != kMavFrameBodyFrd && in.child_frame_id != kMavFrameLocalNed &&
      in.child_frame_id != kMavFrameLocalFrd) {
    *why = "ODOMETRY.child_frame_id = " + std::to_string(in.child_frame_id) +
           " (only MAV_FRAME_BODY_FRD 12, LOCAL_NED 1, LOCAL_FRD 20 are supported)";
    return false;
  }
  Eigen::Quaterniond q_NED_FRD;
  if (!checkQuaternion("ODOMETRY.q", in.q, limits.quaternion_tolerance, &q_NED_FRD, why)) return false;
  const Eigen::Vector3d p_NED(in.x, in.y, in.z), v(in.vx, in.vy, in.vz),
      w_FRD(in.rollspeed, in.pitchspeed, in.yawspeed);
  if (!checkVector("ODOMETRY.position", p_NED, limits.max_position, "m", why) ||
      !checkVector("ODOMETRY.velocity", v, limits.max_velocity, "m/s", why) ||
      !checkVector("ODOMETRY.rates", w_FRD, limits.max_body_rate, "rad/s", why))
    return false;
  VehicleStateEnu s;
  s.p_W = nedToEnu(p_NED);
  s.q_W_B = attitudeToEnuFlu(q_NED_FRD);
  if (in.child_frame_id == kMavFrameBodyFrd) {
    s.v_B = frdToFlu(v);
  } else if (in.child_frame_id == kMavFrameLocalNed) {  // world velocity: v_B = R_W_B^T v_W
    s.v_B = s.q_W_B.conjugate() * nedToEnu(v);
  } else {
    // MAV_FRAME_LOCAL_FRD (common.xml): x forward "aligned to the front of the vehicle in the
    // horizontal plane", y right, z down: NED turned by the heading psi about down,
    // v_NED = Rz(psi) v_FRD. Read as NED it would come out rotated by the yaw.
    const Eigen::Matrix3d R = q_NED_FRD.toRotationMatrix();
    const double cos_psi_h = R(0, 0), sin_psi_h = R(1, 0);  // body x projected on the horizontal
    const double h = std::hypot(cos_psi_h, sin_psi_h);
    if (h < 1e-3) {
      *why = "ODOMETRY.child_frame_id = 20 (MAV_FRAME_LOCAL_FRD) velocity cannot be used: the heading "
             "is undefined with body x vertical" + fmt(" (horizontal part %g)", h);
      return false;
    }
    const double c = cos_psi_h / h, sn = sin_psi_h / h;
    const Eigen::Vector3d v_NED(c * v.x() - sn * v.y(), sn * v.x() + c * v.y(), v.z());
    s.v_B = s.q_W_B.conjugate() * nedToEnu(v_NED);
  }
  s.omega_B = frdToFlu(w_FRD);
  *out = s;
  return true;
}

bool decodeAttitudePosition(const AttitudeNed& att, const LocalPositionNed& pos,
                            const BoardLimits& limits, VehicleStateEnu* out, std::string* why) {
  Eigen::Quaterniond q_NED_FRD;
  if (!checkQuaternion("ATTITUDE_QUATERNION.q", att.q, limits.quaternion_tolerance, &q_NED_FRD, why))
    return false;
  const Eigen::Vector3d p_NED(pos.x, pos.y, pos.z), v_NED(pos.vx, pos.vy, pos.vz),
      w_FRD(att.rollspeed, att.pitchspeed, att.yawspeed);
  if (!checkVector("LOCAL_POSITION_NED.position", p_NED, limits.max_position, "m", why) ||
      !checkVector("LOCAL_POSITION_NED.velocity", v_NED, limits.max_velocity, "m/s", why) ||
      !checkVector("ATTITUDE_QUATERNION.rates", w_FRD, limits.max_body_rate, "rad/s", why))
    return false;
  VehicleStateEnu s;
  s.p_W = nedToEnu(p_NED);
  s.q_W_B = attitudeToEnuFlu(q_NED_FRD);
  s.v_B = s.q_W_B.conjugate() * nedToEnu(v_NED);
  s.omega_B = frdToFlu(w_FRD);
  *out = s;
  return true;
}

bool decodeImu(const std::array<float, 3>& acc_FRD, const std::array<float, 3>& gyro_FRD,
               const BoardLimits& limits, ImuFlu* out, std::string* why) {
  const Eigen::Vector3d a(acc_FRD[0], acc_FRD[1], acc_FRD[2]), g(gyro_FRD[0], gyro_FRD[1], gyro_FRD[2]);
  if (!checkVector("HIGHRES_IMU.acc", a, limits.max_acceleration, "m/s^2", why) ||
      !checkVector("HIGHRES_IMU.gyro", g, limits.max_body_rate, "rad/s", why))
    return false;
  out->accel_B = frdToFlu(a);
  out->gyro_B = frdToFlu(g);
  return true;
}

bool decodeEscStatus(uint8_t first_index, const std::array<int32_t, 4>& rpm, const MotorMap& map,
                     double max_rpm, Eigen::VectorXd* omega, int* updated, std::string* why) {
  for (int j = 0; j < 4; ++j) {
    if (std::abs(static_cast<double>(rpm[j])) > max_rpm) {
      *why = "ESC_STATUS.rpm[" + std::to_string(j) + "] = " + std::to_string(rpm[j]) +
             fmt(" exceeds %g rpm", max_rpm);
      return false;
    }
  }
  int n = 0;
  for (size_t i = 0; i < map.motor_of_rotor.size() && i < static_cast<size_t>(omega->size()); ++i) {
    const int j = map.motor_of_rotor[i] - static_cast<int>(first_index);
    if (j < 0 || j >= 4) continue;
    // MAVLink rpm is signed by direction; the topic contract carries the magnitude (the spin
    // direction is a property of the rotor).
    (*omega)(i) = std::abs(static_cast<double>(rpm[j])) * 2.0 * M_PI / 60.0;
    ++n;
  }
  *updated = n;
  return true;
}

bool encodeMotorCommand(const Eigen::VectorXd& omega, const MotorMap& map, const ThrustCurve& curve,
                        std::array<float, 8>* controls, std::string* why) {
  if (omega.size() != static_cast<int>(map.motor_of_rotor.size())) {
    *why = "angular_velocities has " + std::to_string(omega.size()) + " entries, expected " +
           std::to_string(map.motor_of_rotor.size());
    return false;
  }
  const double omega_max = curve.params().omega_max;
  std::array<float, 8> c{};
  for (int i = 0; i < omega.size(); ++i) {
    if (!std::isfinite(omega(i))) {
      *why = "angular_velocities[" + std::to_string(i) + "] is not finite";
      return false;
    }
    if (omega(i) < 0.0 || omega(i) > 1.1 * omega_max) {
      *why = "angular_velocities[" + std::to_string(i) + "] = " + fmt("%g", omega(i)) +
             fmt(" rad/s outside [0, 1.1 * omega_max = %g]", 1.1 * omega_max);
      return false;
    }
    c[map.motor_of_rotor[i]] = static_cast<float>(curve.normalisedFromOmega(omega(i)));
  }
  *controls = c;
  return true;
}

bool encodeAttitudeCommand(const Eigen::Quaterniond& q_W_B, const Eigen::Vector3d& omega_B,
                           const Eigen::Vector3d& force_B, const ThrustCurve& curve,
                           const AttitudeLimits& limits, AttitudeTargetNed* out, std::string* why) {
  const std::array<float, 4> qf{{static_cast<float>(q_W_B.w()), static_cast<float>(q_W_B.x()),
                                 static_cast<float>(q_W_B.y()), static_cast<float>(q_W_B.z())}};
  if (!finiteAll({q_W_B.w(), q_W_B.x(), q_W_B.y(), q_W_B.z()})) {
    *why = "orientation is not finite";
    return false;
  }
  Eigen::Quaterniond q;
  if (!checkQuaternion("orientation", qf, limits.quaternion_tolerance, &q, why)) return false;
  q = q_W_B.normalized();
  if (!checkVector("body_rate", omega_B, limits.max_body_rate, "rad/s", why)) return false;
  const double max_thrust = curve.params().max_thrust;
  if (!checkVector("thrust", force_B, 1.5 * max_thrust, "N (1.5 * max_thrust)", why)) return false;
  if (force_B.z() < 0.0) {
    *why = "thrust[2] = " + fmt("%g", force_B.z()) + " N is downward (a multirotor cannot)";
    return false;
  }
  AttitudeTargetNed t;
  const Eigen::Quaterniond q_NED_FRD = attitudeToNedFrd(q);
  t.q = {{static_cast<float>(q_NED_FRD.w()), static_cast<float>(q_NED_FRD.x()),
          static_cast<float>(q_NED_FRD.y()), static_cast<float>(q_NED_FRD.z())}};
  const Eigen::Vector3d rate_FRD = fluToFrd(omega_B);
  const Eigen::Vector3d force_FRD = fluToFrd(force_B);
  for (int i = 0; i < 3; ++i) {
    t.body_rate[i] = static_cast<float>(rate_FRD(i));
    t.thrust_body[i] = static_cast<float>(curve.normalisedFromForce(force_FRD(i)));
  }
  t.thrust = static_cast<float>(curve.normalisedFromForce(force_B.z()));
  *out = t;
  return true;
}

}  // namespace bridge
}  // namespace aerial_phri
