// The PX4-shaped flight-board attitude level (include/aerial_phri/board/): each stage against its
// closed form, the allocation against the vehicle's wrench map, and the whole board flying the
// shipped vehicles' rigid-body + motor model (rk4Step at 1 kHz, board at 500 Hz, one-period
// command delay: the lockstep simulator's timing).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "aerial_phri/board/attitude_control.h"
#include "aerial_phri/board/attitude_target.h"
#include "aerial_phri/board/board_params.h"
#include "aerial_phri/board/control_allocator.h"
#include "aerial_phri/board/flight_board.h"
#include "aerial_phri/board/rate_control.h"
#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/allocator.h"
#include "aerial_phri/dynamics/rk4_integrator.h"
#include "test_vehicles.h"

namespace aerial_phri {
namespace board {
namespace {

Eigen::Quaterniond rpyQuat(double r, double p, double y) {
  return Eigen::Quaterniond(rotationFromRollPitchYaw(r, p, y));
}

// The P law alone: no reference model, the setpoint's body rate fed forward in full.
BoardParams lawOnly() {
  BoardParams p;
  p.ref_w_n = 0.0;
  p.setpoint_rate_ff = 1.0;
  return p;
}

BoardParams shipped(const std::string& vehicle) {
  BoardParams p;
  const std::string err = loadBoardParams(std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/board_" + vehicle + ".yaml", &p);
  EXPECT_EQ(err, "");
  return p;
}

// --- parameters -------------------------------------------------------------------------------

TEST(BoardParams, NamesRangesAndFiles) {
  BoardParams p;
  std::string why;
  EXPECT_TRUE(p.set("MC_PITCHRATE_I", 3.5, &why));
  EXPECT_DOUBLE_EQ(p.rate_i.y(), 3.5);
  EXPECT_DOUBLE_EQ(p.get("MC_PITCHRATE_I"), 3.5);
  EXPECT_FALSE(p.set("MC_ROLL_P", 0.0, &why));
  EXPECT_EQ(why, "MC_ROLL_P = 0 must be in (0, 100] 1/s");
  EXPECT_FALSE(p.set("MC_ROLLRATE_P", NAN, &why));
  EXPECT_FALSE(p.set("MC_ROLL_GAIN", 1.0, &why));
  EXPECT_EQ(why, "MC_ROLL_GAIN is not a board parameter (see board_params.h)");
  EXPECT_EQ(p.validate("board/"), "");
  p.yaw_weight = 2.0;
  EXPECT_EQ(p.validate("board/"), "board/MC_YAW_WEIGHT = 2 must be in [0, 1]");
  for (const char* v : {"hexarotor_tilted", "crazyflie_plus", "crazyflie_x"}) {
    const BoardParams s = shipped(v);
    EXPECT_EQ(s.validate(""), "") << v;
  }
  EXPECT_NE(loadBoardParams("/nonexistent.yaml", &p), "");
}

// --- attitude P law ---------------------------------------------------------------------------

TEST(AttitudeControl, RateSetpointForKnownErrors) {
  BoardParams p = lawOnly();
  p.attitude_p = Eigen::Vector3d(6.0, 5.0, 3.0);
  p.yaw_weight = 0.5;
  p.rate_max = Eigen::Vector3d::Constant(50.0);
  AttitudeControl a(p);
  // Given a pure roll error of 0.1 rad, then the rate setpoint is MC_ROLL_P * 2 sin(0.05) on x.
  ASSERT_TRUE(a.update(Eigen::Quaterniond::Identity(), rpyQuat(0.1, 0, 0), Eigen::Vector3d::Zero(), 0.0));
  EXPECT_NEAR(a.rateSetpoint_B().x(), 6.0 * 2.0 * std::sin(0.05), 1e-12);
  EXPECT_NEAR(a.rateSetpoint_B().tail<2>().norm(), 0.0, 1e-12);
  // A pure yaw error psi is scaled by the weight and the gain divided by it:
  // rate_z = (MC_YAW_P / w) 2 sin(w psi / 2) (~ MC_YAW_P psi for small psi).
  ASSERT_TRUE(a.update(Eigen::Quaterniond::Identity(), rpyQuat(0, 0, 0.4), Eigen::Vector3d::Zero(), 0.0));
  EXPECT_NEAR(a.rateSetpoint_B().z(), 3.0 / 0.5 * 2.0 * std::sin(0.5 * 0.4 / 2.0), 1e-12);
  EXPECT_NEAR(a.rateSetpoint_B().head<2>().norm(), 0.0, 1e-12);
  // Tilt before yaw: with yaw weight 0 a combined error corrects only the tilt, exactly the
  // rotation taking the body z axis to the desired one (expressed in the body).
  p.yaw_weight = 0.0;
  a.setParams(p);
  const Eigen::Quaterniond q = rpyQuat(0.05, -0.1, 0.3), qd = rpyQuat(-0.2, 0.1, -0.5);
  ASSERT_TRUE(a.update(q, qd, Eigen::Vector3d::Zero(), 0.0));
  const Eigen::Quaterniond tilt = q.inverse() * Eigen::Quaterniond::FromTwoVectors(q * Eigen::Vector3d::UnitZ(), qd * Eigen::Vector3d::UnitZ()) * q;
  Eigen::Vector3d e_tilt = 2.0 * (tilt.w() < 0 ? -1.0 : 1.0) * tilt.vec();
  EXPECT_NEAR((a.error_B() - e_tilt).norm(), 0.0, 1e-12);
  EXPECT_NEAR(a.error_B().z(), 0.0, 1e-12);  // a pure tilt has no body-z component
  // Yaw weight 1 (fully actuated): the error is the full rotation q^-1 qd.
  p.yaw_weight = 1.0;
  a.setParams(p);
  ASSERT_TRUE(a.update(q, qd, Eigen::Vector3d::Zero(), 0.0));
  Eigen::Quaterniond qe = q.inverse() * qd;
  EXPECT_NEAR((a.error_B() - 2.0 * (qe.w() < 0 ? -1.0 : 1.0) * qe.vec()).norm(), 0.0, 1e-12);
}

TEST(AttitudeControl, FeedForwardLimitsAndBadInput) {
  BoardParams p = lawOnly();
  p.rate_max = Eigen::Vector3d(1.0, 2.0, 0.5);
  AttitudeControl a(p);
  // On the setpoint, the rate setpoint is the feed-forward rotated from B_d into B (= itself).
  const Eigen::Quaterniond qd = rpyQuat(0.2, -0.1, 1.0);
  ASSERT_TRUE(a.update(qd, qd, Eigen::Vector3d(0.3, -0.2, 0.1), 0.0));
  EXPECT_NEAR((a.rateSetpoint_B() - Eigen::Vector3d(0.3, -0.2, 0.1)).norm(), 0.0, 1e-12);
  // Off the setpoint, the feed-forward is R_B^T R_Bd omega_ff.
  p.attitude_p = Eigen::Vector3d::Constant(1e-9);
  a.setParams(p);
  const Eigen::Quaterniond q = rpyQuat(0.0, 0.0, 1.0 + M_PI / 2);
  ASSERT_TRUE(a.update(q, qd, Eigen::Vector3d(0.3, 0.0, 0.0), 0.0));
  const Eigen::Vector3d expected = (q.inverse() * qd) * Eigen::Vector3d(0.3, 0.0, 0.0);
  EXPECT_NEAR((a.rateSetpoint_B() - expected).norm(), 0.0, 1e-6);
  // A large error is limited per axis.
  p.attitude_p = Eigen::Vector3d::Constant(50.0);
  a.setParams(p);
  ASSERT_TRUE(a.update(Eigen::Quaterniond::Identity(), rpyQuat(1.0, -1.0, 1.0), Eigen::Vector3d::Zero(), 0.0));
  EXPECT_DOUBLE_EQ(std::abs(a.rateSetpoint_B().x()), 1.0);
  EXPECT_DOUBLE_EQ(std::abs(a.rateSetpoint_B().y()), 2.0);
  EXPECT_DOUBLE_EQ(std::abs(a.rateSetpoint_B().z()), 0.5);
  // Upside down (thrust axes opposite): the full setpoint is used, output finite.
  ASSERT_TRUE(a.update(rpyQuat(M_PI, 0, 0), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.0));
  EXPECT_TRUE(a.rateSetpoint_B().allFinite());
  EXPECT_GT(a.rateSetpoint_B().norm(), 0.4);
  // Non-finite or non-unit input: refused, output kept.
  const Eigen::Vector3d before = a.rateSetpoint_B();
  EXPECT_FALSE(a.update(Eigen::Quaterniond(NAN, 0, 0, 0), qd, Eigen::Vector3d::Zero(), 0.0));
  EXPECT_EQ(a.rejectReason(), "attitude q_W_B is not a finite unit quaternion");
  EXPECT_FALSE(a.update(qd, Eigen::Quaterniond(2, 0, 0, 0), Eigen::Vector3d::Zero(), 0.0));
  EXPECT_FALSE(a.update(qd, qd, Eigen::Vector3d(0, NAN, 0), 0.0));
  EXPECT_FALSE(a.update(qd, qd, Eigen::Vector3d::Zero(), -0.1));
  EXPECT_EQ(a.rateSetpoint_B(), before);
}

TEST(AttitudeControl, ReferenceModelIsCriticallyDamped) {
  // Given a roll step s of the setpoint at t = 0, the reference model's angle follows the closed
  // form of a critically damped second-order system, s (1 - (1 + w t) e^(-w t)), and its rate
  // s w^2 t e^(-w t), at every step (exact discretisation; the model runs on the tangent error
  // 2 sin(angle / 2), so the closed form holds to O(s^3): s = 2 mrad keeps that below 1e-9).
  BoardParams p;
  p.ref_w_n = 7.0;
  p.ref_ff = 1.0;
  p.ref_ff_max = 0.0;
  AttitudeControl a(p);
  const double s = 0.002, w = 7.0, dt = 0.002;
  ASSERT_TRUE(a.update(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.0));
  Eigen::Quaterniond q_d = rpyQuat(s, 0, 0);
  double worst = 0.0, worst_rate = 0.0, peak_rate = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    ASSERT_TRUE(a.update(Eigen::Quaterniond::Identity(), q_d, Eigen::Vector3d::Zero(), dt));
    const double t = k * dt;
    const double angle = Eigen::AngleAxisd(a.referenceAttitude()).angle();
    worst = std::max(worst, std::abs(angle - s * (1.0 - (1.0 + w * t) * std::exp(-w * t))));
    worst_rate = std::max(worst_rate, std::abs(a.referenceCorrectionRate().x() - s * w * w * t * std::exp(-w * t)));
    peak_rate = std::max(peak_rate, a.referenceCorrectionRate().x());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_rate, 1e-9);
  EXPECT_NEAR(peak_rate, s * w / M_E, 1e-5);  // at t = 1 / w
  q_d = rpyQuat(0.2, 0, 0);
  // The P law tracks the model, not the raw setpoint: at the start it asks for the model's rate.
  AttitudeControl b(p);
  ASSERT_TRUE(b.update(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.0));
  ASSERT_TRUE(b.update(Eigen::Quaterniond::Identity(), q_d, Eigen::Vector3d::Zero(), dt));
  EXPECT_LT(b.rateSetpoint_B().x(), 0.05 * p.attitude_p.x() * 0.2);
  // The setpoint's body rate moves the model when BOARD_SP_RATE_FF = 1, is ignored when 0.
  p.setpoint_rate_ff = 0.0;
  AttitudeControl c(p);
  ASSERT_TRUE(c.update(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.0));
  ASSERT_TRUE(c.update(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 0, 0), dt));
  EXPECT_EQ(c.rateSetpoint_B().norm(), 0.0);
  p.setpoint_rate_ff = 1.0;
  c.setParams(p);
  ASSERT_TRUE(c.update(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 0, 0), dt));
  EXPECT_NEAR(c.rateSetpoint_B().x(), 1.0, 0.05);
}

// --- rate PID ---------------------------------------------------------------------------------

TEST(RateControl, PidTermsAgainstClosedForms) {
  BoardParams p;
  p.rate_p = Eigen::Vector3d(20, 10, 5);
  p.rate_i = Eigen::Vector3d(8, 0, 0);
  p.rate_d = Eigen::Vector3d(0, 0.5, 0);
  p.rate_ff = Eigen::Vector3d(0, 0, 2);
  p.rate_k = Eigen::Vector3d(1.5, 1, 1);
  p.rate_int_lim = Eigen::Vector3d(0.3, 5, 5);
  p.d_cutoff_hz = 30.0;
  RateControl r(p);
  const double dt = 0.002;
  // P and FF: alpha = K P e + FF sp on the first call (no integral yet, no derivative).
  ASSERT_TRUE(r.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0.2), 0.0));
  EXPECT_NEAR(r.angularAcceleration_B().x(), 1.5 * 20 * 0.1, 1e-12);
  EXPECT_NEAR(r.angularAcceleration_B().z(), 5 * 0.2 + 2 * 0.2, 1e-12);
  // I: a constant error e for N steps gives K I e N dt (below the limit), then holds at the limit.
  r.reset();
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(r.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0), dt));
  const double f = 1.0 - std::pow(0.1 / (400.0 * M_PI / 180.0), 2);  // PX4's i_factor
  EXPECT_NEAR(r.integral_B().x(), 10 * 1.5 * 8 * f * 0.1 * dt, 1e-12);
  for (int k = 0; k < 5000; ++k) ASSERT_TRUE(r.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0), dt));
  EXPECT_DOUBLE_EQ(r.integral_B().x(), 0.3);
  // Saturated positive: the integrator may only shrink.
  r.setSaturation(Eigen::Matrix<bool, 3, 1>(true, false, false), Eigen::Matrix<bool, 3, 1>::Constant(false));
  const double held = r.integral_B().x();
  ASSERT_TRUE(r.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0), dt));
  EXPECT_DOUBLE_EQ(r.integral_B().x(), held);
  ASSERT_TRUE(r.update(Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(0.1, 0, 0), dt));
  EXPECT_LT(r.integral_B().x(), held);
  // Disabled integration holds it.
  r.setIntegrationEnabled(false);
  const double held2 = r.integral_B().x();
  ASSERT_TRUE(r.update(Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(0.1, 0, 0), dt));
  EXPECT_DOUBLE_EQ(r.integral_B().x(), held2);
  // D on the measurement: a rate ramp omega_y = c t (setpoint following it, so P sees no error)
  // makes the filtered derivative converge to c: alpha_y -> -K D c. No kick from setpoint steps.
  r.reset();
  const double c = 3.0;
  for (int k = 0; k <= 500; ++k) {
    const double w = c * k * dt;
    ASSERT_TRUE(r.update(Eigen::Vector3d(0, w, 0), Eigen::Vector3d(0, w, 0), k == 0 ? 0.0 : dt));
  }
  EXPECT_NEAR(r.angularAcceleration_B().y(), -0.5 * c, 1e-6);
  r.reset();
  ASSERT_TRUE(r.update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0));
  ASSERT_TRUE(r.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1.0, 0), dt));
  EXPECT_NEAR(r.angularAcceleration_B().y(), 10 * 1.0, 1e-12);  // P only
  // Bad input refused.
  EXPECT_FALSE(r.update(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero(), dt));
  EXPECT_FALSE(r.update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), -1.0));
  EXPECT_EQ(r.rejectReason(), "dt must be finite and >= 0");
}

