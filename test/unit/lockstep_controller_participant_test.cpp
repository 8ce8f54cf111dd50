// lockstep::ControllerParticipant (the controller's behaviour for the node and the batch runner)
// flying the tilted hexarotor in a small lockstep loop without ROS: 500 Hz answers, 1 kHz rk4
// plant with the motor model, one period of command delay, a ground that holds the vehicle at
// z = 0. Settings and gains from the shipped config/hexarotor_tilted_feedback_linearization.yaml
// through the one reader both hosts use. Each test states the requirement, the measured value and
// the margin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/common/yaml_param_source.h"
#include "aerial_phri/dynamics/multirotor_dynamics.h"
#include "aerial_phri/dynamics/rk4_integrator.h"
#include "aerial_phri/lockstep/controller_participant.h"
#include "aerial_phri/model/static_wrench_solver.h"
#include "test_vehicles.h"

namespace aerial_phri {
namespace lockstep {
namespace {

constexpr int64_t kPeriod = 2000000;  // ns: 500 Hz

YamlParamSource configSource() {
  YamlParamSource src;
  src.load(std::string(AERIAL_PHRI_SOURCE_DIR) + "/config/hexarotor_tilted_feedback_linearization.yaml");
  src.set("law", std::string("\"feedback_linearization\""));
  return src;
}

GainMap configGains(const YamlParamSource& src) {
  GainMap gains;
  const std::string prefix = "feedback_linearization/";
  for (const std::string& k : src.keys()) {
    if (k.compare(0, prefix.size(), prefix) != 0) continue;
    std::vector<double> v;
    try {
      src.get(k, &v);
    } catch (const std::runtime_error&) {
      double x = 0.0;
      src.get(k, &x);
      v = {x};
    }
    gains[k.substr(prefix.size())] = v;
  }
  return gains;
}

// The lockstep loop: the participant answers state t_k, its command acts from t_{k+1}.
struct Loop {
  explicit Loop(ControllerSettings s = readControllerSettings(configSource()),
                const Eigen::Vector3d& p0_W = Eigen::Vector3d(0, 0, 1))
      : plant(test::loadVehicle("hexarotor_tilted")),
        dynamics(plant),
        c(plant, configGains(configSource()), s) {
    x.p_W = p0_W;
    const StaticWrenchSolution hover = solveHover(plant);
    x.rotor_speeds = p0_W.z() > 0.0 ? hover.omega : Eigen::VectorXd::Zero(plant.n());
    applied = x.rotor_speeds;
  }
  ControlState state() const {
    ControlState s;
    s.p_W = x.p_W;
    s.v_W = x.v_W;
    s.R_W_B = x.R_W_B();
    s.omega_B = x.omega_B;
    return s;
  }
  /// One period: the state t_k answered, a reference stamped t_k delivered (if given), physics.
  /// act false: a starved controller misses this state, the rotors hold its last command.
  void step(const TrajectoryPoint* reference = nullptr, bool act = true) {
    Eigen::VectorXd cmd = applied;
    history.push_back(state());
    if (history.size() > 64) history.erase(history.begin());
    if (act) {
      ControlState s = history[history.size() - 1 - std::min<size_t>(lag, history.size() - 1)];
      if (noisy) {
        std::normal_distribution<double> n(0.0, 1.0);
        auto v3 = [&](double sigma) -> Eigen::Vector3d {
          return sigma * Eigen::Vector3d(n(noise_rng), n(noise_rng), n(noise_rng));
        };
        s.p_W += v3(0.001);
        s.v_W += v3(0.01);
        s.R_W_B = s.R_W_B * expSO3(v3(0.002));
        s.omega_B += v3(0.005);
      }
      c.odometry(t, s);
      cmd = c.answer(t, s);
      last_command = cmd;
      if (reference) c.reference(t, *reference);
    }
    for (int i = 0; i < 2; ++i) {
      x = rk4Step(dynamics, x, applied, disturbance, 1e-3);
      if (x.p_W.z() < 0.0) {  // the ground holds it
        x.p_W.z() = 0.0;
        x.v_W.z() = std::max(0.0, x.v_W.z());
      }
    }
    applied = cmd;
    t += kPeriod;
  }
  bool sawEvent(const std::string& key, std::string* text = nullptr) {
    bool seen = false;
    for (const ParticipantEvent& e : c.events().take()) {
      if (e.key != key) continue;
      seen = true;
      if (text) *text = e.text;
    }
    return seen;
  }
  double time() const { return 1e-9 * static_cast<double>(t); }

