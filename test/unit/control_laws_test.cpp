// Every law behind WrenchController: hover equilibrium, NaN rejection, dt = 0, gains validation,
// factory errors, the SO(3) error math, and a quadrotor ignoring a roll reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/attitude_error.h"
#include "aerial_phri/control/closed_loop_harness.h"
#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/control/feedback_linearization_controller.h"
#include "aerial_phri/model/urdf_loader.h"
#include "hover_loop.h"

using namespace aerial_phri;

namespace {
std::string vehicleFor(const std::string& law) {
  return law == "cascaded_pid" || law == "geometric" ? "crazyflie_x" : "hexarotor_tilted";
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// e_R of a rotation by theta about x is sin(theta) x (Lee et al. 2010 eq. 10), the geodesic
// angle is theta, and e_omega subtracts the desired rate seen in the body frame.
TEST(ControlAttitudeError, ClosedForms) {
  const double theta = 0.3;
  const Eigen::Matrix3d R = expSO3(Eigen::Vector3d(theta, 0, 0));
  const AttitudeError e = computeAttitudeError(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1),
                                               Eigen::Vector3d::Zero(), R, Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(e.e_R.x(), std::sin(theta), 1e-12);
  EXPECT_NEAR(e.e_R.tail<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(e.angle, theta, 1e-12);
  // Desired rate (0,0,1) in B_d is R^T (0,0,1) in B.
  EXPECT_LT((e.e_omega - (Eigen::Vector3d(0, 0, 1) - R.transpose() * Eigen::Vector3d(0, 0, 1))).norm(), 1e-12);
  // A thrust direction with a heading: b3 kept, yaw of the reference kept.
  const Eigen::Matrix3d R_ref = rotationFromRollPitchYaw(0.2, -0.1, 0.7);
  const Eigen::Vector3d b3(0.1, -0.2, 1.0);
  const Eigen::Matrix3d R_c = attitudeFromThrustAndHeading(b3, R_ref);
  EXPECT_LT((R_c.col(2) - b3.normalized()).norm(), 1e-12);
  EXPECT_LT((R_c.transpose() * R_c - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(rollPitchYaw(attitudeFromThrustAndHeading(Eigen::Vector3d::UnitZ(), R_ref))(2), 0.7, 1e-12);
}

// Given the vehicle at rest on its reference, every law asks for exactly m g of thrust and no
// torque (the equilibrium of Rajappa's thesis eq. 6.6 / Lee eq. 15).
TEST(ControlLaws, HoverEquilibrium) {
  for (const std::string& law : controllerLawNames()) {
    const VehicleParams p = test::loadVehicle(vehicleFor(law));
    std::string err;
    auto c = makeController(law, p, {}, &err);
    ASSERT_TRUE(c) << err;
    ControlState x;
    x.p_W = Eigen::Vector3d(0, 0, 1);
    ControlReference r;
    r.p_W = x.p_W;
    ASSERT_TRUE(c->update(x, r, 0.002)) << c->rejectReason();
    EXPECT_NEAR(c->force_B().z(), p.mass * kGravity, 1e-9) << law;
    EXPECT_NEAR(c->force_B().head<2>().norm(), 0.0, 1e-9) << law;
    EXPECT_NEAR(c->torque_B().norm(), 0.0, 1e-12) << law;
    EXPECT_EQ(c->isUnderactuated(), law == "cascaded_pid" || law == "geometric");
  }
}

// Given a NaN in any input, update() returns false, names the field, and keeps the last output.
TEST(ControlLaws, NonFiniteInputsAreRejected) {
  for (const std::string& law : controllerLawNames()) {
    const VehicleParams p = test::loadVehicle(vehicleFor(law));
    auto c = makeController(law, p, {});
    ASSERT_TRUE(c);
    ControlState x;
    x.p_W = Eigen::Vector3d(0.1, 0, 1);
    ControlReference r;
    r.p_W = Eigen::Vector3d(0, 0, 1);
    ASSERT_TRUE(c->update(x, r, 0.002));
    const Vector6d last = c->wrenchVector();
    ASSERT_TRUE(last.allFinite());

    ControlReference bad_r = r;
    bad_r.p_W.y() = kNaN;
    EXPECT_FALSE(c->update(x, bad_r, 0.002)) << law;
    EXPECT_EQ(c->rejectReason(), "reference.p_W[1] is not finite") << law;
    EXPECT_EQ(c->wrenchVector(), last) << law;

    ControlState bad_x = x;
    bad_x.omega_B.z() = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(c->update(bad_x, r, 0.002));
    EXPECT_EQ(c->rejectReason(), "state.omega_B[2] is not finite");
    bad_x = x;
    bad_x.R_W_B(1, 1) = kNaN;
    EXPECT_FALSE(c->update(bad_x, r, 0.002));
    EXPECT_EQ(c->rejectReason(), "state.R_W_B[4] is not finite");
    bad_r = r;
    bad_r.R_W_B = 2.0 * Eigen::Matrix3d::Identity();
    EXPECT_FALSE(c->update(x, bad_r, 0.002));
    EXPECT_NE(c->rejectReason().find("reference.R_W_B is not a rotation"), std::string::npos);
    EXPECT_FALSE(c->update(x, r, kNaN));
    EXPECT_FALSE(c->update(x, r, -0.002));
    EXPECT_EQ(c->wrenchVector(), last) << law;
    // And it recovers on the next good input.
    EXPECT_TRUE(c->update(x, r, 0.002));
    EXPECT_TRUE(c->rejectReason().empty());
  }
}

// Given a repeated state (dt = 0), the integrators do not advance: the output is identical.
TEST(ControlLaws, ZeroDtDoesNotAdvanceIntegrators) {
  const VehicleParams p = test::loadVehicle("hexarotor_tilted");
  FeedbackLinearizationController c(p, FeedbackLinearizationGains());
  ControlState x;
  x.p_W = Eigen::Vector3d(0.02, 0, 1);  // kp 0.02 = 0.72 m/s^2: inside position/a_max
  ControlReference r;
  r.p_W = Eigen::Vector3d(0, 0, 1);
  ASSERT_TRUE(c.update(x, r, 0.002));
  ASSERT_FALSE(c.outerLoopSaturated());
  const Eigen::Vector3d integral = c.positionIntegral();
  EXPECT_NEAR(integral.x(), 0.02 * 0.002, 1e-15);
  const Vector6d w = c.wrenchVector();
  ASSERT_TRUE(c.update(x, r, 0.0));
  ASSERT_TRUE(c.update(x, r, 0.0));
  EXPECT_EQ(c.positionIntegral(), integral);
  EXPECT_EQ(c.wrenchVector(), w);
  c.setIntegrationEnabled(false);
  ASSERT_TRUE(c.update(x, r, 0.002));
  EXPECT_EQ(c.positionIntegral(), integral);
  c.reset();
  EXPECT_EQ(c.positionIntegral(), Eigen::Vector3d::Zero());
  EXPECT_EQ(c.wrenchVector(), Vector6d::Zero());
}

// Invalid gains are refused with the full parameter path in the message.
TEST(ControlGains, ValidateNamesTheParameter) {
  FeedbackLinearizationGains fl;
  EXPECT_EQ(fl.validate(), "");
  EXPECT_EQ(FeedbackLinearizationGains::table52().validate(), "");
  fl.position_kp(2) = 0.0;
  EXPECT_EQ(fl.validate(), "`feedback_linearization/position/kp[2]` must be > 0, got 0");

  GainMap m;
  m["position/kp"] = {1.0, 2.0};
  EXPECT_EQ(FeedbackLinearizationGains().fromMap(m),
            "`feedback_linearization/position/kp` needs 3 values, got 2");
  m.clear();
  m["position/kq"] = {1.0, 2.0, 3.0};
  EXPECT_EQ(GeometricGains().fromMap(m), "unknown gain `geometric/position/kq`");
  m.clear();
  m["velocity/max_tilt"] = {1.5};
  EXPECT_EQ(CascadedPidGains().fromMap(m), "`cascaded_pid/velocity/max_tilt` must be <= 1.2, got 1.5");
  m.clear();
  m["attitude/ki"] = {1.0, kNaN, 1.0};
  EXPECT_EQ(FeedbackLinearizationGains().fromMap(m),
            "`feedback_linearization/attitude/ki[1]` must be finite, got nan");
  SuperTwistingGains st;
  EXPECT_EQ(st.validate(), "");
  st.position_k1_init(0) = 100.0;
  EXPECT_EQ(st.validate(),
            "`super_twisting/position/k1_init[0]` must lie in [k1_min, k1_max] = [0.5, 30], got 100");
  m.clear();
  m["rate/kd"] = {0.5, 0.5, -0.1};
  EXPECT_EQ(CascadedPidGains().fromMap(m), "`cascaded_pid/rate/kd[2]` must be >= 0, got -0.1");
}

// The factory refuses unknown laws, fully-actuated laws on a quadrotor, and bad gains.
TEST(ControlFactory, RefusesWithAMessage) {
  const VehicleParams quad = test::loadVehicle("crazyflie_plus"), hex = test::loadVehicle("hexarotor_tilted");
  std::string err;
  EXPECT_EQ(makeController("pid", hex, {}, &err), nullptr);
  EXPECT_NE(err.find("unknown law `pid`"), std::string::npos);
  EXPECT_EQ(makeController("feedback_linearization", quad, {}, &err), nullptr);
  EXPECT_EQ(err, "feedback_linearization needs a fully-actuated vehicle: allocation matrix of `" +
                     quad.name + "` has rank 4, need 6");
  EXPECT_EQ(makeController("super_twisting", hex, {{"attitude/mu", {0.1, 0.0, 0.1}}}, &err), nullptr);
  EXPECT_EQ(err, "`super_twisting/attitude/mu[1]` must be > 0, got 0");
  VehicleParams broken = hex;
  broken.mass = -1.0;
  EXPECT_EQ(makeController("feedback_linearization", broken, {}, &err), nullptr);
  EXPECT_NE(err.find("controller model"), std::string::npos);
  auto ok = makeController("geometric", quad, {{"position/kp", {5, 5, 5}}}, &err);
  ASSERT_TRUE(ok) << err;
  EXPECT_EQ(ok->name(), "geometric");
  const VehicleParams light = scaledModel(hex, 0.8, 0.8);
  EXPECT_NEAR(light.mass, 0.8 * hex.mass, 1e-12);
  EXPECT_NEAR(light.inertia(2, 2), 0.8 * hex.inertia(2, 2), 1e-12);
}

// Given a roll reference of 0.2 rad, a quadrotor law reports that it ignores it, keeps level and
// holds position (closed loop, motor lag, one-period delay).
TEST(ControlLaws, QuadrotorIgnoresRollPitchReference) {
  for (const std::string law : {"cascaded_pid", "geometric"}) {
    test::HoverLoop loop("crazyflie_plus", law);
    ClosedLoopHarness& h = loop.harness;
    ControlReference& r = loop.reference;
    r.R_W_B = rotationFromRollPitchYaw(0.2, -0.1, 0.3);
    double max_err = 0.0, max_tilt = 0.0, yaw = 0.0;
    for (int k = 0; k < 2500; ++k) {
      ASSERT_TRUE(h.step(r));
      max_err = std::max(max_err, (h.state().p_W - r.p_W).norm());
      max_tilt = std::max(max_tilt, tiltAngle(h.state().R_W_B()));
      yaw = rollPitchYaw(h.state().R_W_B())(2);
    }
    EXPECT_TRUE(loop.law->rollPitchReferenceIgnored()) << law;
    // Requirement: position within 1 cm, level within 0.05 rad; measured <= 1.7 mm and ~0 rad.
    EXPECT_LT(max_err, 0.004) << law;
    EXPECT_LT(max_tilt, 0.01) << law;  // level, apart from the yaw transient
    EXPECT_NEAR(yaw, 0.3, 0.01) << law;  // the heading is tracked
    std::printf("%s given roll 0.2 / pitch -0.1 / yaw 0.3: max position error %.4f m, max tilt %.4f rad, final yaw %.4f\n",
                law.c_str(), max_err, max_tilt, yaw);
  }
}
