// PushSchedule and PushLimits (no ROS): a push is a hand (DESIGN.md) -- bounded per vehicle, acting
// only within the contact stroke, pushes from different sources adding, each source replacing
// only its own. The OdeWorld test closes the loop with the physics (a push driven beyond its
// stroke stops; the momentum gained is the push's impulse up to there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "aerial_phri/model/urdf_loader.h"
#include "aerial_phri/sim/ode_world.h"
#include "aerial_phri/sim/push_schedule.h"

using namespace aerial_phri;
using namespace aerial_phri::sim;

namespace {

std::string urdf(const std::string& name) { return std::string(AERIAL_PHRI_SOURCE_DIR) + "/urdf/" + name + ".urdf"; }

const Eigen::Matrix3d kI = Eigen::Matrix3d::Identity();
const Eigen::Vector3d kOrigin = Eigen::Vector3d::Zero();

Push push(int64_t start, int64_t duration, const Eigen::Vector3d& force) {
  Push p;
  p.start_ns = start;
  p.duration_ns = duration;
  p.force = force;
  return p;
}

}  // namespace

// --- rule 1: bounded per vehicle ------------------------------------------------------------------

TEST(SimPushLimits, DefaultsFollowTheVehiclesWeightAndTorqueAuthority) {
  const VehicleParams cf = loadVehicleFromUrdfFile(urdf("crazyflie_x"));
  const VehicleParams hex = loadVehicleFromUrdfFile(urdf("hexarotor_tilted"));
  const PushLimitRatios r;  // 3 x weight, 3 x torque authority
  const PushLimits lcf = pushLimitsForVehicle(cf, r), lhex = pushLimitsForVehicle(hex, r);
  std::printf("push limits: Crazyflie |F| <= %.4f N, |tau| <= %.5f N m; hexarotor |F| <= %.2f N, |tau| <= %.3f N m\n",
              lcf.max_force, lcf.max_torque, lhex.max_force, lhex.max_torque);
  EXPECT_NEAR(lcf.max_force, 3.0 * 0.030 * kGravity, 1e-9);   // 0.883 N
  EXPECT_NEAR(lhex.max_force, 3.0 * 2.925 * kGravity, 1e-9);  // 86.1 N
  // Torque authority of the Crazyflie x (arm 0.046 m at 45 deg, kf 2.3e-8, 2500 rad/s): one diagonal
  // pair at full speed, the other slowed to hold thrust: of the order of 1e-2 N m; x3 above it.
  EXPECT_GT(lcf.max_torque, 3e-3);
  EXPECT_LT(lcf.max_torque, 5e-2);
  EXPECT_GT(lhex.max_torque, 1.0);
  EXPECT_LT(lhex.max_torque, 30.0);
  // The shipped scripted pushes are inside: hexarotor 2 N, 0.3 N m; Crazyflie 0.02 N, 5e-4 N m.
  EXPECT_TRUE(lhex.check(push(0, 0, Eigen::Vector3d(2, 0, 0)), 3.0).empty());
  EXPECT_TRUE(lcf.check(push(0, 0, Eigen::Vector3d(0.02, 0, 0)), 3.0).empty());
}