  VehicleParams plant;
  MultirotorDynamics dynamics;
  ControllerParticipant c;
  MultirotorState x;
  Eigen::VectorXd applied, last_command;
  std::vector<ControlState> history;
  size_t lag = 0;  ///< periods: a starved controller reads a state this old
  bool noisy = false;  ///< docs/conventions.md's default sensor noise on the state the controller reads
  std::mt19937 noise_rng{11};
  BodyWrench disturbance;  ///< on the plant (N, N m, body): a centre-of-mass offset, say
  int64_t t = 0;
};

TEST(ControllerParticipant, SettingsReaderNamesKeyAndRange) {
  // Given the shipped YAML: the reader's values are the struct's defaults where the file is silent.
  const ControllerSettings s = readControllerSettings(configSource());
  EXPECT_EQ(s.law, "feedback_linearization");
  const ControllerSettings d;
  EXPECT_DOUBLE_EQ(s.touchdown_lag, d.touchdown_lag);
  // When a value is out of range or of the wrong type, Then the key is named.
  YamlParamSource bad = configSource();
  bad.set("descent_speed", 5.0);
  try {
    readControllerSettings(bad);
    FAIL() << "descent_speed 5 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("`~descent_speed` must be in (0, 2], got 5"), std::string::npos) << e.what();
  }
  YamlParamSource wrong = configSource();
  wrong.set("reference_limits/workspace_min", std::string("[1, 2]"));
  try {
    readControllerSettings(wrong);
    FAIL() << "a 2-element workspace_min accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("reference_limits/workspace_min"), std::string::npos) << e.what();
  }
}

TEST(ControllerParticipant, TakeoffRefusedWithoutOdometry) {
  Loop l;
  const ControllerReply r = l.c.takeoff();
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message, "no fresh odometry");
  // The start-up status is the first mode change (the node publishes it latched).
  const auto changes = l.c.takeModeChanges();
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].mode, ControllerMode::kDisarmed);
  EXPECT_EQ(changes[0].why, "start-up");
}

TEST(ControllerParticipant, StaleReferenceHoldsLastPositionLevel) {
  // Requirement (DESIGN.md, Errors and safety): a reference older than ~reference_timeout holds
  // its position, level, its yaw. Given a reference moving at 0.3 m/s in x for 1 s, then silence.
  Loop l;
  l.c.armAtStart();
  TrajectoryPoint r;
  r.v_W = Eigen::Vector3d(0.3, 0.0, 0.0);
  for (int k = 0; k < 500; ++k) {
    r.p_W = Eigen::Vector3d(0.3 * l.time(), 0.0, 1.0);
    l.step(&r);
  }
  const Eigen::Vector3d last = r.p_W;
  l.c.events().take();
  for (int k = 0; k < 1500; ++k) l.step();  // 3 s without reference
  std::string text;
  const double error = (l.x.p_W - last).norm(), speed = l.x.v_W.norm();
  const double tilt = std::acos(std::min(1.0, l.x.R_W_B()(2, 2)));
  std::printf("[stale reference] after 3 s: |p - p_last| = %.4f m, |v| = %.4f m/s, tilt %.4f rad "
              "(requirement: hold the last reference's position, level)\n", error, speed, tilt);
  EXPECT_LT(error, 0.02);  // measured 0.0021 m; 2 cm margin for a law retune
  EXPECT_LT(speed, 0.01);
  EXPECT_LT(tilt, 0.01);
  EXPECT_EQ(l.c.mode(), ControllerMode::kArmed);
}

