#pragma once
/**
 * @file admittance_participant.h
 * @brief The admittance as a lockstep participant, without ROS: every rule of the admittance
 *        node's answer (src/nodes/admittance/) lives here once, and the node and the batch runner
 *        both run it.
 *
 * The answer to state t_k (odometry pose p_W, R_W_B) is the nominal reference stamped t_{k-1}
 * shaped by the estimate stamped t_{k-1} (never a newer one), the displacement advanced by
 * dt = t_k - t_{k-1} with that wrench held (include/aerial_phri/interaction/admittance.h). Rules:
 *  - inputs are kept kAdmittanceInputDepth periods deep (StampedBuffer: out of order dropped, the
 *    same stamp replaced); a nominal reference beyond kNominalMaxPosition / kNominalMaxSpeed is
 *    refused (the last good one is kept); an estimate that is not finite or not in the body frame
 *    (<ns>/base_link) counts as zero, one beyond admittance/max_force or max_torque too (checked
 *    where it is used: the limits are live);
 *  - lockstep: inputsMissing() says whether the host should wait (the nominal of t_{k-1}, and the
 *    estimate of t_{k-1} while the observer is in step, i.e. answered the previous state); when
 *    the host answers without them, the newest nominal before is kept and the newest estimate is
 *    used while at most `estimate_timeout` old, else it is zero (the nominal reference is flown)
 *    and the estimate is no longer waited for until the observer is in step again;
 *  - not lockstep (settings.lockstep false, paced to the wall clock): never wait, use the newest
 *    inputs stamped before t_k;
 *  - the first state is answered with its own pose (no input is stamped before it);
 *  - engagement (admittance_engagement.h): shapes only while the controller is armed (the newest
 *    controller mode stamped before t_k), airborne and tared (wrench/bias stamped at or before
 *    t_{k-1}, if wait_for_tare); otherwise the displacement decays or is reset;
 *  - a wrench the admittance rejects is zero; a nominal it rejects keeps the last answer.
 * Live changes (LiveTuning: M, D, K, deadbands, limits, compliant) apply when the answer to the
 * first state stamped >= apply_at is computed. What it has to say goes to events() (keys:
 * "nominal", "estimate", "mode", "tare", "engage", "no_controller_state", "estimate_absurd",
 * "rejected", "roll_pitch_ignored", "odometry", "tuning").
 *
 * Stamps are int64 ns; dt is lockstep::durationSec (the nodes' ros::Duration arithmetic).
 */
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "aerial_phri/common/live_tuning.h"
#include "aerial_phri/estimation/wrench_estimator.h"
#include "aerial_phri/interaction/admittance.h"
#include "aerial_phri/interaction/admittance_engagement.h"
#include "aerial_phri/lockstep/admittance_settings.h"
#include "aerial_phri/lockstep/participant_events.h"
#include "aerial_phri/lockstep/stamped_buffer.h"
#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {
namespace lockstep {

/// What live tuning (dynamic_reconfigure, the ~compliant service) changes on the admittance.
struct AdmittanceLiveSettings {
  AdmittanceParams params;
  bool compliant = true;
  std::string validate() const { return params.validate(); }
};

class AdmittanceParticipant {
 public:
  /// settings.params.shape_roll_pitch: the host sets it from the vehicle (fully actuated iff
  /// rank [F; H] = 6). Throws std::runtime_error with validate()'s message.
  explicit AdmittanceParticipant(const AdmittanceSettings& settings);

  // --- inputs ----------------------------------------------------------------------------------------
  /// reference/nominal as read (everything in world).
  void nominal(int64_t stamp_ns, const TrajectoryPoint& point);
  /// A reference/nominal the host could not read (`why` names the field): the last good one is kept.
  void nominalRejected(const std::string& why);
  /// wrench/estimate: on the vehicle, CoM, body frame (N; N m); frame_id as the message says
  /// ("" or "<ns>/base_link"; another frame counts as zero).
  void estimate(int64_t stamp_ns, const BodyWrench& w, const std::string& frame_id = "");
  /// wrench/bias: the observer tared (the first one counts).
  void bias(int64_t stamp_ns);
  /// controller/state: the controller's mode from stamp_ns on (used from the next state).
  void controllerMode(int64_t stamp_ns, ControllerMode mode);
  /// controller/state with a mode name this build does not know: taken as not flying `reference`.
  void controllerModeUnknown(int64_t stamp_ns, const std::string& name);

  // --- lockstep ------------------------------------------------------------------------------------
  /// Lockstep: the answer to the next state would lack the nominal stamped t_{k-1}, or the
  /// estimate stamped t_{k-1} while the observer is in step (the host waits, within limits).
  /// False before the first answer and when not lockstep.
  bool inputsMissing() const;
  /// The reference answering state stamp_ns (odometry pose: a non-finite p_W keeps the last
  /// position, a non-finite R_W_B the last attitude).
  const TrajectoryPoint& answer(int64_t stamp_ns, const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_W_B);
  bool hasAnswer() const { return have_answer_; }
  int64_t answeredStamp() const { return answered_stamp_; }

  /// Live tuning (the host's dynamic_reconfigure server and ~compliant service request changes,
  /// guarded by the host's mutex; answer() applies them at the period boundary).
  LiveTuning<AdmittanceLiveSettings>& liveTuning() { return *tuning_; }
  /// The commanded mode in use (~compliant, live).
  bool compliant() const { return compliant_; }

  ParticipantEvents& events() { return events_; }
  const Admittance& admittance() const { return *admittance_; }
  const AdmittanceEngagement& engagement() const { return *engagement_; }
  const AdmittanceSettings& settings() const { return settings_; }

 private:
  struct Estimate {
    bool valid = false;  // false: rejected (NaN, frame): counts as zero
    BodyWrench w;
  };
  void applyTuning(int64_t stamp);
  void engage(int64_t stamp, int64_t prev, double z_W);
  const TrajectoryPoint& done(int64_t stamp, const TrajectoryPoint& out, const Eigen::Matrix3d& R_W_B);

  AdmittanceSettings settings_;
  std::unique_ptr<Admittance> admittance_;
  std::unique_ptr<AdmittanceEngagement> engagement_;
  std::unique_ptr<LiveTuning<AdmittanceLiveSettings>> tuning_;
  ParticipantEvents events_;
  bool compliant_ = true;
  StampedBuffer<TrajectoryPoint> nominals_;
  StampedBuffer<Estimate> estimates_;
  StampedBuffer<ControllerMode> modes_;
  bool estimate_in_step_ = false;  // the estimate for the previous answered state came
  bool have_bias_ = false;
  int64_t bias_stamp_ = 0;
  bool have_answer_ = false;
  int64_t first_stamp_ = 0, answered_stamp_ = 0;
  TrajectoryPoint answered_;
  Eigen::Matrix3d R_prev_W_B_ = Eigen::Matrix3d::Identity();  // attitude at answered_stamp_
  Eigen::Vector3d last_p_W_ = Eigen::Vector3d::Zero();
  bool roll_pitch_warned_ = false;
};

}  // namespace lockstep
}  // namespace aerial_phri
