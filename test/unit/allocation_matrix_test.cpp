// Allocation [F; H], hover and controllability of the shipped airframes, checked against
// closed forms and physics (sum of p_i x f_i), not against the code's own formulas.
#include <cmath>

#include <gtest/gtest.h>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/model/allocation_matrix.h"
#include "aerial_phri/model/controllability.h"
#include "aerial_phri/model/static_wrench_solver.h"
#include "test_vehicles.h"

using namespace aerial_phri;
using aerial_phri::test::loadVehicle;

namespace {

Eigen::Vector3d sumOfMoments(const VehicleParams& p, const Eigen::VectorXd& omega) {
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (const Rotor& r : p.rotors) {
    const Eigen::Vector3d f = r.kf * omega(r.index) * omega(r.index) * r.axis_B;
    tau += r.position_B.cross(f) - r.spin * r.km * omega(r.index) * omega(r.index) * r.axis_B;
  }
  return tau;
}

}  // namespace

TEST(QuadAllocation, TorquesAreSumOfMomentsNotTheSeedsSigns) {
  // Given the haptic-interface paper's + layout (r1 = (r,0,0), r2 = (0,-r,0), r3 = (-r,0,0), r4 = (0,r,0)), z up.
  const VehicleParams p = loadVehicle("crazyflie_plus");
  const double r = p.rotors[0].position_B.norm();
  const double kf = p.rotors[0].kf, km = p.rotors[0].km;
  EXPECT_NEAR(p.rotors[1].position_B.y(), -r, 1e-12);
  Eigen::VectorXd Om(4);
  Om << 1500.0, 1700.0, 1900.0, 2100.0;
  const Vector6d w = AllocationMatrix(p).wrench(Om.cwiseAbs2());
  // When: rotor speeds differ. Then: tau_x = r kf (W4^2 - W2^2), tau_y = r kf (W3^2 - W1^2)
  // (the haptic-interface paper prints r(f2 - f4), r(f1 - f3): the opposite signs).
  EXPECT_NEAR(w(3), r * kf * (Om(3) * Om(3) - Om(1) * Om(1)), 1e-12);
  EXPECT_NEAR(w(4), r * kf * (Om(2) * Om(2) - Om(0) * Om(0)), 1e-12);
  EXPECT_GT(w(3), 0.0);  // rotor 4 (on +y, left) faster lifts the left side: a +x torque
  // tau_z: spin-signed drag; rotors 1, 3 ccw (s = +1) push the body clockwise (-z).
  EXPECT_NEAR(w(5), -km * (Om(0) * Om(0) - Om(1) * Om(1) + Om(2) * Om(2) - Om(3) * Om(3)), 1e-15);
  EXPECT_NEAR(w(2), kf * Om.squaredNorm(), 1e-12);
  EXPECT_NEAR(w(0), 0.0, 1e-15);
  EXPECT_NEAR(w(1), 0.0, 1e-15);
  EXPECT_TRUE(w.tail<3>().isApprox(sumOfMoments(p, Om), 1e-12));
}

TEST(QuadAllocation, XLayoutMatchesCrossProductAndHoversOnEqualSpeeds) {
  const VehicleParams p = loadVehicle("crazyflie_x");
  Eigen::VectorXd Om(4);
  Om << 1600.0, 1750.0, 1820.0, 2000.0;
  EXPECT_TRUE(AllocationMatrix(p).wrench(Om.cwiseAbs2()).tail<3>().isApprox(sumOfMoments(p, Om), 1e-12));
  const ControllabilityReport rep = analyzeControllability(p);
  EXPECT_EQ(rep.rank, 4);
  EXPECT_FALSE(rep.fully_actuated);
  EXPECT_TRUE(rep.hover_feasible());
  const double expected = std::sqrt(p.mass * kGravity / (4 * p.rotors[0].kf));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rep.hover.omega(i), expected, 1e-6 * expected);
}