TEST(ControllerParticipant, AbsurdEstimateRejectedByName) {
  // Requirement: an absurd estimate is rejected with a named warning and counts as zero.
  ControllerSettings s = readControllerSettings(configSource());
  s.disturbance_feedback = true;
  Loop a(s), b(s);
  a.c.armAtStart();
  b.c.armAtStart();
  BodyWrench absurd, zero;
  absurd.force_B = Eigen::Vector3d(1e6, 0.0, 0.0);
  for (int k = 0; k < 50; ++k) {
    a.step();
    b.step();
    EXPECT_EQ(a.c.estimate(a.t - kPeriod, absurd), ControllerParticipant::Input::kRejected);
    b.c.estimate(b.t - kPeriod, zero);
  }
  std::string text;
  EXPECT_TRUE(a.sawEvent("estimate_rejected", &text));
  std::printf("[absurd estimate] %s\n", text.c_str());
  EXPECT_NE(text.find("~estimate_max_force"), std::string::npos) << text;
  // Then the command equals the run fed zero, bit for bit.
  EXPECT_TRUE(a.last_command == b.last_command);
  EXPECT_LT((a.x.p_W - Eigen::Vector3d(0, 0, 1)).norm(), 1e-3);
}

TEST(ControllerParticipant, LandDescendsAtDescentSpeedThenDisarmsAtTouchdown) {
  const ControllerSettings s = readControllerSettings(configSource());
  Loop l(s);
  l.c.armAtStart();
  for (int k = 0; k < 250; ++k) l.step();  // settle 0.5 s at 1 m
  ASSERT_TRUE(l.c.land().success);
  const double t_land = l.time();
  double t_08 = -1.0, t_03 = -1.0, t_off = -1.0;
  while (l.time() < t_land + 8.0) {
    l.step();
    if (t_08 < 0.0 && l.x.p_W.z() < 0.8) t_08 = l.time();
    if (t_03 < 0.0 && l.x.p_W.z() < 0.3) t_03 = l.time();
    if (t_off < 0.0 && l.c.mode() == ControllerMode::kDisarmed) t_off = l.time();
  }
  ASSERT_GT(t_03, t_08);
  const double speed = 0.5 / (t_03 - t_08);
  // Touchdown: the ground holds the vehicle once the reference is touchdown_lag below it, i.e.
  // about (1 m + lag) / descent_speed after the land request.
  const double t_expected = (1.0 + s.touchdown_lag) / s.descent_speed;
  std::printf("[land] descent %.4f m/s between 0.8 and 0.3 m (~descent_speed %.2f m/s); disarmed %.3f s after land "
              "(expected ~%.3f s); command after touchdown max %.1f rad/s\n", speed, s.descent_speed,
              t_off - t_land, t_expected, l.last_command.maxCoeff());
  EXPECT_NEAR(speed, s.descent_speed, 0.05 * s.descent_speed);  // measured within 1 %
  ASSERT_GT(t_off, 0.0);
  EXPECT_NEAR(t_off - t_land, t_expected, 0.1);  // measured 4.002 s vs 4.000 s
  EXPECT_EQ(l.last_command.maxCoeff(), 0.0);
  EXPECT_LT(l.x.p_W.z(), 1e-3);
}