// --- allocation -------------------------------------------------------------------------------

TEST(ControlAllocator, ReproducesTheDemandedWrenchWhenFeasible) {
  // Hexarotor with a 3-D thrust: the achieved (force, torque) equals (thrust, I alpha) exactly.
  const VehicleParams hex = test::loadVehicle("hexarotor_tilted");
  ControlAllocator a(hex);
  const Eigen::Vector3d thrust(1.5, -2.0, 0.95 * hex.mass * 9.81), alpha(1.0, -2.0, 0.5);
  ASSERT_TRUE(a.allocate(thrust, alpha));
  Vector6d want;
  want << thrust, hex.inertia * alpha;
  EXPECT_LT((a.achievedWrench() - want).norm(), 1e-9 * want.norm());
  // And through the vehicle's own map: [F; H] Omega^2.
  const AllocationMatrix A(hex);
  EXPECT_LT((A.wrench(a.omega().cwiseAbs2()) - want).norm(), 1e-9 * want.norm());
  EXPECT_FALSE(a.saturationPositive().any() || a.saturationNegative().any());
  // Quadrotor with a scalar thrust along body z: same, lateral force zero.
  const VehicleParams quad = test::loadVehicle("crazyflie_plus");
  ControlAllocator b(quad);
  const Eigen::Vector3d tq(0, 0, 1.1 * quad.mass * 9.81), aq(20.0, -15.0, 5.0);
  ASSERT_TRUE(b.allocate(tq, aq));
  want << tq, quad.inertia * aq;
  EXPECT_LT((b.achievedWrench() - want).norm(), 1e-9 * want.norm());
  // Infeasible roll demand: clipped, flagged positive on roll only.
  ASSERT_TRUE(b.allocate(tq, Eigen::Vector3d(1e5, 0, 0)));
  EXPECT_TRUE(b.saturationPositive().x());
  EXPECT_FALSE(b.saturationNegative().x());
  EXPECT_LT(b.achievedWrench()(3), quad.inertia(0, 0) * 1e5);
  // Idle: every rotor stopped.
  b.idle();
  EXPECT_EQ(b.omega().norm(), 0.0);
  EXPECT_FALSE(b.allocate(tq, Eigen::Vector3d(NAN, 0, 0)));
}