TEST(SimPushLimits, OverLimitIsRejectedNamingTheLimitAndBothNumbers) {
  const PushLimits lcf = pushLimitsForVehicle(loadVehicleFromUrdfFile(urdf("crazyflie_x")), PushLimitRatios());
  // Issue 16: the Crazyflie pushed with 2 N (7 x its weight) flew 3.9 km away.
  const std::string why = lcf.check(push(0, 0, Eigen::Vector3d(2, 0, 0)), 3.0, "push/");
  std::printf("Crazyflie 2 N: %s\n", why.c_str());
  EXPECT_NE(why.find("|force| 2 N exceeds push/max_force 0.8829 N"), std::string::npos) << why;
  Push twist = push(0, 0, Eigen::Vector3d::Zero());
  twist.torque = Eigen::Vector3d(0, 0, 1.0);
  EXPECT_NE(lcf.check(twist, 1.0, "push/").find("exceeds push/max_torque"), std::string::npos);
  Push far = push(0, 0, Eigen::Vector3d(0.1, 0, 0));
  far.point_B = Eigen::Vector3d(6, 0, 0);
  EXPECT_NE(lcf.check(far, 1.0).find("exceeds max_point 5 m"), std::string::npos);
  EXPECT_NE(lcf.check(push(0, 0, Eigen::Vector3d(NAN, 0, 0)), 1.0).find("force is not finite"), std::string::npos);
  EXPECT_NE(lcf.check(push(0, 0, Eigen::Vector3d(0.1, 0, 0)), -1.0).find("duration"), std::string::npos);
  EXPECT_NE(lcf.check(push(0, 0, Eigen::Vector3d(0.1, 0, 0)), 2e4).find("exceeds max_duration"), std::string::npos);
}

TEST(SimPushLimits, ValidateNamesTheField) {
  PushLimits l;
  l.contact_stroke = -1.0;
  EXPECT_NE(l.validate().find("push/contact_stroke"), std::string::npos);
  l = PushLimits();
  l.max_force = 0.0;
  EXPECT_NE(l.validate().find("push/max_force"), std::string::npos);
  PushLimitRatios r;
  r.force_per_weight = -2.0;
  EXPECT_NE(r.validate().find("push/max_force_per_weight"), std::string::npos);
}

// --- rule 2: the contact stroke --------------------------------------------------------------------

TEST(SimPushSchedule, APushStopsBeyondTheStrokeFromWhereItStartedActing) {
  PushSchedule s;
  s.setContactStroke(0.5);
  s.add(push(100, 0, Eigen::Vector3d(1, 0, 0)), "/person");  // held
  const Eigen::Vector3d start(2, 3, 1);  // where the vehicle is when the push starts acting
  EXPECT_EQ(s.wrenchAt(50, kI, Eigen::Vector3d(9, 9, 9)).force_B.x(), 0.0);  // not started: no anchor
  EXPECT_EQ(s.wrenchAt(100, kI, start).force_B.x(), 1.0);
  // 0.5 m along the push (and 0.4 m across it, which does not count): still
  EXPECT_EQ(s.wrenchAt(200, kI, start + Eigen::Vector3d(0.5, 0.4, 0)).force_B.x(), 1.0);
  EXPECT_TRUE(s.takeEvents().empty());
  EXPECT_EQ(s.wrenchAt(300, kI, start + Eigen::Vector3d(0.51, 0.4, 0.01)).force_B.x(), 0.0);  // beyond
  const std::vector<PushEvent> ev = s.takeEvents();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, PushEvent::kBeyondStroke);
  EXPECT_EQ(ev[0].source, "/person");
  EXPECT_EQ(ev[0].t_ns, 300);
  EXPECT_EQ(ev[0].start_ns, 100);
  EXPECT_NEAR(ev[0].distance, 0.51, 1e-12);  // along the push
  EXPECT_EQ(ev[0].stroke, 0.5);
  // For good: back within the stroke it does not resume (the hand let go), and no second event.
  EXPECT_EQ(s.wrenchAt(400, kI, start).force_B.x(), 0.0);
  EXPECT_TRUE(s.takeEvents().empty());
  EXPECT_EQ(s.activeAt(400, "/person"), nullptr);
  // A new push of that source is a new contact, anchored where the vehicle is then.
  s.add(push(500, 0, Eigen::Vector3d(0, 2, 0)), "/person");
  EXPECT_EQ(s.wrenchAt(500, kI, start + Eigen::Vector3d(3, 0, 0)).force_B.y(), 2.0);
  EXPECT_EQ(s.wrenchAt(600, kI, start + Eigen::Vector3d(3.4, 0, 0)).force_B.y(), 2.0);
}

