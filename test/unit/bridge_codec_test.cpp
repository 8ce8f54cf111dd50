// Board values <-> topic contract: frames on every axis, range checks naming the field.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "aerial_phri/bridge/board_codec.h"
#include "aerial_phri/bridge/frame_conversions.h"
#include "aerial_phri/common/so3.h"

using namespace aerial_phri;
using namespace aerial_phri::bridge;

namespace {
std::array<float, 4> wxyz(const Eigen::Quaterniond& q) {
  return {{float(q.w()), float(q.x()), float(q.y()), float(q.z())}};
}
}  // namespace

TEST(BridgeCodec, OdometryEveryAxis) {
  OdometryNed o;
  o.x = 1.0f;   // north
  o.y = 2.0f;   // east
  o.z = -3.0f;  // 3 m up
  // Nose east, level: the ENU identity attitude.
  o.q = wxyz(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())));
  o.vx = 0.5f;  // forward
  o.vy = 0.25f;  // right
  o.vz = -0.125f;  // up (FRD z down)
  o.rollspeed = 0.1f, o.pitchspeed = 0.2f, o.yawspeed = 0.3f;
  VehicleStateEnu s;
  std::string why;
  ASSERT_TRUE(decodeOdometry(o, BoardLimits(), &s, &why)) << why;
  EXPECT_NEAR(s.p_W.x(), 2.0, 1e-6);   // east
  EXPECT_NEAR(s.p_W.y(), 1.0, 1e-6);   // north
  EXPECT_NEAR(s.p_W.z(), 3.0, 1e-6);   // up
  EXPECT_NEAR(std::abs(s.q_W_B.w()), 1.0, 1e-6);
  EXPECT_NEAR(s.v_B.x(), 0.5, 1e-6);    // forward
  EXPECT_NEAR(s.v_B.y(), -0.25, 1e-6);  // left
  EXPECT_NEAR(s.v_B.z(), 0.125, 1e-6);  // up
  EXPECT_NEAR(s.omega_B.x(), 0.1, 1e-6);
  EXPECT_NEAR(s.omega_B.y(), -0.2, 1e-6);
  EXPECT_NEAR(s.omega_B.z(), -0.3, 1e-6);
}

TEST(BridgeCodec, WorldFrameVelocityIsRotatedIntoTheBody) {
  OdometryNed o;
  o.child_frame_id = kMavFrameLocalNed;
  // Nose north (ENU yaw +90 deg), moving north at 1 m/s: body forward.
  o.vx = 1.0f;
  VehicleStateEnu s;
  std::string why;
  ASSERT_TRUE(decodeOdometry(o, BoardLimits(), &s, &why)) << why;
  EXPECT_NEAR(s.v_B.x(), 1.0, 1e-6);
  EXPECT_NEAR(s.v_B.y(), 0.0, 1e-6);
  // And the same from ATTITUDE_QUATERNION + LOCAL_POSITION_NED, moving east: body right (-y FLU).
  AttitudeNed a;
  LocalPositionNed p;
  p.vy = 2.0f;
  p.z = -1.0f;
  ASSERT_TRUE(decodeAttitudePosition(a, p, BoardLimits(), &s, &why)) << why;
  EXPECT_NEAR(s.v_B.y(), -2.0, 1e-6);
  EXPECT_NEAR(s.p_W.z(), 1.0, 1e-6);
}

TEST(BridgeCodec, LocalFrdVelocityIsTurnedByTheHeading) {
  // Given ODOMETRY with child_frame_id MAV_FRAME_LOCAL_FRD (20: forward = the vehicle's front in
  // the horizontal plane, right, down) and a board attitude with yaw 1.2 rad, roll 0.3, pitch -0.2
  // (NED, Z-Y-X), when decoded, then the velocity seen in the world is the heading frame's
  // velocity turned by the yaw about down: forward 1 m/s, right 0.5, down -0.2 in that frame is
  // north cos(psi) - 0.5 sin(psi), east sin(psi) + 0.5 cos(psi), up 0.2 (read as NED, the old
  // reading, it would be north 1, east 0.5: 1.2 rad off).
  const double psi = 1.2, theta = -0.2, phi = 0.3;
  const Eigen::Quaterniond q_NED_FRD = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX());
  OdometryNed o;
  o.frame_id = kMavFrameLocalNed;
  o.child_frame_id = kMavFrameLocalFrd;
  o.q = wxyz(q_NED_FRD);
  o.vx = 1.0f, o.vy = 0.5f, o.vz = -0.2f;
  VehicleStateEnu s;
  std::string why;
  ASSERT_TRUE(decodeOdometry(o, BoardLimits(), &s, &why)) << why;
  const Eigen::Vector3d v_W = s.q_W_B * s.v_B;  // ENU
  const double north = std::cos(psi) - 0.5 * std::sin(psi), east = std::sin(psi) + 0.5 * std::cos(psi);
  EXPECT_NEAR(v_W.x(), east, 1e-6);
  EXPECT_NEAR(v_W.y(), north, 1e-6);
  EXPECT_NEAR(v_W.z(), 0.2, 1e-6);
  // Nose straight up (pitch +90 deg): no heading, the velocity is refused naming the frame.
  o.q = wxyz(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY())));
  EXPECT_FALSE(decodeOdometry(o, BoardLimits(), &s, &why));
  EXPECT_NE(why.find("MAV_FRAME_LOCAL_FRD"), std::string::npos) << why;
}