TEST(ControllerParticipant, LossOfControlTripsToZerosAndOnlyTakeoffRearms) {
  const ControllerSettings s = readControllerSettings(configSource());
  Loop l(s);
  l.c.armAtStart();
  for (int k = 0; k < 10; ++k) l.step();
  // When the measured attitude is upside down (tilt pi > ~loss_of_control/max_tilt) ...
  ControlState flipped = l.state();
  flipped.R_W_B = rotationFromRollPitchYaw(M_PI - 0.1, 0.0, 0.0);
  int64_t t = l.t;
  int periods = 0;
  Eigen::VectorXd cmd;
  while (l.c.mode() != ControllerMode::kCrashed && periods < 1000) {
    l.c.odometry(t, flipped);
    cmd = l.c.answer(t, flipped);
    t += kPeriod;
    ++periods;
  }
  std::string text;
  EXPECT_TRUE(l.sawEvent("loss_of_control", &text));
  std::printf("[loss of control] crashed after %d periods (%.3f s; ~loss_of_control/tilt_time %.3f s): %s\n", periods,
              periods * 2e-3, s.loss_of_control.tilt_time, text.c_str());
  ASSERT_EQ(l.c.mode(), ControllerMode::kCrashed);
  EXPECT_LE(periods * 2e-3, s.loss_of_control.tilt_time + 0.01);
  // Then the rotors are off from that very answer, and stay off.
  EXPECT_EQ(cmd.maxCoeff(), 0.0);
  l.c.odometry(t, flipped);
  EXPECT_EQ(l.c.answer(t, flipped).maxCoeff(), 0.0);
  // Upside down, takeoff is refused by name; upright, it re-arms.
  ControllerReply r = l.c.takeoff();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("loss_of_control/max_tilt"), std::string::npos) << r.message;
  t += kPeriod;
  l.c.odometry(t, l.state());
  r = l.c.takeoff();
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(l.c.mode(), ControllerMode::kArmed);
}

TEST(ControllerParticipant, TimeJumpResetsWithoutTransientAndStopsADescent) {
  Loop l;
  l.c.armAtStart();
  TrajectoryPoint r;
  r.p_W = Eigen::Vector3d(0, 0, 1);
  for (int k = 0; k < 500; ++k) l.step(&r);
  // A restarted simulator: time back to 0 while hovering.
  l.c.resetAfterTimeJump(l.t, 0);
  EXPECT_TRUE(l.sawEvent("time_jump"));
  l.t = 0;
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    l.step(&r);
    worst = std::max(worst, (l.x.p_W - r.p_W).norm());
  }
  std::printf("[time jump] while armed: worst |p - p_ref| over 1 s after the jump %.5f m (requirement: no "
              "transient, dt never spans the jump)\n", worst);
  EXPECT_EQ(l.c.mode(), ControllerMode::kArmed);
  EXPECT_LT(worst, 0.005);  // measured 0 m
  // During a descent, the descent's stamps belong to the old time line: it stops (disarmed).
  ASSERT_TRUE(l.c.land().success);
  for (int k = 0; k < 10; ++k) l.step();
  l.c.resetAfterTimeJump(l.t, 0);
  EXPECT_EQ(l.c.mode(), ControllerMode::kDisarmed);
  EXPECT_EQ(l.c.holdCommand().maxCoeff(), 0.0);
}

TEST(ControllerParticipant, BlindFailsafeHoldsReducedThrustThenMotorsOff) {
  // Odometry and IMU both stale (the watchdog's tick): ~blind_thrust_fraction of the learnt hover
  // thrust, level, for ~blind_duration, then off.
  const ControllerSettings s = readControllerSettings(configSource());
  Loop l(s);
  l.c.armAtStart();
  for (int k = 0; k < 1000; ++k) l.step();  // 2 s: the hover thrust is learnt (1 s low-pass)
  const int64_t last = l.t - kPeriod;
  Eigen::VectorXd omega;
  EXPECT_FALSE(l.c.tick(last + static_cast<int64_t>(0.05e9), &omega));  // not stale yet
  ASSERT_TRUE(l.c.tick(last + static_cast<int64_t>(0.12e9), &omega));
  EXPECT_EQ(l.c.mode(), ControllerMode::kBlindFailsafe);
  double fz = 0.0;  // rotor thrust along world z at level attitude
  for (int i = 0; i < l.plant.n(); ++i) {
    const Rotor& rotor = l.plant.rotors[i];
    fz += rotor.thrust(omega(i)) * rotor.axis_B.z();
  }
  const double mg = l.plant.mass * kGravity;
  std::printf("[blind] thrust %.4f N = %.4f of m g (~blind_thrust_fraction %.2f)\n", fz, fz / mg,
              s.blind_thrust_fraction);
  EXPECT_NEAR(fz / mg, s.blind_thrust_fraction, 0.01);
  ASSERT_TRUE(l.c.tick(last + static_cast<int64_t>((0.12 + s.blind_duration) * 1e9), &omega));
  EXPECT_EQ(l.c.mode(), ControllerMode::kDisarmed);
  EXPECT_EQ(omega.maxCoeff(), 0.0);
}

