// The wrench observer as a lockstep participant (aerial_phri/lockstep/observer_participant.h),
// behaviour against physics and the rules: the shipped hexarotor settings (read by the
// node's own reader from config/hexarotor_tilted_observer.yaml) estimate a constant push on the
// rigid-body model within the first-order response 1 - e^{-K t} (Ruggiero et al., ICRA 2014:
// the momentum residual is a first-order filter of the external wrench with gain K); a tare is
// refused while moving, naming the guard; an accepted tare removes a 10 % model-mass error; a
// stream that stops is waited for, held, then zero (named), and the estimator restarts without
// a transient when it returns; a live gain change applies at its period boundary only.
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "aerial_phri/common/yaml_param_source.h"
#include "recording_param_source.h"
#include "aerial_phri/dynamics/rk4_integrator.h"
#include "aerial_phri/lockstep/observer_participant.h"
#include "aerial_phri/model/allocation_matrix.h"
#include "test_vehicles.h"

namespace aerial_phri {
namespace lockstep {
namespace {

constexpr int64_t kPeriodNs = 2000000;  // 500 Hz, the simulator's control period
constexpr double kDt = 2e-3;

// The shipped settings as the node reads them (flight.launch sets mode and the model scale).
ObserverSettings shipped(double mass_scale = 1.0, bool automatic = false) {
  YamlParamSource src;
  src.load(std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/hexarotor_tilted_observer.yaml");
  src.set("mode", std::string("momentum"));
  src.set("model_mass_scale", mass_scale);
  src.set("model_inertia_scale", mass_scale);
  src.set("tare/automatic", automatic);
  return readObserverSettings(src);
}

// The tilted hexarotor at hover speeds (exact: the allocation's least squares) with a constant
// external wrench at the CoM, integrated at 1 kHz (rk4), sampled at 500 Hz; exact sensors.
struct Plant {
  explicit Plant(const VehicleParams& p) : params(p), dyn(p) {
    x.p_W = Eigen::Vector3d(0, 0, 1);
    Vector6d w = Vector6d::Zero();
    w(2) = p.mass * kGravity;
    hover = AllocationMatrix(p).matrix().completeOrthogonalDecomposition().solve(w).cwiseMax(0.0).cwiseSqrt();
    x.rotor_speeds = hover;
  }
  void period() {
    for (int s = 0; s < 2; ++s) x = rk4Step(dyn, x, hover, external, kDt / 2);
  }
  ObserverMeasurement measure() const {
    ObserverMeasurement m;
    m.p_W = x.p_W;
    m.R_W_B = x.R_W_B();
    m.v_B = m.R_W_B.transpose() * x.v_W;
    m.omega_B = x.omega_B;
    m.rotor_speeds = x.rotor_speeds;
    return m;
  }
  VehicleParams params;
  MultirotorDynamics dyn;
  BodyWrench external;
  MultirotorState x;
  Eigen::VectorXd hover;
};

TEST(ObserverParticipant, ConstantPushIsEstimatedAlongTheFirstOrderResponse) {
  // Given the shipped settings (force gain K = 0.8 rad/s: tau = 1.25 s) and a 1 N push along
  // world x on a hovering hexarotor,
  const ObserverSettings s = shipped();
  const VehicleParams hex = test::loadVehicle("hexarotor_tilted");
  ObserverParticipant obs(hex, s);
  Plant plant(hex);
  plant.external.force_B = Eigen::Vector3d(1.0, 0.0, 0.0);
  const double K = s.params.momentum_gain(0), tau = 1.0 / K;
  // When it answers every state for 5 tau,
  double at_tau = 0.0, worst = 0.0;
  const int n = static_cast<int>(std::lround(5.0 * tau / kDt));
  for (int k = 0; k <= n; ++k) {
    const ObserverParticipant::Answer a = obs.answer(k * kPeriodNs, plant.measure());
    EXPECT_EQ(a.stamp_ns, k * kPeriodNs);
    const double t = k * kDt, expected = 1.0 - std::exp(-K * t);
    worst = std::max(worst, std::abs(a.estimate.force_B.x() - expected));
    if (k == static_cast<int>(std::lround(tau / kDt))) at_tau = a.estimate.force_B.x();
    plant.period();
  }
  const double final_fx = obs.observer().wrench().force_B.x();
  std::printf("  1 N push: %.4f N after tau (1 - 1/e = 0.632), %.4f N after 5 tau (0.993); worst deviation from "
              "1 - e^{-Kt}: %.1e N\n", at_tau, final_fx, worst);
  // Then it follows 1 - e^{-Kt} (the momentum residual is exactly that first-order filter on the
  // same model: measured worst deviation 1e-13 N; bound 1e-6 N), 63 % after tau and > 99 %
  // after 5 tau (the issue: within x % after the time constant).
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(at_tau, 1.0 - std::exp(-1.0), 0.01);
  EXPECT_GT(final_fx, 0.985);
  EXPECT_LT(final_fx, 1.005);
  EXPECT_TRUE(obs.events().take().empty());  // nothing to say about good input
}

TEST(ObserverParticipant, TareIsRefusedWhileMovingNamingTheGuard) {
  // Given a 3 N push (1 m/s^2 on 2.9 kg) for 0.3 s: the vehicle moves at ~0.3 m/s,
  const VehicleParams hex = test::loadVehicle("hexarotor_tilted");
  ObserverParticipant obs(hex, shipped());
  Plant plant(hex);
  plant.external.force_B = Eigen::Vector3d(3.0, 0.0, 0.0);
  for (int k = 0; k <= 150; ++k) {
    obs.answer(k * kPeriodNs, plant.measure());
    plant.period();
  }
  // When a tare is requested, then it is refused with the speed guard, its number and parameter,
  // and the way to tare anyway.
  const ObserverParticipant::TareReply r = obs.requestTare();
  std::printf("  %s\n", r.message.c_str());
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("tare refused at t = 0.300 s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("moving: |v| = 0.3"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("tare/max_speed 0.050"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("tare/force tares unconditionally"), std::string::npos) << r.message;
  // And tare/force is accepted whatever the motion.
  EXPECT_TRUE(obs.forceTare().success);
}

TEST(ObserverParticipant, AcceptedTareRemovesAModelMassErrorAndReportsTheBias) {
  // Given a model 10 % light (model_mass_scale 0.9) hovering still: the rotors' thrust exceeds the
  // model's weight by 0.1 m g = 2.87 N, which the raw estimate reads as a downward push,
  const VehicleParams hex = test::loadVehicle("hexarotor_tilted");
  ObserverParticipant obs(hex, shipped(0.9));
  Plant plant(hex);
  const double error_N = 0.1 * hex.mass * kGravity;
  int k = 0;
  for (; k * kDt < 8.0; ++k) {
    obs.answer(k * kPeriodNs, plant.measure());
    plant.period();
  }
  const double raw_fz = obs.observer().raw().force_B.z();
  // When a tare is requested while steady, it is accepted (naming the window and wrench/bias),
  const ObserverParticipant::TareReply r = obs.requestTare();
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_NE(r.message.find("over the next 1 s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("wrench/bias"), std::string::npos) << r.message;
  // then completes after the window with the bias in the answer (the node publishes wrench/bias),
  bool tared = false;
  ObserverParticipant::Answer a;
  for (int j = 0; j < 600 && !tared; ++j, ++k) {
    a = obs.answer(k * kPeriodNs, plant.measure());
    tared = a.tared;
    plant.period();
  }
  ASSERT_TRUE(tared);
  bool logged = false;
  for (const ParticipantEvent& e : obs.events().take()) logged = logged || (e.key == "tare" && !e.throttle);
  EXPECT_TRUE(logged);
  std::printf("  model 10 %% light: raw f_z %.4f N (0.1 m g = %.4f N), bias f_z %.4f N, tared |f| %.2e N\n", raw_fz,
              error_N, a.bias.force_B.z(), a.estimate.force_B.norm());
  // Then the raw estimate held the model error (within 1 %: 8 s = 6.4 tau), the bias equals it
  // and the tared estimate is zero (< 1 % of it), while the untared one still carries it.
  EXPECT_NEAR(-raw_fz, error_N, 0.01 * error_N);
  EXPECT_NEAR(a.bias.force_B.z(), raw_fz, 0.01 * error_N);
  EXPECT_LT(a.estimate.force_B.norm(), 0.01 * error_N);
  EXPECT_NEAR(a.untared.force_B.z(), raw_fz, 0.01 * error_N);
}

TEST(ObserverParticipant, StoppedStreamIsWaitedForHeldThenZeroAndRestartsWithoutTransient) {
  const ObserverSettings s = shipped();
  const VehicleParams hex = test::loadVehicle("hexarotor_tilted");
  ObserverParticipant obs(hex, s);
  Plant plant(hex);
  plant.external.force_B = Eigen::Vector3d(0.0, 1.0, 0.0);
  int k = 0;
  for (; k * kDt < 4.0; ++k) {
    obs.answer(k * kPeriodNs, plant.measure());
    plant.period();
  }
  const double before = obs.observer().wrench().force_B.y();
  // Given motor_speed/measured stops: the next state is waited for (it covered the last one),
  ObserverParticipant::Answer a;
  obs.odometry(k * kPeriodNs, plant.measure());
  EXPECT_FALSE(obs.resolve(false, &a));
  // when the host forces it (the simulator republished), the newest sample is held (< 0.05 s old),
  ASSERT_TRUE(obs.resolve(true, &a));
  EXPECT_GT(a.estimate.force_B.y(), 0.9 * before);
  plant.period();
  ++k;
  // and beyond stale_timeout the estimate is zero, the stale stream named with its age.
  int held = 1;
  for (int j = 0; j < 60; ++j, ++k) {
    obs.odometry(k * kPeriodNs, plant.measure());
    ASSERT_TRUE(obs.resolve(true, &a));
    if (a.estimate.force_B.norm() > 0.0) {
      ASSERT_EQ(held, j + 1) << "an estimate after a zero one";
      ++held;
    }
    plant.period();
  }
  std::vector<ParticipantEvent> ev = obs.events().take();
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.front().key, "stale");
  EXPECT_NE(ev.front().text.find("motor_speed/measured stale: newest sample"), std::string::npos) << ev.front().text;
  std::printf("  stream stopped: held for %d periods (stale_timeout %.3f s = %d periods), then zero: %s\n",
              held, s.stale_timeout, static_cast<int>(std::lround(s.stale_timeout / kDt)), ev.front().text.c_str());
  // (a sample exactly stale_timeout old is still held: 25 periods of 2 ms)
  EXPECT_EQ(held, static_cast<int>(std::lround(s.stale_timeout / kDt)));
  // When the stream returns after a gap > stale_timeout (35 periods without an update), the
  // estimator restarts holding its residual: no transient.
  a = obs.answer(k * kPeriodNs, plant.measure());
  ev = obs.events().take();
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.front().key, "restart");
  std::printf("  restart: %s; estimate %.4f N (before the gap %.4f N)\n", ev.front().text.c_str(),
              a.estimate.force_B.y(), before);
  EXPECT_NEAR(a.estimate.force_B.y(), before, 0.02);
}

TEST(ObserverParticipant, BadRotorSpeedsZeroTheEstimateNamingTheField) {
  const VehicleParams hex = test::loadVehicle("hexarotor_tilted");
  ObserverParticipant obs(hex, shipped());
  Plant plant(hex);
  obs.answer(0, plant.measure());
  // Given a negative rotor speed (a speed is a magnitude), the estimate of that state is zero
  // (the untared one is the bias: none yet), with the field and the number named.
  ObserverMeasurement m = plant.measure();
  m.rotor_speeds(2) = -1.0;
  const ObserverParticipant::Answer a = obs.answer(kPeriodNs, m);
  EXPECT_EQ(a.estimate.force_B.norm(), 0.0);
  const std::vector<ParticipantEvent> ev = obs.events().take();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].text, "motor_speed/measured.angular_velocities[2] = -1 is negative (speeds are magnitudes, rad/s) "
                        "at t = 0.002 s; estimate zero");
  // and a wrong count names both numbers.
  m.rotor_speeds.resize(4);
  obs.answer(2 * kPeriodNs, m);
  EXPECT_NE(obs.events().take().at(0).text.find("angular_velocities has 4 entries, the vehicle has 6 rotors"),
            std::string::npos);
}

TEST(ObserverParticipant, LiveGainChangeAppliesAtItsPeriodBoundaryOnly) {
  const VehicleParams hex = test::loadVehicle("hexarotor_tilted");
  auto run = [&](bool change) {
    ObserverParticipant obs(hex, shipped());
    if (change) {
      const auto r = obs.liveTuning().request({{"momentum_gain_fx", 2.0}}, {}, 100 * kPeriodNs);
      EXPECT_TRUE(r.accepted) << r.message;
    }
    Plant plant(hex);
    plant.external.force_B = Eigen::Vector3d(1.0, 0.0, 0.0);
    std::vector<double> fx;
    for (int k = 0; k < 200; ++k) {
      fx.push_back(obs.answer(k * kPeriodNs, plant.measure()).estimate.force_B.x());
      plant.period();
    }
    return fx;
  };
  const std::vector<double> a = run(false), b = run(true);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(a[k], b[k]) << k;  // bit-identical before apply_at
  EXPECT_GT(b[199] - b[100], 1.5 * (a[199] - a[100]));       // faster after (K 0.8 -> 2)
  // A refused value names the parameter and keeps the gain.
  ObserverParticipant obs(hex, shipped());
  const auto r = obs.liveTuning().request({{"momentum_gain_fx", -1.0}}, {}, 0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("momentum/gain[0]"), std::string::npos) << r.message;
}

TEST(ObserverSettings, ReaderNamesTheKey) {
  auto message = [](const std::string& key, const std::string& value, bool with_mode = true) {
    YamlParamSource src;
    src.load(std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/hexarotor_tilted_observer.yaml");
    if (with_mode) src.set("mode", std::string("momentum"));
    if (!key.empty()) src.set(key, value);
    try {
      readObserverSettings(src);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("", ""), "");
  EXPECT_NE(message("", "", false).find("`mode` is not set"), std::string::npos);
  EXPECT_NE(message("momentum/gain", "[1, 2, 3]").find("`momentum/gain` must be a list of 6 numbers"),
            std::string::npos);
  EXPECT_NE(message("stale_timeout", "0").find("`stale_timeout` must be in (0, 10] s, got 0"), std::string::npos);
  EXPECT_NE(message("model_mass_scale", "20").find("`model_mass_scale` must be in (0, 10], got 20"),
            std::string::npos);
  EXPECT_NE(message("tare/force_frame", "up").find("`tare/force_frame` must be `world` or `body`"),
            std::string::npos);
  EXPECT_NE(message("tare/automatic", "3.5").find("tare/automatic"), std::string::npos);
}

// One reader for the node and the batch runner: every key of every shipped file is one it reads
// (the node and the runner cannot disagree on a key or a default: there is no second copy).
TEST(ObserverSettings, EveryShippedKeyIsRead) {
  for (const char* vehicle : {"hexarotor_tilted", "octorotor_tilted", "crazyflie_plus", "crazyflie_x"}) {
    YamlParamSource src;
    src.load(std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/" + vehicle + "_observer.yaml");
    src.set("mode", std::string("momentum"));
    test::RecordingParamSource rec(src);
    EXPECT_NO_THROW(readObserverSettings(rec)) << vehicle;
    for (const std::string& k : rec.unasked()) ADD_FAILURE() << vehicle << "_observer.yaml: `" << k << "` is read by no one";
  }
}

}  // namespace
}  // namespace lockstep
}  // namespace aerial_phri