TEST(SimPushSchedule, TheStrokeCountsOnlyMotionAlongThePush) {
  // A person holds a sideways push while the vehicle lands: 0.9 m of descent, 0.2 m of give
  // along the push; the hand follows down, the push acts until touchdown. A runaway along the
  // same push is still stopped at the stroke.
  PushSchedule s;
  s.setContactStroke(0.5);
  s.add(push(0, 0, Eigen::Vector3d(0, 2, 0)), "/person");  // world +y, held
  const Eigen::Vector3d hover(0, 0, 1.0);
  EXPECT_EQ(s.wrenchAt(0, kI, hover).force_B.y(), 2.0);
  EXPECT_EQ(s.wrenchAt(100, kI, hover + Eigen::Vector3d(0.0, 0.2, -0.9)).force_B.y(), 2.0);  // landed, pushed
  // Pushed back toward the hand (the vehicle resisting harder than the hand): still in contact.
  EXPECT_EQ(s.wrenchAt(200, kI, hover + Eigen::Vector3d(0.0, -0.7, -0.9)).force_B.y(), 2.0);
  EXPECT_TRUE(s.takeEvents().empty());
  EXPECT_EQ(s.wrenchAt(300, kI, hover + Eigen::Vector3d(0.3, 0.52, -0.9)).force_B.y(), 0.0);  // 0.52 m along
  const std::vector<PushEvent> ev = s.takeEvents();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NEAR(ev[0].distance, 0.52, 1e-12);
  // A body-frame push is measured along its world direction now: the vehicle yawed 90 deg, body
  // +x points along world +y.
  PushSchedule b;
  b.setContactStroke(0.5);
  Push pb = push(0, 0, Eigen::Vector3d(1, 0, 0));
  pb.world_frame = false;
  b.add(pb, "/person");
  Eigen::Matrix3d yawed;
  yawed << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // R_W_B, yaw +90 deg
  EXPECT_EQ(b.wrenchAt(0, yawed, kOrigin).force_B.x(), 1.0);
  EXPECT_EQ(b.wrenchAt(100, yawed, Eigen::Vector3d(0.9, 0.45, 0)).force_B.x(), 1.0);  // 0.9 m across
  EXPECT_EQ(b.wrenchAt(200, yawed, Eigen::Vector3d(0.9, 0.55, 0)).force_B.x(), 0.0);  // 0.55 m along
  // A couple alone (no force direction) counts the whole distance.
  PushSchedule c;
  c.setContactStroke(0.5);
  Push twist = push(0, 0, Eigen::Vector3d::Zero());
  twist.torque = Eigen::Vector3d(0, 0, 0.1);
  c.add(twist, "/person");
  EXPECT_EQ(c.wrenchAt(0, kI, kOrigin).torque_B.z(), 0.1);
  EXPECT_EQ(c.wrenchAt(100, kI, Eigen::Vector3d(0, 0.3, -0.39)).torque_B.z(), 0.1);  // 0.492 m
  EXPECT_EQ(c.wrenchAt(200, kI, Eigen::Vector3d(0, 0.3, -0.41)).torque_B.z(), 0.0);  // 0.508 m
}

TEST(SimPushSchedule, ZeroStrokeIsUnbounded) {
  PushSchedule s;
  s.setContactStroke(0.0);
  s.add(push(0, 0, Eigen::Vector3d(1, 0, 0)));
  EXPECT_EQ(s.wrenchAt(0, kI, kOrigin).force_B.x(), 1.0);
  EXPECT_EQ(s.wrenchAt(1000, kI, Eigen::Vector3d(1e3, 0, 0)).force_B.x(), 1.0);
}

