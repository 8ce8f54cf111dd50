#pragma once
/**
 * @file controller_haptic.h
 * @brief The controller's haptic mode (docs/haptics.md), composed by ControllerParticipant. The
 *        vehicle is held by a hand at its handle; a virtual environment asks, on
 *        haptic/wrench_desired, for the wrench the vehicle shall exert ON THE HAND at the handle.
 *
 * From ~haptic_start on, while armed, for state t_k:
 *  - the pose is held loosely: the reference becomes the measured position at rest (and, fully
 *    actuated, the measured attitude; a quadrotor keeps its measured heading), so the law only
 *    damps and the hand (with the environment's springs) positions the vehicle, as in the
 *    pseudostatics of "Flying robots used as haptic interfaces" (seed 001), the hand constraining it;
 *  - the haptic/wrench_desired stamped t_{k-1} is rendered through HapticRenderer (seed 001's
 *    pseudostatics with docs/conventions.md's corrected signs): the rotors add F and
 *    tau = M + P x F, fed to the law as a compensation wrench;
 *  - the hand may let go: the accelerometer then no longer feels the hand's reaction to the
 *    rendered force (< release share for the dwell, HandHoldDetector); the vehicle renders nothing
 *    and hovers, level, where it was let go, until a hand pushes against it as the environment
 *    would (>= hold share for the dwell).
 * A stale (> ~haptic_timeout), non-finite or absurd wrench renders zero with a named event.
 */
#include <cstdint>
#include <deque>
#include <functional>
#include <utility>

#include <Eigen/Core>

#include "aerial_phri/control/control_types.h"
#include "aerial_phri/control/wrench_controller.h"
#include "aerial_phri/interaction/hand_hold_detector.h"
#include "aerial_phri/interaction/haptic_renderer.h"
#include "aerial_phri/lockstep/controller_settings.h"
#include "aerial_phri/lockstep/participant_events.h"
#include "aerial_phri/lockstep/stamped_buffer.h"
#include "aerial_phri/model/vehicle_params.h"
#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {
namespace lockstep {

/// haptic/wrench_desired: the wrench on the hand at the handle point.
struct HapticWrench {
  bool world = true;  ///< frame: world (true) or body
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< N
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< N m
};

class ControllerHaptic {
 public:
  /// model: the controller's; fully_actuated: !law.isUnderactuated(). Throws std::invalid_argument
  /// with the renderer's message.
  ControllerHaptic(const ControllerHapticSettings& settings, const VehicleParams& model, bool fully_actuated,
                   int64_t jump_tolerance_ns);

  /// Inserts by the StampedBuffer rules; kDroppedOutOfOrder as there.
  StampedBuffer<HapticWrench>::Insertion wrench(int64_t stamp_ns, const HapticWrench& w,
                                                const std::function<bool(int64_t)>& clock_went_back);
  void imu(int64_t stamp_ns, const Eigen::Vector3d& specific_force_B);
  /// State t_k: in haptic mode from ~haptic_start while `armed`, loosens *point and sets the law's
  /// compensation to render the wrench stamped before t_k (zero if stale or bad).
  void apply(int64_t stamp_ns, bool armed, const ControlState& x, WrenchController* law, TrajectoryPoint* point,
             ParticipantEvents* events);
  /// A time jump: the wrench buffer restarts.
  void reset() { wrenches_.reset(); }

  const HapticRenderer& renderer() const { return renderer_; }
  bool engaged() const { return engaged_; }
  bool held() const { return hold_.held(); }

 private:
  ControllerHapticSettings settings_;
  double mass_ = 0.0, motor_tau_ = 0.0;  // kg, s (the slowest motor)
  HapticRenderer renderer_;
  HandHoldDetector hold_;
  StampedBuffer<HapticWrench> wrenches_;
  std::deque<std::pair<int64_t, Eigen::Vector3d>> imu_;  // specific force, m/s^2, body; newest last
  bool engaged_ = false, stale_ = false;
  bool have_hand_force_ = false;
  int64_t imu_stamp_ = 0;  // the IMU sample the hand force estimate last used
  Eigen::Vector3d hand_force_B_ = Eigen::Vector3d::Zero();     // N, on the vehicle, low-passed
  Eigen::Vector3d last_rendered_B_ = Eigen::Vector3d::Zero();  // N, asked of the rotors last step
  Eigen::Vector3d rotor_force_lag_B_ = Eigen::Vector3d::Zero();  // N: the law's force through the motor lag
  Eigen::Vector3d hold_p_W_ = Eigen::Vector3d::Zero();  // released: hover here, level
  double hold_yaw_ = 0.0;
};

}  // namespace lockstep
}  // namespace aerial_phri