TEST(BridgeCodec, BadOdometryIsRejectedNamingTheField) {
  VehicleStateEnu s;
  s.p_W = Eigen::Vector3d(9, 9, 9);
  std::string why;
  OdometryNed o;
  o.q = {{0.3f, 0.0f, 0.0f, 0.0f}};
  EXPECT_FALSE(decodeOdometry(o, BoardLimits(), &s, &why));
  EXPECT_NE(why.find("ODOMETRY.q is not a unit quaternion"), std::string::npos) << why;
  o = OdometryNed();
  o.vy = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(decodeOdometry(o, BoardLimits(), &s, &why));
  EXPECT_EQ(why, "ODOMETRY.velocity[1] is not finite");
  o = OdometryNed();
  o.x = 1e6f;
  EXPECT_FALSE(decodeOdometry(o, BoardLimits(), &s, &why));
  EXPECT_NE(why.find("ODOMETRY.position[0]"), std::string::npos) << why;
  o = OdometryNed();
  o.frame_id = 8;  // MAV_FRAME_BODY_NED: not a world frame
  EXPECT_FALSE(decodeOdometry(o, BoardLimits(), &s, &why));
  EXPECT_NE(why.find("ODOMETRY.frame_id = 8"), std::string::npos) << why;
  EXPECT_EQ(s.p_W, Eigen::Vector3d(9, 9, 9));  // untouched
}

TEST(BridgeCodec, ImuAxes) {
  ImuFlu imu;
  std::string why;
  ASSERT_TRUE(decodeImu({{0.1f, 0.2f, -9.81f}}, {{0.01f, 0.02f, 0.03f}}, BoardLimits(), &imu, &why));
  EXPECT_NEAR(imu.accel_B.x(), 0.1, 1e-6);
  EXPECT_NEAR(imu.accel_B.y(), -0.2, 1e-6);
  EXPECT_NEAR(imu.accel_B.z(), 9.81, 1e-5);  // at rest the specific force points up
  EXPECT_NEAR(imu.gyro_B.y(), -0.02, 1e-6);
  EXPECT_NEAR(imu.gyro_B.z(), -0.03, 1e-6);
  EXPECT_FALSE(decodeImu({{0, 0, 1e5f}}, {{0, 0, 0}}, BoardLimits(), &imu, &why));
  EXPECT_NE(why.find("HIGHRES_IMU.acc[2]"), std::string::npos);
}

TEST(BridgeCodec, EscStatusToRotorSpeeds) {
  MotorMap map{{4, 0, 1, 2, 3, 5}};  // rotor 0 is board output 4
  Eigen::VectorXd omega = Eigen::VectorXd::Zero(6);
  int updated = 0;
  std::string why;
  ASSERT_TRUE(decodeEscStatus(0, {{600, -1200, 3000, 60}}, map, 20000, &omega, &updated, &why));
  EXPECT_EQ(updated, 4);
  EXPECT_NEAR(omega(1), 600 * 2 * M_PI / 60, 1e-9);
  EXPECT_NEAR(omega(2), 1200 * 2 * M_PI / 60, 1e-9);  // magnitude (reverse rotation negative rpm)
  EXPECT_NEAR(omega(4), 60 * 2 * M_PI / 60, 1e-9);
  EXPECT_EQ(omega(0), 0.0);
  ASSERT_TRUE(decodeEscStatus(4, {{6000, 1000, 0, 0}}, map, 20000, &omega, &updated, &why));
  EXPECT_EQ(updated, 2);
  EXPECT_NEAR(omega(0), 6000 * 2 * M_PI / 60, 1e-9);
  EXPECT_NEAR(omega(5), 1000 * 2 * M_PI / 60, 1e-9);
  EXPECT_FALSE(decodeEscStatus(0, {{0, 0, 2000000, 0}}, map, 20000, &omega, &updated, &why));
  EXPECT_NE(why.find("ESC_STATUS.rpm[2]"), std::string::npos);
}

