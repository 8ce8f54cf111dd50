// LossOfControlMonitor and Geofence (issue 16, "loss of control"): each trigger fires with its
// named reason and numbers, after its time and not before; aggressive but legal flight (the
// hexarotor flying the shipped six_dof_tracking timeline with its 0.2 rad rolls, Crazyflie 0.5 m
// steps with both quadrotor laws) trips nothing, and the margins are printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/closed_loop_harness.h"
#include "aerial_phri/control/geofence.h"
#include "aerial_phri/control/loss_of_control_monitor.h"
#include "aerial_phri/model/wrench_envelope.h"
#include "aerial_phri/trajectory/envelope_stretcher.h"
#include "aerial_phri/trajectory/timeline.h"
#include "aerial_phri/trajectory/trajectory_generator.h"
#include "hover_loop.h"

using namespace aerial_phri;

namespace {

constexpr double kDt = 0.002;  // s, the control period (500 Hz)

ControlState level(double z = 1.0) {
  ControlState x;
  x.p_W = Eigen::Vector3d(0, 0, z);
  return x;
}

// Runs `n` periods of state x (saturated as given); returns the period index it tripped at, -1.
int runUntilTrip(LossOfControlMonitor* m, const ControlState& x, bool saturated, int n) {
  for (int i = 0; i < n; ++i) {
    m->setState(x);
    m->setSaturated(saturated);
    m->update(i == 0 ? 0.0 : kDt);
    if (m->tripped()) return i;
  }
  return -1;
}

ControlReference toReference(const TrajectoryPoint& p) {
  ControlReference r;
  r.p_W = p.p_W;
  r.v_W = p.v_W;
  r.a_W = p.a_W;
  r.jerk_W = p.jerk_W;
  r.snap_W = p.snap_W;
  r.R_W_B = p.R_W_B;
  r.omega_B = p.R_W_B.transpose() * p.omega_W;
  r.omega_dot_B = p.R_W_B.transpose() * p.omega_dot_W;
  return r;
}

}  // namespace

TEST(LossOfControl, ParamsNameTheKey) {
  LossOfControlParams p;
  EXPECT_EQ(p.validate(), "");
  p.max_tilt = 4.0;
  EXPECT_NE(p.validate().find("`loss_of_control/max_tilt`"), std::string::npos) << p.validate();
  p = LossOfControlParams();
  p.impact_window = 0.0;
  EXPECT_NE(p.validate().find("`loss_of_control/impact_window`"), std::string::npos);
  EXPECT_THROW(LossOfControlMonitor m(p), std::invalid_argument);
}

TEST(LossOfControl, TiltTripsAfterItsTime) {
  // Given a vehicle rolled 1.6 rad (on its side), default 1.2 rad for 0.2 s.
  LossOfControlMonitor m;
  ControlState x = level();
  x.R_W_B = rotationFromRollPitchYaw(1.6, 0.0, 0.0);
  // Then it trips exactly 0.2 s (100 periods) after the first tilted sample, naming the tilt.
  EXPECT_EQ(runUntilTrip(&m, x, false, 1000), 100);
  EXPECT_EQ(m.reason(), LossOfControlMonitor::Reason::kTilt);
  EXPECT_NE(m.description().find("tilt 1.60 rad > 1.20 rad"), std::string::npos) << m.description();
  std::printf("tilt: %s\n", m.description().c_str());
  // A brief excursion (0.1 s) followed by level flight never trips.
  LossOfControlMonitor m2;
  for (int i = 0; i < 50; ++i) {
    m2.setState(x);
    m2.update(kDt);
  }
  EXPECT_EQ(runUntilTrip(&m2, level(), false, 1000), -1);
  EXPECT_EQ(runUntilTrip(&m2, x, false, 99), -1);  // the timer restarted from zero
  // Upside down (the seen crash) trips too.
  LossOfControlMonitor m3;
  ControlState flipped = level(0.0);
  flipped.R_W_B = rotationFromRollPitchYaw(M_PI, 0.0, 0.0);
  EXPECT_EQ(runUntilTrip(&m3, flipped, false, 1000), 100);
}