TEST(QuadControllability, ReportsItsFourControllableDof) {
  const ControllabilityReport rep = analyzeControllability(loadVehicle("crazyflie_plus"));
  EXPECT_EQ(rep.rank, 4);
  ASSERT_EQ(rep.controllable_axes.size(), 4u);
  EXPECT_EQ(rep.controllable_axes[0], "fz");
  EXPECT_EQ(rep.controllable_axes[1], "tx");
  EXPECT_EQ(rep.controllable_axes[2], "ty");
  EXPECT_EQ(rep.controllable_axes[3], "tz");
  EXPECT_TRUE(std::isfinite(rep.condition_J));
  // No lateral force at hover: the envelope of fx, fy collapses to 0.
  const auto env = hoverWrenchEnvelope(loadVehicle("crazyflie_plus"));
  EXPECT_NEAR(env[0].max - env[0].min, 0.0, 1e-12);
  EXPECT_NEAR(env[1].max - env[1].min, 0.0, 1e-12);
  // fz spans 0 (omega_min = 0) to 4 kf omega_max^2.
  EXPECT_NEAR(env[2].max, 4 * 2.3e-8 * 2500.0 * 2500.0, 1e-9);
}

TEST(HexarotorAllocation, FullRankHoverAt412RadPerSecondWithZeroTorque) {
  const VehicleParams p = loadVehicle("hexarotor_tilted");
  const ControllabilityReport rep = analyzeControllability(p);
  EXPECT_EQ(rep.n, 6);
  EXPECT_EQ(rep.rank, 6);
  EXPECT_TRUE(rep.fully_actuated);
  EXPECT_GT(rep.condition_allocation, 5.0);  // docs/conventions.md: cond([F;H]) 5-7
  EXPECT_LT(rep.condition_allocation, 7.0);
  EXPECT_TRUE(std::isfinite(rep.condition_J));
  ASSERT_TRUE(rep.hover_feasible()) << rep.hover.reason;
  // Closed form: all six equal, 6 kf cos(alpha) cos(beta) Omega^2 = m g.
  const double c = std::cos(0.436332) * std::cos(0.261799);
  const double omega_h = std::sqrt(p.mass * kGravity / (6 * p.rotors[0].kf * c));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(rep.hover.omega(i), omega_h, 1e-5 * omega_h);
  EXPECT_NEAR(omega_h, 412.0, 0.5);
  // Physics, independently of the matrix: sum of thrusts = m g up, sum of moments = 0.
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  for (const Rotor& r : p.rotors) F += r.kf * rep.hover.u(r.index) * r.axis_B;
  EXPECT_NEAR(F.x(), 0.0, 1e-6);
  EXPECT_NEAR(F.y(), 0.0, 1e-6);
  EXPECT_NEAR(F.z(), p.mass * kGravity, 1e-6);
  EXPECT_LT(sumOfMoments(p, rep.hover.omega).norm(), 1e-9);
  // Every axis makes acos(cos a cos b) = 28.90 deg with body z (docs/conventions.md says 28.94).
  for (const Rotor& r : p.rotors) EXPECT_NEAR(std::acos(r.axis_B.z()), std::acos(c), 1e-7);
  EXPECT_NEAR(std::acos(c) * 180 / M_PI, 28.905, 0.001);
}

TEST(HexarotorAllocation, RollAndPitchHoldsOfPointTwoRadAreInsideTheEnvelope) {
  const VehicleParams p = loadVehicle("hexarotor_tilted");
  const auto env = hoverWrenchEnvelope(p);
  const double mg = p.mass * kGravity;
  for (double angle : {0.2, -0.2}) {
    // Holding roll phi needs lateral body force m g sin(phi) on y (and pitch theta on -x).
    const StaticWrenchSolution roll = solveAttitudeHold(p, rotationFromRollPitchYaw(angle, 0, 0));
    const StaticWrenchSolution pitch = solveAttitudeHold(p, rotationFromRollPitchYaw(0, angle, 0));
    EXPECT_TRUE(roll.feasible()) << "roll " << angle << ": " << roll.reason;
    EXPECT_TRUE(pitch.feasible()) << "pitch " << angle << ": " << pitch.reason;
    EXPECT_LT(mg * std::sin(std::abs(angle)), std::min(env[1].max, -env[1].min));
    EXPECT_LT(mg * std::sin(std::abs(angle)), std::min(env[0].max, -env[0].min));
  }
  // docs/conventions.md: the lateral force at hover is only about 0.23-0.26 g.
  const double lateral = std::min({env[0].max, -env[0].min, env[1].max, -env[1].min}) / mg;
  EXPECT_GT(lateral, 0.2);
  EXPECT_LT(lateral, 0.3);
  // Vertical envelope includes hover and stays within the thrust of six rotors at their limits.
  EXPECT_LT(env[2].min, mg);
  EXPECT_GT(env[2].max, mg);
  for (int k = 3; k < 6; ++k) {
    EXPECT_LT(env[k].min, 0.0);
    EXPECT_GT(env[k].max, 0.0);
  }
}