TEST(BridgeCodec, MotorCommandThroughMapAndCurve) {
  MotorMap map{{1, 0, 3, 2}};
  ThrustCurve curve({1000.0, 1.0, 0.0});
  std::array<float, 8> c;
  std::string why;
  Eigen::VectorXd omega(4);
  omega << 100, 200, 300, 1050;  // the last saturates (within 1.1 omega_max)
  ASSERT_TRUE(encodeMotorCommand(omega, map, curve, &c, &why)) << why;
  EXPECT_NEAR(c[1], 0.1, 1e-6);
  EXPECT_NEAR(c[0], 0.2, 1e-6);
  EXPECT_NEAR(c[3], 0.3, 1e-6);
  EXPECT_NEAR(c[2], 1.0, 1e-6);
  EXPECT_EQ(c[4], 0.0f);
  omega(2) = -1.0;
  EXPECT_FALSE(encodeMotorCommand(omega, map, curve, &c, &why));
  EXPECT_NE(why.find("angular_velocities[2]"), std::string::npos);
  omega(2) = NAN;
  EXPECT_FALSE(encodeMotorCommand(omega, map, curve, &c, &why));
  EXPECT_EQ(why, "angular_velocities[2] is not finite");
  EXPECT_FALSE(encodeMotorCommand(Eigen::VectorXd::Zero(3), map, curve, &c, &why));
  EXPECT_EQ(why, "angular_velocities has 3 entries, expected 4");
}

TEST(BridgeCodec, AttitudeCommandEveryAxis) {
  ThrustCurve curve({754.0, 1.0, 40.0});  // k = 1: u = sqrt(F / F_max)
  AttitudeLimits limits;
  AttitudeTargetNed t;
  std::string why;
  const Eigen::Quaterniond q_W_B(rotationFromRollPitchYaw(0.1, 0.2, 0.3));
  ASSERT_TRUE(encodeAttitudeCommand(q_W_B, {0.5, 0.6, 0.7}, {4.0, -10.0, 10.0}, curve, limits, &t, &why)) << why;
  const Eigen::Quaterniond q_NED_FRD(t.q[0], t.q[1], t.q[2], t.q[3]);
  EXPECT_NEAR(std::abs(attitudeToEnuFlu(q_NED_FRD).dot(q_W_B)), 1.0, 1e-6);
  EXPECT_NEAR(t.body_rate[0], 0.5, 1e-6);
  EXPECT_NEAR(t.body_rate[1], -0.6, 1e-6);
  EXPECT_NEAR(t.body_rate[2], -0.7, 1e-6);
  EXPECT_NEAR(t.thrust_body[0], std::sqrt(0.1), 1e-6);   // forward
  EXPECT_NEAR(t.thrust_body[1], std::sqrt(0.25), 1e-6);  // FLU -y (right) is FRD +y
  EXPECT_NEAR(t.thrust_body[2], -std::sqrt(0.25), 1e-6); // up is FRD -z
  EXPECT_NEAR(t.thrust, std::sqrt(0.25), 1e-6);
  EXPECT_FALSE(encodeAttitudeCommand(q_W_B, {0, 0, 30}, {0, 0, 10}, curve, limits, &t, &why));
  EXPECT_NE(why.find("body_rate[2]"), std::string::npos);
  EXPECT_FALSE(encodeAttitudeCommand(q_W_B, {0, 0, 0}, {0, 0, 61}, curve, limits, &t, &why));
  EXPECT_NE(why.find("thrust[2]"), std::string::npos);
  EXPECT_FALSE(encodeAttitudeCommand(q_W_B, {0, 0, 0}, {0, 0, -1}, curve, limits, &t, &why));
  EXPECT_NE(why.find("downward"), std::string::npos);
  EXPECT_FALSE(encodeAttitudeCommand(Eigen::Quaterniond(0.2, 0, 0, 0), {0, 0, 0}, {0, 0, 1}, curve,
                                     limits, &t, &why));
  EXPECT_NE(why.find("orientation is not a unit quaternion"), std::string::npos);
}