// --- the wire's setpoint ----------------------------------------------------------------------

TEST(AttitudeTarget, DecodesWhatTheBridgeEncodes) {
  bridge::ThrustCurveParams cp;
  cp.omega_max = 754.0;
  cp.model_factor = 0.6;
  cp.max_thrust = 96.0;
  const bridge::ThrustCurve curve(cp);
  const Eigen::Quaterniond q = rpyQuat(0.2, -0.2, -0.52);
  const Eigen::Vector3d rate(0.3, -0.4, 0.5), force(2.0, -3.0, 28.0);
  bridge::AttitudeTargetNed t;
  std::string why;
  ASSERT_TRUE(bridge::encodeAttitudeCommand(q, rate, force, curve, bridge::AttitudeLimits(), &t, &why)) << why;
  AttitudeSetpoint s;
  // Fully actuated: thrust_body (FRD, normalised per axis through the curve) -> N, FLU.
  ASSERT_TRUE(decodeAttitudeTarget(t, kTypeMaskThrustBodySet, curve, AttitudeTargetLimits(), &s, &why)) << why;
  EXPECT_LT(s.q_W_Bd.angularDistance(q), 1e-6);  // float32 on the wire
  EXPECT_LT((s.omega_Bd - rate).norm(), 1e-6);
  EXPECT_LT((s.thrust_B - force).norm(), 1e-5 * force.norm());
  EXPECT_TRUE(s.attitude_valid && s.rate_valid.all());
  // Scalar thrust: along body z only.
  ASSERT_TRUE(decodeAttitudeTarget(t, 0, curve, AttitudeTargetLimits(), &s, &why));
  EXPECT_LT((s.thrust_B - Eigen::Vector3d(0, 0, force.z())).norm(), 1e-5 * force.z());
  // Ignore bits.
  ASSERT_TRUE(decodeAttitudeTarget(t, kTypeMaskYawRateIgnore | kTypeMaskAttitudeIgnore, curve, AttitudeTargetLimits(), &s, &why));
  EXPECT_FALSE(s.attitude_valid);
  EXPECT_FALSE(s.rate_valid.z());
  EXPECT_EQ(s.omega_Bd.z(), 0.0);
  // Refusals name the field.
  EXPECT_FALSE(decodeAttitudeTarget(t, kTypeMaskThrottleIgnore, curve, AttitudeTargetLimits(), &s, &why));
  bridge::AttitudeTargetNed bad = t;
  bad.q = {{0.5f, 0.0f, 0.0f, 0.0f}};
  EXPECT_FALSE(decodeAttitudeTarget(bad, 0, curve, AttitudeTargetLimits(), &s, &why));
  EXPECT_EQ(why, "SET_ATTITUDE_TARGET.q is not a unit quaternion (norm 0.5)");
  bad = t;
  bad.thrust = 1.5f;
  EXPECT_FALSE(decodeAttitudeTarget(bad, 0, curve, AttitudeTargetLimits(), &s, &why));
  EXPECT_EQ(why, "SET_ATTITUDE_TARGET.thrust = 1.5 must be in [0, 1]");
  bad = t;
  bad.body_rate[1] = NAN;
  EXPECT_FALSE(decodeAttitudeTarget(bad, 0, curve, AttitudeTargetLimits(), &s, &why));
  bad = t;
  bad.thrust_body[2] = -1.2f;
  EXPECT_FALSE(decodeAttitudeTarget(bad, kTypeMaskThrustBodySet, curve, AttitudeTargetLimits(), &s, &why));
}