TEST(LossOfControl, RateTripsAfterItsTime) {
  LossOfControlMonitor m;
  ControlState x = level();
  x.omega_B = Eigen::Vector3d(25.0, 0.0, 0.0);  // rad/s > 20
  EXPECT_EQ(runUntilTrip(&m, x, false, 1000), 100);
  EXPECT_EQ(m.reason(), LossOfControlMonitor::Reason::kRate);
  EXPECT_NE(m.description().find("body rate 25.0 rad/s > 20.0 rad/s"), std::string::npos)
      << m.description();
  std::printf("rate: %s\n", m.description().c_str());
  LossOfControlMonitor m2;
  x.omega_B = Eigen::Vector3d(19.0, 0.0, 0.0);
  EXPECT_EQ(runUntilTrip(&m2, x, false, 1000), -1);
}

TEST(LossOfControl, ImpactTripsOnAHardStopNearTheGround) {
  // Given a fall at 5 m/s that stops within one period at 0.05 m: impact.
  LossOfControlMonitor m;
  ControlState x = level(0.3);
  x.v_W = Eigen::Vector3d(0, 0, -5.0);
  EXPECT_EQ(runUntilTrip(&m, x, false, 10), -1);
  x.p_W.z() = 0.05;
  x.v_W.setZero();
  EXPECT_EQ(runUntilTrip(&m, x, false, 1), 0);
  EXPECT_EQ(m.reason(), LossOfControlMonitor::Reason::kImpact);
  std::printf("impact: %s\n", m.description().c_str());
  // The same stop 2 m up (a hard brake in the air) is not an impact.
  LossOfControlMonitor m2;
  x = level(2.0);
  x.v_W.z() = -5.0;
  runUntilTrip(&m2, x, false, 10);
  x.v_W.z() = 0.0;
  EXPECT_EQ(runUntilTrip(&m2, x, false, 10), -1);
  // A landing: 0.3 m/s descent, touchdown: nothing.
  LossOfControlMonitor m3;
  x = level(0.1);
  x.v_W.z() = -0.3;
  runUntilTrip(&m3, x, false, 50);
  x.p_W.z() = 0.02;
  x.v_W.z() = 0.0;
  EXPECT_EQ(runUntilTrip(&m3, x, false, 100), -1);
  // A climb away from the ground at 3 m/s (a rise without a descent before it): nothing.
  LossOfControlMonitor m4;
  x = level(0.02);
  EXPECT_EQ(runUntilTrip(&m4, x, false, 5), -1);
  x.v_W.z() = 3.0;
  EXPECT_EQ(runUntilTrip(&m4, x, false, 50), -1);
}

TEST(LossOfControl, SustainedSaturationTrips) {
  LossOfControlMonitor m;
  // 1 s default: 500 periods of clipped allocation, counted from the first.
  EXPECT_EQ(runUntilTrip(&m, level(), true, 2000), 500);
  EXPECT_EQ(m.reason(), LossOfControlMonitor::Reason::kSaturation);
  std::printf("saturation: %s\n", m.description().c_str());
  // Intermittent clipping (0.9 s on, one period off) never trips.
  LossOfControlMonitor m2;
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(runUntilTrip(&m2, level(), true, 450), -1);
    EXPECT_EQ(runUntilTrip(&m2, level(), false, 1), -1);
  }
}