TEST(SimPushSchedule, AReplacingPushOfTheSameSourceKeepsTheContactsAnchor) {
  // A person streaming pushes is the same hand: it cannot follow beyond the stroke either.
  PushSchedule s;
  s.setContactStroke(0.5);
  s.add(push(0, 0, Eigen::Vector3d(1, 0, 0)), "/a");
  EXPECT_EQ(s.wrenchAt(0, kI, kOrigin).force_B.x(), 1.0);
  s.add(push(100, 0, Eigen::Vector3d(2, 0, 0)), "/a");
  EXPECT_EQ(s.wrenchAt(100, kI, Eigen::Vector3d(0.4, 0, 0)).force_B.x(), 2.0);
  EXPECT_EQ(s.wrenchAt(200, kI, Eigen::Vector3d(0.6, 0, 0)).force_B.x(), 0.0);  // 0.6 m from the first touch
  // After a release (zero push) or the end of a timed push, the next push is a new contact.
  PushSchedule t;
  t.setContactStroke(0.5);
  t.add(push(0, 100, Eigen::Vector3d(1, 0, 0)), "/a");
  EXPECT_EQ(t.wrenchAt(0, kI, kOrigin).force_B.x(), 1.0);
  EXPECT_EQ(t.wrenchAt(100, kI, Eigen::Vector3d(0.4, 0, 0)).force_B.x(), 0.0);  // ended
  t.add(push(200, 0, Eigen::Vector3d(1, 0, 0)), "/a");
  EXPECT_EQ(t.wrenchAt(200, kI, Eigen::Vector3d(0.4, 0, 0)).force_B.x(), 1.0);
  EXPECT_EQ(t.wrenchAt(300, kI, Eigen::Vector3d(0.8, 0, 0)).force_B.x(), 1.0);  // 0.4 m from its own start
}

// --- rule 3: sources add, each replaces only its own ---------------------------------------------

TEST(SimPushSchedule, PushesFromDifferentSourcesAddAndReplaceOnlyTheirOwn) {
  PushSchedule s;
  s.add(push(100, 0, Eigen::Vector3d(1, 0, 0)), "/alice");
  s.add(push(100, 400, Eigen::Vector3d(0, 0.5, 0)), "/bob");
  BodyWrench w = s.wrenchAt(100, kI, kOrigin);
  EXPECT_EQ(w.force_B, Eigen::Vector3d(1, 0.5, 0));  // the sum
  EXPECT_EQ(s.sources(), 2u);
  s.add(push(200, 0, Eigen::Vector3d(-0.5, 0, 0)), "/alice");  // replaces alice's, not bob's
  w = s.wrenchAt(200, kI, kOrigin);
  EXPECT_EQ(w.force_B, Eigen::Vector3d(-0.5, 0.5, 0));
  w = s.wrenchAt(500, kI, kOrigin);  // bob's ended at 500
  EXPECT_EQ(w.force_B, Eigen::Vector3d(-0.5, 0, 0));
  ASSERT_NE(s.activeAt(500, "/alice"), nullptr);
  EXPECT_EQ(s.activeAt(500, "/alice")->force.x(), -0.5);
  EXPECT_EQ(s.activeAt(500, "/bob"), nullptr);
  s.add(push(600, 0, Eigen::Vector3d::Zero()), "/alice");  // a zero push releases alice's
  EXPECT_EQ(s.wrenchAt(600, kI, kOrigin).force_B.norm(), 0.0);
  // Each source's stroke is its own contact: bob pushing from here is anchored here.
  s.add(push(700, 0, Eigen::Vector3d(0, 1, 0)), "/bob");
  EXPECT_EQ(s.wrenchAt(700, kI, Eigen::Vector3d(5, 0, 0)).force_B.y(), 1.0);
}