// --- the whole board against physics ----------------------------------------------------------

struct BoardLoop {
  explicit BoardLoop(const std::string& vehicle)
      : model(test::loadVehicle(vehicle)), plant(model), board(model, shipped(vehicle)) {
    x.p_W = Eigen::Vector3d(0, 0, 1);
    // At rest with the rotors (and the pending command) at the speeds that carry the weight.
    Allocator hover(model);
    Vector6d w = Vector6d::Zero();
    w(2) = model.mass * 9.81;
    EXPECT_TRUE(hover.allocate(w));
    x.rotor_speeds = pending = hover.omega();
  }
  /// Flies the setpoint (attitude, with hover thrust along the desired body z for a quadrotor, or
  /// the world-vertical weight expressed in the desired body for a fully-actuated vehicle) for
  /// `seconds`; returns the attitude error angle at the end and records its maximum in the last
  /// `tail` seconds.
  double fly(const Eigen::Quaterniond& q_d, bool thrust_body, double seconds, double tail, double* tail_max,
             double sigma_rate = 0.0) {
    AttitudeSetpoint sp;
    sp.q_W_Bd = q_d;
    const Eigen::Vector3d weight_W(0, 0, model.mass * 9.81);
    sp.thrust_B = thrust_body ? Eigen::Vector3d(q_d.inverse() * weight_W)
                              : Eigen::Vector3d(0, 0, model.mass * 9.81 / (q_d * Eigen::Vector3d::UnitZ()).z());
    board.setSetpoint(sp);
    const int periods = static_cast<int>(std::lround(seconds * 500));
    *tail_max = 0.0;
    double angle = 0.0;
    for (int k = 0; k < periods; ++k) {
      BoardState s;
      s.q_W_B = x.q_W_B;
      s.omega_B = x.omega_B + sigma_rate * Eigen::Vector3d(n(rng), n(rng), n(rng));
      board.setState(s);
      EXPECT_TRUE(board.update(first ? 0.0 : 0.002)) << board.rejectReason();
      first = false;
      const Eigen::VectorXd due = pending;  // one-period command delay
      pending = board.rotorSpeeds();
      for (int j = 0; j < 2; ++j) x = rk4Step(plant, x, due, BodyWrench(), 0.001);
      angle = x.q_W_B.angularDistance(q_d);
      if (k >= periods - tail * 500) *tail_max = std::max(*tail_max, angle);
    }
    return angle;
  }
  VehicleParams model;
  MultirotorDynamics plant;
  FlightBoard board;
  MultirotorState x;
  Eigen::VectorXd pending;
  bool first = true;
  std::mt19937 rng{1};
  std::normal_distribution<double> n{0.0, 1.0};
};

