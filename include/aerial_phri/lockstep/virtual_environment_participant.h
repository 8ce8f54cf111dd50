#pragma once
/**
 * @file virtual_environment_participant.h
 * @brief The virtual environment server's lockstep logic without ROS: the vehicle's handle pose
 *        (from the state) -> the wrench the vehicle shall exert ON THE HAND (haptic/wrench_desired,
 *        world frame, at the handle point) through the core VirtualEnvironment
 *        (interaction/virtual_environment.h). Hosted by the `virtual_environment` node and the
 *        batch runner alike.
 *
 * Why the state and not hand/pose: the hand holds the handle, so the handle pose is the hand's
 * pose (the grip deflects by millimetres), it is what a real vehicle measures and it makes the
 * server a plain lockstep participant: it answers each state t_k from that state alone (handle
 * position p + R P, velocity R (v_B + omega_B x P), angular velocity R omega_B, world), so the
 * controller uses the answer to t_{k-1} for t_k (one period of delay).
 *
 * Rules: a repeated t_k is answered again with the same wrench; an older state is not answered
 * (the controller handles time jumps); dt = t_k - t_{k-1} (lockstep::durationSec, the nodes'
 * dt), 0 at the first state; a state the host cannot read, or the core rejects, is answered with
 * a zero wrench (the lockstep does not stall) and a throttled warning naming the field; the first
 * state of a wall contact is said once (info); a saturated wrench is warned (throttled).
 */
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "aerial_phri/interaction/virtual_environment.h"
#include "aerial_phri/lockstep/participant_events.h"
#include "aerial_phri/lockstep/virtual_environment_settings.h"

namespace aerial_phri {
namespace lockstep {

/// The state the server reads (odometry: pose in world, twist in body).
struct HandleState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();        ///< m, CoM position, world
  Eigen::Matrix3d R_W_B = Eigen::Matrix3d::Identity();  ///< body -> world
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();        ///< m/s, CoM velocity, body
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();    ///< rad/s, body rate, body
};

struct VirtualEnvironmentAnswer {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();   ///< N, on the hand, world
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();  ///< N m, on the hand, world
  bool repeated = false;                               ///< a republished state answered again
};

class VirtualEnvironmentParticipant {
 public:
  /// Throws std::invalid_argument with VirtualEnvironmentParams::validate()'s message.
  explicit VirtualEnvironmentParticipant(const VirtualEnvironmentSettings& settings);

  /// The answer to state stamp_ns: true and *out filled, false for an old state (not answered).
  bool answer(int64_t stamp_ns, const HandleState& x, VirtualEnvironmentAnswer* out);
  /// A state the host could not read (`why` names the field): answered with a zero wrench (false:
  /// an old state, not answered; a repeated one gets the same answer again).
  bool answerUnreadable(int64_t stamp_ns, const std::string& why, VirtualEnvironmentAnswer* out);

  const VirtualEnvironment& environment() const { return *env_; }
  const VirtualEnvironmentSettings& settings() const { return settings_; }
  uint64_t rejected() const { return rejected_; }
  ParticipantEvents& events() { return events_; }

 private:
  /// Repeated / old / new: true if handled (*done = the return value of answer()).
  bool handledByStamp(int64_t stamp_ns, VirtualEnvironmentAnswer* out, bool* done);
  void reject(int64_t stamp_ns, const std::string& why, VirtualEnvironmentAnswer* out);
  void finish(int64_t stamp_ns, const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_W,
              VirtualEnvironmentAnswer* out);

  VirtualEnvironmentSettings settings_;
  std::unique_ptr<VirtualEnvironment> env_;
  bool have_answer_ = false;
  int64_t answered_stamp_ns_ = 0;
  VirtualEnvironmentAnswer answered_;
  bool contact_logged_ = false;
  uint64_t rejected_ = 0;
  ParticipantEvents events_;
};

}  // namespace lockstep
}  // namespace aerial_phri