TEST(SimPushSchedule, TheSumDoesNotDependOnArrivalOrder) {
  // Lockstep determinism: two publishers' messages may arrive in either order.
  Push a = push(0, 0, Eigen::Vector3d(0.1, 0.2, 0.3));
  a.point_B = Eigen::Vector3d(0.3, 0, 0.05);
  Push b = push(0, 0, Eigen::Vector3d(1e-3, -7.7, 2.2));
  b.torque = Eigen::Vector3d(0.01, 0, 0.3);
  b.world_frame = false;
  Push c = push(0, 0, Eigen::Vector3d(3.3, 1e-5, 0));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  PushSchedule s1, s2;
  s1.add(a, "/a");
  s1.add(b, "/b");
  s1.add(c, "/c");
  s2.add(c, "/c");
  s2.add(b, "/b");
  s2.add(a, "/a");
  const BodyWrench w1 = s1.wrenchAt(0, R, kOrigin), w2 = s2.wrenchAt(0, R, kOrigin);
  EXPECT_EQ(w1.force_B, w2.force_B);  // bit-identical
  EXPECT_EQ(w1.torque_B, w2.torque_B);
  // And the sum is the sum of the parts (frames and application points per push).
  PushSchedule sa, sb, sc;
  sa.add(a);
  sb.add(b);
  sc.add(c);
  const Eigen::Vector3d f = sa.wrenchAt(0, R, kOrigin).force_B + sb.wrenchAt(0, R, kOrigin).force_B +
                            sc.wrenchAt(0, R, kOrigin).force_B;
  EXPECT_LT((w1.force_B - f).norm(), 1e-12);
}

TEST(SimPushSchedule, OneSourceKeepsTheOldSemantics) {
  PushSchedule s;
  s.add(push(100, 0, Eigen::Vector3d(1, 0, 0)));
  s.add(push(300, 50, Eigen::Vector3d(0, 2, 0)));
  EXPECT_EQ(s.wrenchAt(50, kI, kOrigin).force_B.norm(), 0.0);
  EXPECT_EQ(s.wrenchAt(100, kI, kOrigin).force_B.x(), 1.0);
  EXPECT_EQ(s.wrenchAt(299, kI, kOrigin).force_B.x(), 1.0);
  EXPECT_EQ(s.wrenchAt(300, kI, kOrigin).force_B.y(), 2.0);
  EXPECT_EQ(s.wrenchAt(350, kI, kOrigin).force_B.norm(), 0.0);  // ended; the first was replaced
  EXPECT_EQ(s.size(), 1u);
}

// --- a hand that left lets go --------------------------------------------------------------------

