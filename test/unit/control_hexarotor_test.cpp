// Fully-actuated hexarotor, hover and reorient (Rajappa's thesis §5.7.1), closed loop: 500 Hz control,
// 1 kHz rk4Step with the motor model (0.03 s), one-period command delay, noise-free.
// Attitude steps are smoothed over 0.3 s with a minimum-jerk profile, as the trajectory node does.
#include <gtest/gtest.h>

#include <cmath>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/closed_loop_harness.h"
#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/control/feedback_linearization_controller.h"
#include "aerial_phri/model/urdf_loader.h"
#include "hover_loop.h"

using namespace aerial_phri;

namespace {

// Minimum-jerk rotation from R0 to R1 about the fixed axis log(R0^T R1), over T seconds from t0:
// R = R0 exp(s phi), Omega = s_dot phi, Omega_dot = s_ddot phi (in the desired body frame).
struct AttitudeStep {
  Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity(), R1 = Eigen::Matrix3d::Identity();
  double t0 = 0.0, T = 0.3;
  void apply(double t, ControlReference* r) const {
    const Eigen::Vector3d phi = logSO3(R0.transpose() * R1);
    const double tau = std::clamp((t - t0) / T, 0.0, 1.0);
    const bool moving = t > t0 && t < t0 + T;
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    const double sd = moving ? 30 * tau * tau * (1 - tau) * (1 - tau) / T : 0.0;
    const double sdd = moving ? 60 * tau * (1 - tau) * (1 - 2 * tau) / (T * T) : 0.0;
    r->R_W_B = R0 * expSO3(s * phi);
    r->omega_B = sd * phi;
    r->omega_dot_B = sdd * phi;
  }
};

struct StepResult {
  double t90 = -1.0;       // s from the command to 90 % of the change
  double max_pos_err = 0;  // m, during the whole run after the command
  double max_att_err = 0;  // rad, geodesic, in the hold from t0 + 2 s to t0 + 4 s
  int saturated_steps = 0;
};

// Hovers 2 s at (0, 0, 1), then steps the attitude from level to (roll, pitch, yaw) and measures
// the chosen Euler angle axis (0 roll, 1 pitch, 2 yaw) for 4 s.
StepResult runStep(const std::string& law, const GainMap& gains, double roll, double pitch,
                   double yaw, int axis) {
  test::HoverLoop loop("hexarotor_tilted", law, 1.0, gains);
  ClosedLoopHarness& h = loop.harness;
  ControlReference& r = loop.reference;
  AttitudeStep step;
  step.t0 = 2.0;
  step.R1 = rotationFromRollPitchYaw(roll, pitch, yaw);
  const double target = Eigen::Vector3d(roll, pitch, yaw)(axis);
  StepResult out;
  while (h.time() < 6.0) {
    step.apply(h.time(), &r);
    h.step(r);
    const double t = h.time();
    if (t < step.t0) continue;
    const double angle = rollPitchYaw(h.state().R_W_B())(axis);
    if (out.t90 < 0 && std::abs(angle) >= 0.9 * std::abs(target)) out.t90 = t - step.t0;
    out.max_pos_err = std::max(out.max_pos_err, (h.state().p_W - r.p_W).norm());
    if (t > step.t0 + 2.0) out.max_att_err = std::max(out.max_att_err, geodesicAngle(r.R_W_B, h.state().R_W_B()));
    out.saturated_steps += loop.allocator.saturated();
  }
  return out;
}

}  // namespace

// Shipped gains: roll 0.2 rad reaches 90 % within 1.0 s and yaw -0.52 rad within 1.2 s of the
// command, position stays within 1 cm, attitude settles below 0.01 rad (the figures,
// printed). Measured: t90 roll/pitch <= 0.55 s, yaw <= 0.99 s, position <= 3.0 mm, attitude after
// <= 3.0 mrad; asserted with a margin above that.
TEST(ControlHexarotor, HoverAndReorientShippedGains) {
  for (const std::string law : {"feedback_linearization", "super_twisting"}) {
    const StepResult roll = runStep(law, {}, 0.2, 0.0, 0.0, 0);
    const StepResult pitch = runStep(law, {}, 0.0, -0.2, 0.0, 1);
    const StepResult yaw = runStep(law, {}, 0.0, 0.0, -0.52, 2);
    std::printf("%s: roll 0.2 t90 %.3f s (pos err max %.4f m, att err after %.4f rad, sat %d); "
                "pitch -0.2 t90 %.3f s (pos err %.4f m); yaw -0.52 t90 %.3f s (pos err %.4f m, att err %.4f rad) "
                "[requirement: t90 < 1.0 / 1.0 / 1.2 s, position < 0.01 m, attitude < 0.01 rad]\n",
                law.c_str(), roll.t90, roll.max_pos_err, roll.max_att_err, roll.saturated_steps, pitch.t90,
                pitch.max_pos_err, yaw.t90, yaw.max_pos_err, yaw.max_att_err);
    EXPECT_GT(roll.t90, 0.0);
    EXPECT_LT(roll.t90, 0.65) << law;   // requirement 1.0 s
    EXPECT_GT(pitch.t90, 0.0);
    EXPECT_LT(pitch.t90, 0.65) << law;  // requirement 1.0 s
    EXPECT_GT(yaw.t90, 0.0);
    EXPECT_LT(yaw.t90, 1.1) << law;     // requirement 1.2 s
    EXPECT_LT(roll.max_pos_err, 0.005) << law;  // requirement 0.01 m
    EXPECT_LT(pitch.max_pos_err, 0.005) << law;
    EXPECT_LT(yaw.max_pos_err, 0.005) << law;
    EXPECT_LT(roll.max_att_err, 0.005) << law;  // requirement 0.01 rad
    EXPECT_LT(yaw.max_att_err, 0.005) << law;
  }
}