TEST(LossOfControl, SaturatedWhileRecoveringNeverTrips) {
  // A person's 30 N shove of 0.34 s left the hexarotor at 3 m/s, 0.5 m from its reference; it
  // braked at its lateral limit (2.6 m/s^2, allocation clipped) and was cut 1 s into the clipping,
  // upright at 1 m, dropping it. Given that recovery, clipped throughout: braking from 3 m/s to
  // rest (1.15 s), then flying back at 2.6 m/s^2 for 1.2 s (still short of the reference), it
  // never trips.
  LossOfControlMonitor m;
  ControlState x = level();
  const double a = 2.6, v0 = 3.0, t_stop = v0 / a;
  double longest = 0.0;
  for (int i = 0; i < static_cast<int>((t_stop + 1.2) / kDt); ++i) {
    const double t = i * kDt;
    const double tb = std::min(t, t_stop), tr = std::max(0.0, t - t_stop);
    x.p_W.x() = 0.5 + v0 * tb - 0.5 * a * tb * tb - 0.5 * a * tr * tr;
    x.v_W.x() = t < t_stop ? v0 - a * t : -a * tr;
    m.setState(x);
    m.setReference(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero());
    m.setSaturated(true);
    ASSERT_TRUE(m.update(i == 0 ? 0.0 : kDt)) << "tripped at t = " << t << " s: " << m.description();
    longest = std::max(longest, m.saturationDuration());
  }
  // The clock restarts at each 0.1 m/s of braking (0.038 s at 2.6 m/s^2) and runs at most while
  // the speed is within 0.1 m/s of rest around the stop: measured 0.058 s (0.1 s here).
  std::printf("clipped for 2.35 s while recovering: longest counted %.3f s (trips at %.1f s)\n", longest,
              m.params().saturation_time);
  EXPECT_LT(longest, 0.1);
  // Clipped and pushed away ever faster (1 m/s^2), or held at rest beyond the envelope with the
  // state's noise (+-0.05 m/s): both trip after saturation_time, 500 periods.
  for (int noisy = 0; noisy < 2; ++noisy) {
    LossOfControlMonitor m2;
    int tripped_at = -1;
    for (int i = 0; i < 2000 && tripped_at < 0; ++i) {
      const double t = i * kDt;
      x.p_W.x() = noisy ? 0.3 : 0.5 + 0.5 * t * t;
      x.v_W.x() = noisy ? 0.05 * ((i % 7) - 3) / 3.0 : t;
      m2.setState(x);
      m2.setReference(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero());
      m2.setSaturated(true);
      m2.update(i == 0 ? 0.0 : kDt);
      if (m2.tripped()) tripped_at = i;
    }
    EXPECT_EQ(tripped_at, 500) << (noisy ? "held at rest" : "pushed away");
    EXPECT_EQ(m2.reason(), LossOfControlMonitor::Reason::kSaturation);
    if (tripped_at >= 0) std::printf("%s: %s\n", noisy ? "held at rest" : "pushed away", m2.description().c_str());
  }
}

TEST(LossOfControl, RunawayTripsOnlyWhileAcceleratingAway) {
  // Given a vehicle 1.5 m from its reference, accelerating away at 5 m/s^2 (a push stronger
  // than the law's acceleration bound): it trips 0.5 s (250 periods) after the first sample.
  LossOfControlMonitor m;
  ControlState x = level();
  int tripped_at = -1;
  for (int i = 0; i < 1000 && tripped_at < 0; ++i) {
    x.p_W.x() = 1.5 + 0.5 * 5.0 * (i * kDt) * (i * kDt);
    x.v_W.x() = 1.0 + 5.0 * i * kDt;
    m.setState(x);
    m.setReference(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero());
    m.update(i == 0 ? 0.0 : kDt);
    if (m.tripped()) tripped_at = i;
  }
  EXPECT_EQ(tripped_at, 250);
  EXPECT_EQ(m.reason(), LossOfControlMonitor::Reason::kRunaway);
  std::printf("runaway: %s\n", m.description().c_str());
  // An 8 m excursion that decelerates (the Crazyflie released at 8 m/s, braking at 4 m/s^2):
  // under control, never trips.
  LossOfControlMonitor m2;
  for (int i = 0; i < 1000; ++i) {
    const double t = i * kDt, v = std::max(0.0, 8.0 - 4.0 * t);
    x.p_W.x() = 0.5 + 8.0 * std::min(t, 2.0) - 2.0 * std::min(t, 2.0) * std::min(t, 2.0);
    x.v_W.x() = v;
    m2.setState(x);
    m2.setReference(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero());
    ASSERT_TRUE(m2.update(i == 0 ? 0.0 : kDt)) << m2.description();
  }
  // A reference that runs ahead (the vehicle lags 3 m but flies towards it): never trips.
  LossOfControlMonitor m3;
  for (int i = 0; i < 1000; ++i) {
    x.p_W.x() = 1.0 * i * kDt;
    x.v_W.x() = 1.0;
    m3.setState(x);
    m3.setReference(Eigen::Vector3d(3.0 + 2.0 * i * kDt, 0, 1), Eigen::Vector3d(2.0, 0, 0));
    ASSERT_TRUE(m3.update(i == 0 ? 0.0 : kDt)) << m3.description();
  }
}