// One blind failsafe: the tilted hexarotor hovers 5 s with docs/conventions.md's sensor noise on
// what the controller reads and a disturbance torque the model misses; then odometry and IMU stop,
// the rotors hold the last command for the watchdog's latency (0.12 s), and the failsafe flies
// open loop for ~blind_duration. starved: the controller answers only after irregular gaps of 1-8
// periods, now and then 9-24 more (about 78 Hz instead of 500 Hz), from states up to 2 periods
// old: a controller starved of CPU. twist_B: a torque (N m, body) on the vehicle during the last
// 0.1 s before the states stop (a hand's twist), so that it enters the failsafe turning.
struct BlindFlight {
  double trim_error_xy = 0.0;  // N m: |learnt trim + true disturbance|, roll and pitch
  double entry_rate = 0.0;     // rad/s: |omega_B| when the failsafe starts
  double prediction_error = 0.0;  // rad/s: |predicted - true| entry rate
  double tilt = 0.0;           // rad: largest tilt while airborne (z > 5 cm)
};

BlindFlight flyBlind(const ControllerSettings& s, unsigned seed, bool starved,
                     const Eigen::Vector3d& twist_B = Eigen::Vector3d::Zero()) {
  Loop l(s);
  l.noisy = true;
  l.noise_rng.seed(seed);
  const Eigen::Vector3d disturbance_B(0.01, -0.006, 0.002);  // N m
  l.disturbance.torque_B = disturbance_B;
  l.c.armAtStart();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> gap(1, 8);
  int next = 0;
  for (int k = 0; k < 2500; ++k) {
    const bool act = !starved || k >= next;
    if (act && starved) {
      next = k + gap(rng) + (gap(rng) == 8 ? 8 + 2 * gap(rng) : 0);
      l.lag = gap(rng) / 3;
    }
    l.disturbance.torque_B = disturbance_B + (k >= 2450 ? twist_B : Eigen::Vector3d::Zero());
    l.step(nullptr, act);
  }
  l.disturbance.torque_B = disturbance_B;
  BlindFlight f;
  f.trim_error_xy = (l.c.trimTorque_B() + disturbance_B).head<2>().norm();
  const int64_t last = l.t - kPeriod;  // the newest state the controller got
  for (int k = 0; k < 60; ++k)  // the watchdog's latency: the rotors hold the last command
    for (int i = 0; i < 2; ++i) l.x = rk4Step(l.dynamics, l.x, l.applied, l.disturbance, 1e-3);
  Eigen::VectorXd omega;
  const int64_t start = last + static_cast<int64_t>(0.122e9);
  EXPECT_TRUE(l.c.tick(start, &omega));
  EXPECT_EQ(l.c.mode(), ControllerMode::kBlindFailsafe);
  f.entry_rate = l.x.omega_B.norm();
  f.prediction_error = (l.c.blindEntryRate_B() - l.x.omega_B).norm();
  for (int k = 0; k < 1100 && l.x.p_W.z() > 0.05; ++k) {  // the watchdog ticks every period here
    if (l.c.tick(start + k * kPeriod, &omega)) l.applied = omega;
    for (int i = 0; i < 2; ++i) l.x = rk4Step(l.dynamics, l.x, l.applied, l.disturbance, 1e-3);
    f.tilt = std::max(f.tilt, std::acos(std::min(1.0, l.x.R_W_B()(2, 2))));
  }
  return f;
}