TEST(FlightBoard, HexarotorHoldsAndReorientsAgainstPhysics) {
  BoardLoop loop("hexarotor_tilted");
  double tail_max = 0.0;
  // Hover level: settles on the setpoint.
  loop.fly(Eigen::Quaterniond::Identity(), true, 2.0, 1.0, &tail_max);
  EXPECT_LT(tail_max, 1e-3);
  // Reorient to the hover-and-reorient attitude (roll 0.2, pitch -0.2, yaw -0.52) as one step:
  // most of the way within 1.5 s (the yaw rate is limited to 0.6 rad/s: its 0.52 rad take ~1 s),
  // then held to the setpoint (the rate integrator removes the rotor-drag and tilt-coupling
  // torques).
  const Eigen::Quaterniond q_d = rpyQuat(0.2, -0.2, -0.52);
  const double angle0 = loop.x.q_W_B.angularDistance(q_d);
  const double after = loop.fly(q_d, true, 1.5, 0.0, &tail_max);
  loop.fly(q_d, true, 2.5, 1.0, &tail_max);
  const Eigen::Vector3d e_rpy = rollPitchYaw(loop.x.R_W_B()) - rollPitchYaw(q_d.toRotationMatrix());
  std::printf("hexarotor: step of %.3f rad, %.4f rad left after 1.5 s, max %.2e rad in the last of 4 s (roll, "
              "pitch, yaw error at the end %.4f %.4f %.4f rad)\n", angle0, after, tail_max, e_rpy.x(), e_rpy.y(), e_rpy.z());
  // Measured 0.019 rad after 1.5 s, 2.4e-3 rad max in the last second.
  EXPECT_LT(after, 0.05 * angle0);
  EXPECT_LT(tail_max, 3e-3);
}