TEST(LossOfControl, LatchesUntilResetAndRejectsNaN) {
  LossOfControlMonitor m;
  ControlState x = level();
  x.R_W_B = rotationFromRollPitchYaw(M_PI, 0.0, 0.0);
  runUntilTrip(&m, x, false, 200);
  ASSERT_TRUE(m.tripped());
  EXPECT_EQ(runUntilTrip(&m, level(), false, 1), 0);  // still tripped
  m.reset();
  EXPECT_FALSE(m.tripped());
  ControlState bad = level();
  bad.v_W.x() = NAN;
  m.setState(bad);
  EXPECT_FALSE(m.update(kDt));
  EXPECT_FALSE(m.tripped());
  EXPECT_EQ(m.rejectReason(), "state.v_W is not finite");
  // Disabled: nothing ever trips.
  LossOfControlParams off;
  off.enabled = false;
  LossOfControlMonitor m2(off);
  EXPECT_EQ(runUntilTrip(&m2, x, true, 2000), -1);
}

// The hexarotor flies the shipped six_dof_tracking timeline (0.2 rad roll and pitch, the moves
// while tilted, the 0.52 rad yaw; fitted to the envelope as the trajectory node does), feedback
// linearization, controller model 10 % light: no trigger; the margins are printed.
TEST(LossOfControl, SixDofTimelineNeverTrips) {
  Timeline timeline = loadTimelineFile(std::string(AERIAL_PHRI_SOURCE_DIR) +
                                       "/config/timeline_six_dof_tracking.yaml");
  timeline.start_position_W = Eigen::Vector3d(0, 0, 1);
  test::HoverLoop loop("hexarotor_tilted", "feedback_linearization", 0.9);
  const WrenchEnvelope envelope(loop.plant);
  timeline = EnvelopeStretcher(envelope, EnvelopeStretchParams()).fit(timeline);
  TrajectoryGenerator gen(timeline);
  LossOfControlMonitor m;
  Geofence fence;
  const double t_end = gen.endTime();
  int saturated = 0;
  while (loop.harness.time() < t_end) {
    const TrajectoryPoint ref = gen.sample(loop.harness.time());
    loop.harness.step(toReference(ref));
    const ControlState x = ControlState::fromMultirotorState(loop.harness.state());
    m.setState(x);
    m.setReference(ref.p_W, ref.v_W);
    m.setSaturated(loop.allocator.saturated());
    saturated += loop.allocator.saturated();
    ASSERT_TRUE(m.update(loop.harness.dt())) << "t = " << loop.harness.time() << ": " << m.description();
    fence.setPosition(x.p_W);
    fence.update(loop.harness.dt());
    ASSERT_FALSE(fence.breached()) << fence.description();
  }
  std::printf("six_dof_tracking (%.0f s): max tilt %.3f rad (limit %.2f), max |omega| %.3f rad/s "
              "(limit %.1f), longest saturation %.3f s (limit %.1f; %d clipped periods), largest "
              "vertical stop %.3f m/s (limit %.1f), farthest from the reference %.3f m (runaway "
              "limit %.1f m)\n",
              t_end, m.maxTiltSeen(), m.params().max_tilt, m.maxRateSeen(), m.params().max_rate,
              m.maxSaturationSeen(), m.params().saturation_time, saturated,
              m.maxVerticalRiseSeen(), m.params().impact_speed, m.maxReferenceDistanceSeen(),
              m.params().runaway_distance);
  EXPECT_LT(m.maxReferenceDistanceSeen(), 0.5 * m.params().runaway_distance);
  EXPECT_LT(m.maxTiltSeen(), 0.5 * m.params().max_tilt);
  EXPECT_LT(m.maxRateSeen(), 0.5 * m.params().max_rate);
  EXPECT_LT(m.maxSaturationSeen(), 0.5 * m.params().saturation_time);
}