TEST(ControllerParticipant, BlindFailsafeAfterAStarvedControllerStaysNearLevel) {
  // Requirement (test/ros/control/watchdog_blind*.test): airborne tilt < 0.3 rad in the open-loop
  // failsafe. Seen on a loaded machine before: 0.317 and 0.335 rad in 2 of 5 suite runs, with the
  // controller acting on 392 and 696 states in 10 s instead of about 2600. This test flew 40
  // starved flights: with the trim weighted by the gap before each answer and no rate cancel,
  // mean tilt 0.113 rad, largest 0.325 rad, trim error 0.0028 N m; now (hold-weighted trim, entry
  // rate cancelled): mean 0.064 rad, largest 0.163 rad, trim error 0.0016 N m.
  const ControllerSettings s = readControllerSettings(configSource());
  ControllerSettings no_cancel = s;
  no_cancel.blind_rate_cancel_time = 0.0;
  for (bool starved : {false, true}) {
    double tilt_max = 0.0, tilt_sum = 0.0, tilt_sum_no_cancel = 0.0, trim_sum = 0.0;
    const int n = 40;
    for (unsigned seed = 1; seed <= n; ++seed) {
      const BlindFlight f = flyBlind(s, seed, starved);
      tilt_max = std::max(tilt_max, f.tilt);
      tilt_sum += f.tilt;
      trim_sum += f.trim_error_xy;
      tilt_sum_no_cancel += flyBlind(no_cancel, seed, starved).tilt;
    }
    std::printf("[blind] %s, %d flights: tilt mean %.4f rad, largest %.4f rad (requirement < 0.3 rad); without "
                "the rate cancel mean %.4f rad; trim error (roll, pitch) mean %.5f N m\n",
                starved ? "starved controller (~78 Hz, irregular)" : "regular 500 Hz controller", n, tilt_sum / n,
                tilt_max, tilt_sum_no_cancel / n, trim_sum / n);
    // Measured: regular 0.022 / 0.051 rad, trim 0.0004 N m, 0.042 without the cancel; starved
    // 0.064 / 0.163 rad, trim 0.0016 N m, 0.091 without the cancel. Margins about 25 %.
    EXPECT_LT(tilt_max, starved ? 0.2 : 0.065);
    EXPECT_LT(tilt_sum / n, starved ? 0.08 : 0.028);
    EXPECT_LT(trim_sum / n, starved ? 0.002 : 0.0005);
    EXPECT_LT(tilt_sum, 0.8 * tilt_sum_no_cancel);  // the cancel removes at least a fifth (measured 29-47 %)
  }
}

TEST(ControllerParticipant, BlindFailsafeCancelsTheRateOfATwist) {
  // A hand twists the hovering vehicle (0.1 N m in roll for the last 0.1 s) just as odometry and
  // IMU stop: it enters the failsafe turning, and open loop that rate alone would tilt it by
  // omega t. The controller predicts the entry rate from the newest measured rate and the torque
  // the rotors held since, and cancels it over ~blind_rate_cancel_time.
  const ControllerSettings s = readControllerSettings(configSource());
  ControllerSettings no_cancel = s;
  no_cancel.blind_rate_cancel_time = 0.0;
  const Eigen::Vector3d twist_B(0.1, 0.0, 0.0);
  const BlindFlight with = flyBlind(s, 3, false, twist_B), without = flyBlind(no_cancel, 3, false, twist_B);
  std::printf("[blind] twist: entry rate %.4f rad/s, predicted within %.4f rad/s; largest tilt %.4f rad with the "
              "rate cancel (requirement < 0.3 rad), %.4f rad without; trim error %.4f N m\n",
              with.entry_rate, with.prediction_error, with.tilt, without.tilt, with.trim_error_xy);
  // Measured: entry rate 0.081 rad/s predicted within 0.014 rad/s; tilt 0.249 rad with the cancel,
  // 0.364 rad without. What is left is the twist itself in the learnt trim (0.0065 N m: the 1 s
  // average holds 0.1 s of the law's answer to it), a known limit: a twist of 0.3 N m gives
  // 0.57 rad (0.78 without the cancel). A longer average would forget a twist sooner but learn a
  // changed trim later (with 5 s: 0.24 rad after that twist, 0.14 rad mean after 5 s of hover).
  EXPECT_GT(with.entry_rate, 0.06);
  EXPECT_LT(with.prediction_error, 0.02);
  EXPECT_LT(with.tilt, 0.28);
  EXPECT_LT(with.tilt, 0.8 * without.tilt);
}

}  // namespace
}  // namespace lockstep
}  // namespace aerial_phri