TEST(HexarotorAllocation, EnvelopeEdgeIsReallyTheEdge) {
  // Just inside the envelope's fy maximum is solvable within limits; just outside is not.
  const VehicleParams p = loadVehicle("hexarotor_tilted");
  const auto env = hoverWrenchEnvelope(p);
  Vector6d w = Vector6d::Zero();
  w(2) = p.mass * kGravity;
  w(1) = env[1].max * 0.999;
  EXPECT_TRUE(solveStaticWrench(p, w).feasible());
  w(1) = env[1].max * 1.01;
  EXPECT_FALSE(solveStaticWrench(p, w).feasible());
}

TEST(HexarotorAllocation, AllTiltsOfOneSignAreFullRankButCannotHover) {
  VehicleParams p = loadVehicle("hexarotor_tilted");
  // Rebuild every axis with alpha_i = +alpha: a_i = Rz(lambda_i) Rx(alpha) Ry(beta) e_z.
  for (Rotor& r : p.rotors) {
    const double lambda = std::atan2(r.position_B.y(), r.position_B.x());
    r.axis_B = Eigen::AngleAxisd(lambda, Eigen::Vector3d::UnitZ()) *
               (Eigen::AngleAxisd(0.436332, Eigen::Vector3d::UnitX()) *
                (Eigen::AngleAxisd(0.261799, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ()));
  }
  ASSERT_EQ(p.validate(), "");
  const ControllabilityReport rep = analyzeControllability(p);
  EXPECT_EQ(rep.rank, 6);  // rank alone is not enough
  EXPECT_FALSE(rep.hover_feasible());
  EXPECT_LT(rep.hover.u.minCoeff(), 0.0);  // hover needs negative thrust
  EXPECT_NE(rep.hover.reason.find("negative thrust"), std::string::npos) << rep.hover.reason;
}

TEST(OctorotorAllocation, RedundantHoverIsMinimumNormAndPositive) {
  const VehicleParams p = loadVehicle("octorotor_tilted");
  const ControllabilityReport rep = analyzeControllability(p);
  EXPECT_EQ(rep.n, 8);
  EXPECT_EQ(rep.rank, 6);
  ASSERT_TRUE(rep.hover_feasible()) << rep.hover.reason;
  EXPECT_GT(rep.hover.u.minCoeff(), 0.0);
  const Matrix6Xd A = AllocationMatrix(p).matrix();
  Vector6d w = Vector6d::Zero();
  w(2) = p.mass * kGravity;
  EXPECT_LT((A * rep.hover.u - w).norm(), 1e-9 * w.norm());
  // Minimum norm: u is orthogonal to the null space of [F; H].
  const Eigen::MatrixXd N = Eigen::FullPivLU<Eigen::MatrixXd>(A).kernel();
  EXPECT_EQ(N.cols(), 2);
  EXPECT_LT((N.transpose() * rep.hover.u).norm(), 1e-9 * rep.hover.u.norm());
  // Any other exact solution (u + N z) has a larger norm.
  const Eigen::VectorXd other = rep.hover.u + 1000.0 * N.col(0);
  EXPECT_GT(other.norm(), rep.hover.u.norm());
}

TEST(DecouplingMatrix, JMapsSquaredSpeedsToAccelerations) {
  // Rajappa's thesis eq. 6.6-6.7: (p_ddot; omega_dot) = f + J u; check against Newton-Euler directly.
  const VehicleParams p = loadVehicle("hexarotor_tilted");
  const AllocationMatrix alloc(p);
  const Eigen::Matrix3d R = rotationFromRollPitchYaw(0.1, -0.2, 0.7);
  Eigen::VectorXd u(6);
  u << 1.5e5, 1.7e5, 1.6e5, 1.8e5, 1.55e5, 1.65e5;
  const Vector6d acc = alloc.J(R, p.mass, p.inertia) * u;
  const Vector6d w = alloc.wrench(u);
  EXPECT_TRUE(acc.head<3>().isApprox(R * w.head<3>() / p.mass, 1e-12));
  EXPECT_TRUE((p.inertia * acc.tail<3>()).isApprox(w.tail<3>(), 1e-12));
}