// Crazyflie 0.5 m steps in x, z and x-y (the haptic-interface paper experiments 1-2) with both
// quadrotor laws and both layouts, model 10 % light: no trigger.
TEST(LossOfControl, CrazyflieStepsNeverTrip) {
  const Eigen::Vector3d steps[3] = {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0, 0.5),
                                    Eigen::Vector3d(0.5, 0.5, 0)};
  for (const char* vehicle : {"crazyflie_x", "crazyflie_plus"}) {
    for (const char* law : {"cascaded_pid", "geometric"}) {
      test::HoverLoop loop(vehicle, law, 0.9);
      LossOfControlMonitor m;
      for (const Eigen::Vector3d& s : steps) {
        const double t0 = loop.harness.time();
        loop.reference.p_W = Eigen::Vector3d(0, 0, 1) + s;
        while (loop.harness.time() < t0 + 5.0) {
          loop.harness.step(loop.reference);
          m.setState(ControlState::fromMultirotorState(loop.harness.state()));
          m.setReference(loop.reference.p_W, loop.reference.v_W);
          m.setSaturated(loop.allocator.saturated());
          ASSERT_TRUE(m.update(loop.harness.dt())) << vehicle << " " << law << ": " << m.description();
        }
        loop.reference.p_W = Eigen::Vector3d(0, 0, 1);
        const double t1 = loop.harness.time();
        while (loop.harness.time() < t1 + 5.0) {
          loop.harness.step(loop.reference);
          m.setState(ControlState::fromMultirotorState(loop.harness.state()));
          m.setReference(loop.reference.p_W, loop.reference.v_W);
          m.setSaturated(loop.allocator.saturated());
          ASSERT_TRUE(m.update(loop.harness.dt())) << vehicle << " " << law << ": " << m.description();
        }
      }
      std::printf("%s %s 0.5 m steps: max tilt %.3f rad (limit %.2f), max |omega| %.2f rad/s "
                  "(limit %.1f), longest saturation %.3f s (limit %.1f), farthest from the "
                  "reference %.3f m (runaway limit %.1f m)\n",
                  vehicle, law, m.maxTiltSeen(), m.params().max_tilt, m.maxRateSeen(),
                  m.params().max_rate, m.maxSaturationSeen(), m.params().saturation_time,
                  m.maxReferenceDistanceSeen(), m.params().runaway_distance);
      EXPECT_LT(m.maxTiltSeen(), 0.6 * m.params().max_tilt);
      EXPECT_LT(m.maxRateSeen(), 0.6 * m.params().max_rate);
      EXPECT_LT(m.maxSaturationSeen(), 0.6 * m.params().saturation_time);
    }
  }
}

// A 2 N push along world x for 3 s on the Crazyflie (7x its weight) in the core loop: the
// monitor trips (what it was missing when the vehicle flew 3.9 km).
TEST(LossOfControl, CrazyflieOverpoweredPushTrips) {
  test::HoverLoop loop("crazyflie_x", "cascaded_pid", 0.9);
  LossOfControlMonitor m;
  while (loop.harness.time() < 3.0 && !m.tripped()) {
    loop.harness.step(loop.reference, Eigen::Vector3d(2.0, 0, 0));
    m.setState(ControlState::fromMultirotorState(loop.harness.state()));
    m.setReference(loop.reference.p_W, loop.reference.v_W);
    m.setSaturated(loop.allocator.saturated());
    m.update(loop.harness.dt());
  }
  ASSERT_TRUE(m.tripped());
  std::printf("Crazyflie 2 N push: tripped after %.3f s: %s (%s)\n", loop.harness.time(),
              m.description().c_str(), LossOfControlMonitor::reasonName(m.reason()));
}

TEST(Geofence, HoldsAtTheFenceThenLands) {
  GeofenceParams p;
  p.workspace_min_W = Eigen::Vector3d(-5, -5, -1);
  p.workspace_max_W = Eigen::Vector3d(5, 5, 4);
  p.margin = 1.0;
  p.dwell = 2.0;
  Geofence f(p);
  f.setPosition(Eigen::Vector3d(5.9, 0, 1));  // outside the workspace, inside the margin
  f.update(kDt);
  EXPECT_FALSE(f.breached());
  f.setPosition(Eigen::Vector3d(6.1, -2, 1));
  f.update(kDt);
  ASSERT_TRUE(f.breached());
  EXPECT_TRUE(f.holdPosition_W().isApprox(Eigen::Vector3d(5, -2, 1)));
  EXPECT_NE(f.description().find("on x"), std::string::npos) << f.description();
  std::printf("geofence: %s\n", f.description().c_str());
  for (int i = 0; i < 999; ++i) f.update(kDt);
  EXPECT_FALSE(f.dwellOver());  // 1.998 s
  f.update(kDt);
  EXPECT_TRUE(f.dwellOver());
  p.margin = -1.0;
  EXPECT_NE(p.validate().find("`geofence/margin`"), std::string::npos);
}