TEST(SimPushSchedule, AHandThatLeftLetsGoOfWhatItHoldsButTimedPushesRunOut) {
  PushSchedule s;
  s.add(push(100, 0, Eigen::Vector3d(1, 0, 0)), "/alice");    // held
  s.add(push(100, 400, Eigen::Vector3d(0, 2, 0)), "/bob");    // timed: 100..500
  s.add(push(100, 0, Eigen::Vector3d(0, 0, 3)), "/carol");    // held, stays
  EXPECT_EQ(s.wrenchAt(200, kI, kOrigin).force_B, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(s.letGo("/alice", 250));   // alice's publisher left at 250
  EXPECT_FALSE(s.letGo("/bob", 250));    // nothing held: bob's push keeps its duration
  EXPECT_FALSE(s.letGo("/nobody", 250));
  EXPECT_EQ(s.wrenchAt(249, kI, kOrigin).force_B, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.wrenchAt(250, kI, kOrigin).force_B, Eigen::Vector3d(0, 2, 3));  // alice's ends exactly there
  EXPECT_EQ(s.wrenchAt(499, kI, kOrigin).force_B, Eigen::Vector3d(0, 2, 3));
  EXPECT_EQ(s.wrenchAt(500, kI, kOrigin).force_B, Eigen::Vector3d(0, 0, 3));  // bob's ran out as scheduled
  EXPECT_EQ(s.activeAt(500, "/alice"), nullptr);
  EXPECT_FALSE(s.letGo("/alice", 600));  // let go once: nothing left to release
}

TEST(SimPushSchedule, LettingGoEndsPendingHeldPushesWithoutBringingBackWhatTheyReplace) {
  PushSchedule s;
  s.add(push(100, 1000, Eigen::Vector3d(1, 0, 0)), "/dave");  // timed 100..1100
  s.add(push(300, 0, Eigen::Vector3d(0, 1, 0)), "/dave");     // held from 300: replaces it there
  EXPECT_EQ(s.wrenchAt(200, kI, kOrigin).force_B, Eigen::Vector3d(1, 0, 0));
  EXPECT_TRUE(s.letGo("/dave", 200));  // left before its held push started
  EXPECT_EQ(s.wrenchAt(299, kI, kOrigin).force_B, Eigen::Vector3d(1, 0, 0));  // the timed one runs on ...
  EXPECT_EQ(s.wrenchAt(300, kI, kOrigin).force_B.norm(), 0.0);  // ... until the held one would have replaced it
  EXPECT_EQ(s.wrenchAt(900, kI, kOrigin).force_B.norm(), 0.0);
  // A held push starting exactly when the hand leaves acts not at all, and the one it replaced
  // (timed, still running) does not come back either.
  PushSchedule t;
  t.add(push(0, 1000, Eigen::Vector3d(1, 0, 0)), "/erin");
  t.add(push(500, 0, Eigen::Vector3d(0, 1, 0)), "/erin");
  EXPECT_EQ(t.wrenchAt(400, kI, kOrigin).force_B.x(), 1.0);
  EXPECT_TRUE(t.letGo("/erin", 500));
  EXPECT_EQ(t.wrenchAt(500, kI, kOrigin).force_B.norm(), 0.0);
  // A held push the stroke already stopped holds nothing.
  PushSchedule u;
  u.setContactStroke(0.5);
  u.add(push(0, 0, Eigen::Vector3d(1, 0, 0)), "/fay");
  u.wrenchAt(0, kI, kOrigin);
  EXPECT_EQ(u.wrenchAt(2, kI, Eigen::Vector3d(0.6, 0, 0)).force_B.norm(), 0.0);  // beyond the stroke
  EXPECT_FALSE(u.letGo("/fay", 3));
}

// --- with the physics ---------------------------------------------------------------------------

TEST(SimPushSchedule, InTheWorldAPushDrivenBeyondItsStrokeStops) {
  WorldParams wp;
  wp.gravity = 0.0;
  wp.ground = false;
  OdeWorld w(wp);
  SimVehicleConfig c;
  c.name = "hex";
  c.params = loadVehicleFromUrdfFile(urdf("hexarotor_tilted"));
  c.shape = loadCollisionShapeFromUrdfFile(urdf("hexarotor_tilted"), c.params.base_link);
  c.initial_position_W = Eigen::Vector3d(0, 0, 2);
  c.noise.enabled = false;
  w.addVehicle(c);
  w.pushes(0).setContactStroke(0.5);
  w.pushes(0).add(push(0, 0, Eigen::Vector3d(5, 0, 0)), "/person");  // held 5 N
  const double m = c.params.mass, a = 5.0 / m;
  int64_t t_cut = -1;
  for (int k = 0; k < 2000 && t_cut < 0; ++k) {
    w.step();
    for (const PushEvent& e : w.pushes(0).takeEvents()) t_cut = e.t_ns;
  }
  ASSERT_GE(t_cut, 0) << "the push never reached its stroke";
  const double t_expected = std::sqrt(2.0 * 0.5 / a);  // x = a t^2 / 2 = 0.5 m
  std::printf("5 N on the free hexarotor: stopped at t = %.3f s, %.4f m from its start (x = a t^2/2 = 0.5 m at %.3f s)\n",
              1e-9 * t_cut, w.state(0).x.p_W.x(), t_expected);
  EXPECT_NEAR(1e-9 * t_cut, t_expected, 0.003);  // within a few 1 ms physics steps
  const double v_cut = w.state(0).x.v_W.x();
  for (int k = 0; k < 500; ++k) w.step();
  EXPECT_EQ(w.state(0).push_B.force_B.norm(), 0.0);
  EXPECT_NEAR(w.state(0).x.v_W.x(), v_cut, 1e-9);  // coasting: nothing pushes any more
  EXPECT_NEAR(v_cut, a * t_expected, 0.01 * a * t_expected);
}