// Rajappa's thesis Table 5.2 gains as published still fly the manoeuvre, more slowly (reported).
TEST(ControlHexarotor, Table52GainsAreStableButSlower) {
  const FeedbackLinearizationGains t = FeedbackLinearizationGains::table52();
  GainMap g;
  g["position/kp"] = {t.position_kp.x(), t.position_kp.y(), t.position_kp.z()};
  g["position/kd"] = {t.position_kd.x(), t.position_kd.y(), t.position_kd.z()};
  g["position/ki"] = {t.position_ki.x(), t.position_ki.y(), t.position_ki.z()};
  g["attitude/kp"] = {t.attitude_kp.x(), t.attitude_kp.y(), t.attitude_kp.z()};
  g["attitude/kd"] = {t.attitude_kd.x(), t.attitude_kd.y(), t.attitude_kd.z()};
  g["attitude/ki"] = {t.attitude_ki.x(), t.attitude_ki.y(), t.attitude_ki.z()};
  const StepResult roll = runStep("feedback_linearization", g, 0.2, 0.0, 0.0, 0);
  const StepResult yaw = runStep("feedback_linearization", g, 0.0, 0.0, -0.52, 2);
  const StepResult shipped = runStep("feedback_linearization", {}, 0.2, 0.0, 0.0, 0);
  std::printf("Table 5.2 gains: roll t90 %.3f s, pos err %.4f m; yaw t90 %.3f s, pos err %.4f m "
              "(shipped: roll t90 %.3f s, pos err %.4f m)\n",
              roll.t90, roll.max_pos_err, yaw.t90, yaw.max_pos_err, shipped.t90, shipped.max_pos_err);
  EXPECT_GT(roll.t90, 0.0);
  EXPECT_LT(roll.t90, 0.85);  // measured 0.74 s
  EXPECT_GT(yaw.t90, 0.0);
  EXPECT_LT(yaw.t90, 1.7);    // measured 1.49 s: misses the 1.2 s yaw requirement (reported)
  EXPECT_LT(roll.max_pos_err, 0.008);  // measured 5.3 mm
  EXPECT_GT(roll.max_pos_err, shipped.max_pos_err);  // the shipped gains hold position tighter
}

// The full §5.7.1 sequence, compressed: roll 0.2, then pitch -0.2 with roll held, then yaw -0.52
// with both held, then back to level. Position stays within 2 cm and attitude converges (the
// issue's figures); measured <= 8.2 mm and <= 3.6 mrad, asserted with a margin.
TEST(ControlHexarotor, CombinedReorientation) {
  for (const std::string law : {"feedback_linearization", "super_twisting"}) {
    test::HoverLoop loop("hexarotor_tilted", law);
    ClosedLoopHarness& h = loop.harness;
    ControlReference& r = loop.reference;
    const double cmd[4][4] = {{1, 0.2, 0, 0}, {4, 0.2, -0.2, 0}, {7, 0.2, -0.2, -0.52}, {11, 0, 0, 0}};
    AttitudeStep step;
    step.t0 = -1.0;
    int next = 0;
    double max_pos = 0, max_att_hold = 0;
    while (h.time() < 14.0) {
      if (next < 4 && h.time() >= cmd[next][0] - 1e-9) {
        step.R0 = step.R1;
        step.R1 = rotationFromRollPitchYaw(cmd[next][1], cmd[next][2], cmd[next][3]);
        step.t0 = h.time();
        ++next;
      }
      step.apply(h.time(), &r);
      h.step(r);
      max_pos = std::max(max_pos, (h.state().p_W - r.p_W).norm());
      if (h.time() > step.t0 + 1.5) max_att_hold = std::max(max_att_hold, geodesicAngle(r.R_W_B, h.state().R_W_B()));
    }
    std::printf("%s combined reorientation: max position error %.4f m (req. < 0.02 m), max attitude error in holds %.4f rad (req. < 0.02 rad)\n",
                law.c_str(), max_pos, max_att_hold);
    EXPECT_LT(max_pos, 0.012) << law;
    EXPECT_LT(max_att_hold, 0.006) << law;
  }
}