TEST(FlightBoard, QuadrotorHoldsTiltWithScalarThrust) {
  BoardLoop loop("crazyflie_plus");
  double tail_max = 0.0;
  loop.fly(Eigen::Quaterniond::Identity(), false, 2.0, 1.0, &tail_max, 0.005);
  EXPECT_LT(tail_max, 0.01);
  const Eigen::Quaterniond q_d = rpyQuat(0.15, -0.1, 0.3);
  const double angle0 = loop.x.q_W_B.angularDistance(q_d);
  const double after = loop.fly(q_d, false, 0.7, 0.0, &tail_max, 0.005);
  loop.fly(q_d, false, 2.0, 1.0, &tail_max, 0.005);
  const Eigen::Vector3d e_rpy = rollPitchYaw(loop.x.R_W_B()) - rollPitchYaw(q_d.toRotationMatrix());
  std::printf("quadrotor: step of %.3f rad, %.4f rad left after 0.7 s, max %.4f rad in the last of 2.7 s "
              "(roll, pitch, yaw error at the end %.4f %.4f %.4f rad)\n", angle0, after, tail_max, e_rpy.x(), e_rpy.y(), e_rpy.z());
  // Measured 0.0045 rad after 0.7 s and 2e-4 rad in the last second (rate noise 0.005 rad/s).
  EXPECT_LT(after, 0.02 * angle0);
  EXPECT_LT(tail_max, 1e-3);
  // Idle: zero thrust stops the rotors and clears the integrator.
  AttitudeSetpoint idle;
  loop.board.setSetpoint(idle);
  ASSERT_TRUE(loop.board.update(0.002));
  EXPECT_TRUE(loop.board.idle());
  EXPECT_EQ(loop.board.rotorSpeeds().norm(), 0.0);
}

}  // namespace
}  // namespace board
}  // namespace aerial_phri
