#pragma once
/**
 * @file attitude_target.h
 * @brief A MAVLink SET_ATTITUDE_TARGET as a flight board reads it -> the board's setpoint in the
 *        topic contract's frames (world ENU, body FLU) and units (N, rad/s).
 *
 * Fields (common.xml, SET_ATTITUDE_TARGET; the bridge encodes them in board_codec.h):
 *   q: q_NED_FRD (w, x, y, z); body_roll/pitch/yaw_rate: FRD, rad/s; thrust: collective in [0, 1];
 *   thrust_body[3] (MAVLink 2 extension): FRD, each in [-1, 1] (up is -z);
 *   type_mask (ATTITUDE_TARGET_TYPEMASK): 1, 2, 4 body roll/pitch/yaw rate ignored, 32
 *   THRUST_BODY_SET (use thrust_body, else thrust along body up), 64 THROTTLE_IGNORE (refused
 *   here: the board would need a thrust it was not given), 128 ATTITUDE_IGNORE (rates only).
 * Normalised thrust -> newtons through the board's thrust curve (thrust_curve.h, the bridge's
 * inverse): |F| = max_thrust f(|u|), sign kept, per body axis.
 */
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aerial_phri/bridge/board_codec.h"
#include "aerial_phri/bridge/thrust_curve.h"

namespace aerial_phri {
namespace board {

/// ATTITUDE_TARGET_TYPEMASK bits (common.xml).
constexpr uint8_t kTypeMaskRollRateIgnore = 1;
constexpr uint8_t kTypeMaskPitchRateIgnore = 2;
constexpr uint8_t kTypeMaskYawRateIgnore = 4;
constexpr uint8_t kTypeMaskThrustBodySet = 32;
constexpr uint8_t kTypeMaskThrottleIgnore = 64;
constexpr uint8_t kTypeMaskAttitudeIgnore = 128;

/// What the board's controller flies (flight_board.h).
struct AttitudeSetpoint {
  bool attitude_valid = true;                                  ///< false: rates only
  Eigen::Quaterniond q_W_Bd = Eigen::Quaterniond::Identity();  ///< world ENU <- desired body FLU
  /// Desired body rate, rad/s, in the desired body frame B_d (per axis valid flag).
  Eigen::Vector3d omega_Bd = Eigen::Vector3d::Zero();
  Eigen::Matrix<bool, 3, 1> rate_valid = Eigen::Matrix<bool, 3, 1>::Constant(true);
  /// Force on the vehicle at the CoM, N, body FLU (a collective thrust: (0, 0, T)).
  Eigen::Vector3d thrust_B = Eigen::Vector3d::Zero();
};

struct AttitudeTargetLimits {
  double max_body_rate = 20.0;        ///< rad/s per axis; beyond is refused
  double quaternion_tolerance = 0.05;  ///< | |q| - 1 | accepted, then normalised
};

/**
 * Decodes the fields (t.q, t.body_rate, t.thrust, t.thrust_body as the bridge fills
 * bridge::AttitudeTargetNed) with type_mask. False (out untouched) with *why naming the field for
 * a non-finite value, a non-unit quaternion, a rate beyond the limit, a thrust outside [0, 1]
 * (thrust_body outside [-1, 1]) or THROTTLE_IGNORE.
 */
bool decodeAttitudeTarget(const bridge::AttitudeTargetNed& t, uint8_t type_mask,
                          const bridge::ThrustCurve& curve, const AttitudeTargetLimits& limits,
                          AttitudeSetpoint* out, std::string* why);

}  // namespace board
}  // namespace aerial_phri
