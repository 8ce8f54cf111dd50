#pragma once
/**
 * @file controller_participant.h
 * @brief The multirotor controller as a lockstep participant without ROS: every rule of its
 *        behaviour, once, for every host (the multirotor_controller node, the batch runner, Python).
 *
 * Inputs arrive as (stamp_ns, value) calls; answer(stamp_ns, state) returns the rotor speed
 * command (rad/s) answering that state, computed from it and the inputs stamped strictly before
 * it (the sources' answers to t_{k-1}: docs/conventions.md, "Lockstep"). What the host must log
 * (warnings naming the field and the number, mode changes) is in events(); mode changes also in
 * takeModeChanges() (the node publishes them on controller/status and controller/state). The
 * host keeps what is transport: which inputs it waits for, the ROS clock's verdict on a stamp
 * (future, old, a time jump: then it calls resetAfterTimeJump()), message frames.
 *
 * Modes (ControllerMode): disarmed -> takeoff() -> armed -> land() -> landing -> touchdown ->
 * disarmed; failsafe (odometry stale, IMU fresh: attitude and rate from the IMU, position and
 * velocity dead-reckoned from the accelerometer, descent at ~descent_speed, motors off at
 * touchdown); blind_failsafe (odometry and IMU stale, tick(): the body rate predicted at its start
 * cancelled over ~blind_rate_cancel_time, the trim torque learnt in flight and
 * ~blind_thrust_fraction of the hover thrust for ~blind_duration, then motors off; odometry back:
 * failsafe descent); crashed (LossOfControlMonitor tripped: rotors off from that very answer, only
 * takeoff() re-arms); geofence (Geofence breached: hold at the fence, level, then landing after
 * ~geofence/dwell).
 *
 * Reference: the newest accepted (ReferenceLimits) `reference` stamped before t_k; older than
 * ~reference_timeout: the fresh `reference/nominal` if ~nominal_fallback, else hold its position,
 * level, its yaw; none yet: hold where the vehicle is. Disturbance feedback (~disturbance_feedback):
 * the newest wrench/estimate stamped before t_k (absurd or non-finite: zero; stale: zero), shaped
 * by DisturbanceFeedback, cancelled by the law while armed or landing. Haptic mode: ControllerHaptic.
 * While armed and unsaturated, the hover thrust and trim torque are learnt (HoverTrim: 1 s low-pass
 * of what the rotors held, weighted by how long) for the blind failsafe. Every dt is
 * lockstep::durationSec of a stamp difference (the nodes' arithmetic).
 */
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerial_phri/control/allocator.h"
#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/control/disturbance_feedback.h"
#include "aerial_phri/control/geofence.h"
#include "aerial_phri/control/hover_trim.h"
#include "aerial_phri/control/loss_of_control_monitor.h"
#include "aerial_phri/control/reference_limits.h"
#include "aerial_phri/control/wrench_controller.h"
#include "aerial_phri/interaction/admittance_engagement.h"
#include "aerial_phri/lockstep/controller_haptic.h"
#include "aerial_phri/lockstep/controller_settings.h"
#include "aerial_phri/lockstep/participant_events.h"
#include "aerial_phri/lockstep/stamped_buffer.h"
#include "aerial_phri/model/vehicle_params.h"
#include "aerial_phri/trajectory/trajectory_point.h"

namespace aerial_phri {
namespace lockstep {

/// One IMU sample (sensor_msgs/Imu as the controller uses it).
struct ControllerImu {
  Eigen::Matrix3d R_W_B = Eigen::Matrix3d::Identity();        ///< orientation, body -> world
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();          ///< body rate, rad/s, body
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();  ///< accelerometer, m/s^2, body
};

/// The attitude-level form of a command (aerial_phri/AttitudeThrust), for a board with its own rate loop.
struct AttitudeThrustCommand {
  Eigen::Matrix3d R_W_B = Eigen::Matrix3d::Identity();  ///< commanded attitude, body -> world
  Eigen::Vector3d body_rate_B = Eigen::Vector3d::Zero();  ///< rad/s, body
  Eigen::Vector3d thrust_B = Eigen::Vector3d::Zero();     ///< N, body
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();     ///< N m, body
};

/// A mode change, as controller/state carries it: stamped with the last state the controller
/// stepped on (a participant answering t_k uses the newest status stamped before t_k).
struct ControllerModeChange {
  ControllerMode mode = ControllerMode::kDisarmed;
  bool armed = false;
  std::string why;
  int64_t stamp_ns = 0;  ///< 0 before any state
};

/// What takeoff() / land() answer (std_srvs/Trigger).
struct ControllerReply {
  bool success = false;
  std::string message;
};

class ControllerParticipant {
 public:
  /// How an input was taken.
  enum class Input { kAccepted, kRejected, kDroppedOutOfOrder };

  /// urdf_model: the vehicle description (scaled by settings.model_*_scale into the controller's
  /// model); gains: `<law>/...` (the law's defaults for keys absent). Throws std::runtime_error
  /// naming the setting for an invalid law, gains or settings.
  ControllerParticipant(const VehicleParams& urdf_model, const GainMap& gains, const ControllerSettings& settings);
  ~ControllerParticipant();

  // --- host hooks -----------------------------------------------------------------------------
  /// Asked when an input is older than the newest by more than ~time_jump_tolerance: did the
  /// clock go back from newest_ns (a restarted source)? Unset: never (the input is dropped).
  void setClockWentBack(std::function<bool(int64_t newest_ns)> f) { clock_went_back_ = std::move(f); }
  /// Called at the start of every step with its stamp (the node's live tuning applies its due
  /// changes to law() and limits() there, at a period boundary).
  void setStepHook(std::function<void(int64_t stamp_ns)> f) { step_hook_ = std::move(f); }

  // --- lifecycle (services) ------------------------------------------------------------------
  /// Arms (success) unless landing, in a failsafe or at the fence, without fresh odometry, or
  /// tilted beyond ~loss_of_control/max_tilt (the refusal says which). After a crash it re-arms.
  ControllerReply takeoff();
  /// Descends from the last state at ~descent_speed (armed or at the fence).
  ControllerReply land();
  /// Armed before the first state (a run that starts hovering: the batch runner; a node cannot).
  void armAtStart();

  // --- inputs ---------------------------------------------------------------------------------
  /// `reference` as read from the message: kRejected (ReferenceLimits, named event; the last
  /// accepted one is held, yet the source did answer its stamp), kDroppedOutOfOrder, kAccepted.
  Input reference(int64_t stamp_ns, const TrajectoryPoint& point);
  /// `reference/nominal` for ~nominal_fallback (validated as the reference).
  Input nominal(int64_t stamp_ns, const TrajectoryPoint& point);
  /// `wrench/estimate` (body, on the vehicle): non-finite or above ~estimate_max_* counts as zero
  /// (named event) and still answers its stamp; kDroppedOutOfOrder if older than the newest.
  Input estimate(int64_t stamp_ns, const BodyWrench& w);
  /// `haptic/wrench_desired` (on the hand; world or body frame), see ControllerHaptic.
  Input hapticWrench(int64_t stamp_ns, const HapticWrench& w);
  /// The haptic mode's accelerometer samples (every IMU message, unchecked by the state rules).
  void hapticImu(int64_t stamp_ns, const Eigen::Vector3d& specific_force_B);

  // --- states ---------------------------------------------------------------------------------
  /// Records odometry stamped stamp_ns (after the host's stamp checks), before it is answered.
  void odometry(int64_t stamp_ns, const ControlState& x);
  /// The command answering the odometry state stamp_ns (rad/s per rotor index).
  const Eigen::VectorXd& answer(int64_t stamp_ns, const ControlState& x);
  /// Records an IMU sample (dead reckoning in the failsafe).
  void imu(int64_t stamp_ns, const ControllerImu& s);
  /// The IMU's part of answering state stamp_ns (after imu()): true and *omega if the IMU answers
  /// it (blind failsafe: its command; odometry stale: the failsafe step on the IMU, or zeros).
  bool answerImu(int64_t stamp_ns, const ControllerImu& s, Eigen::VectorXd* omega);
  /// The watchdog at time now_ns (the host's clock: sim time or wall): the blind failsafe. True
  /// and *omega if a command is due that answers no state (the node publishes it, the lockstep
  /// barrier never sees it).
  bool tick(int64_t now_ns, Eigen::VectorXd* omega);
  /// The command to hold when a state has no odometry (republished t_k): last safe, blind, zero.
  Eigen::VectorXd holdCommand() const;
  /// A time jump back (restarted simulator or bag) the host detected: law, stamps, buffers reset;
  /// a descent or blind failsafe (stamps of the old time line) is stopped (disarmed).
  void resetAfterTimeJump(int64_t from_ns, int64_t to_ns);

  // --- outputs --------------------------------------------------------------------------------
  /// The attitude-level form of `omega` as last computed (zeros if disarmed or omega is zero).
  AttitudeThrustCommand attitudeThrust(const Eigen::VectorXd& omega) const;
  ParticipantEvents& events() { return events_; }
  std::vector<ControllerModeChange> takeModeChanges() {
    std::vector<ControllerModeChange> out;
    out.swap(mode_changes_);
    return out;
  }
  ControllerMode mode() const { return mode_; }
  /// True while the rotors are commanded (not disarmed, not crashed).
  bool armedMode() const { return mode_ != ControllerMode::kDisarmed && mode_ != ControllerMode::kCrashed; }
  bool allocationSaturated() const { return saturated_; }
  bool geofenceBreached() const { return geofence_->breached(); }
  bool haveOdometry() const { return have_odometry_; }
  int64_t odometryStamp() const { return odometry_stamp_; }
  bool odometryStale(int64_t stamp_ns) const;
  const ControllerSettings& settings() const { return settings_; }
  const VehicleParams& model() const { return model_; }
  const WrenchController& law() const { return *law_; }
  WrenchController* mutableLaw() { return law_.get(); }
  ReferenceLimits* mutableLimits() { return limits_.get(); }
  const ReferenceLimits& limits() const { return *limits_; }
  const ControllerHaptic* haptic() const { return haptic_.get(); }
  /// Absurd-estimate bounds in use (N, N m): the settings', or twice the rotors' maximum.
  double estimateMaxForce() const { return estimate_max_force_; }
  double estimateMaxTorque() const { return estimate_max_torque_; }
  /// Hover thrust learnt while armed (N, body z; the blind failsafe holds a fraction of it).
  double hoverThrust() const { return trim_.thrust(); }
  /// Trim torque learnt while armed (N m, body; the blind failsafe holds it open loop).
  const Eigen::Vector3d& trimTorque_B() const { return trim_.torque_B(); }
  /// Body rate predicted at the blind failsafe's start (rad/s, body), the one it cancels.
  const Eigen::Vector3d& blindEntryRate_B() const { return blind_entry_rate_B_; }

 private:
  void step(int64_t stamp, const ControlState& x);
  TrajectoryPoint referenceFor(int64_t stamp, const ControlState& x);
  void applyDisturbanceFeedback(int64_t stamp, const ControlState& x, double dt);
  TrajectoryPoint descentReference(int64_t stamp) const;
  TrajectoryPoint geofenceReference() const;
  void enterDescent(ControllerMode mode, int64_t stamp, const ControlState& x, const std::string& why);
  void enterBlind(int64_t now);
  void setMode(ControllerMode mode, const std::string& why, bool force = false);
  bool checkSafety(int64_t stamp, const ControlState& x, const TrajectoryPoint& point, double dt);
  Input insert(StampedBuffer<TrajectoryPoint>* buffer, int64_t stamp, const TrajectoryPoint& point);

  ControllerSettings settings_;
  VehicleParams model_;  // the controller's (scaled) model
  std::unique_ptr<WrenchController> law_;
  std::unique_ptr<Allocator> allocator_;
  std::unique_ptr<ReferenceLimits> limits_;
  std::unique_ptr<LossOfControlMonitor> monitor_;
  std::unique_ptr<Geofence> geofence_;
  std::unique_ptr<ControllerHaptic> haptic_;
  DisturbanceFeedback feedback_;
  std::function<bool(int64_t)> clock_went_back_;
  std::function<void(int64_t)> step_hook_;
  ParticipantEvents events_;
  std::vector<ControllerModeChange> mode_changes_;
  double estimate_max_force_ = 0.0, estimate_max_torque_ = 0.0;

  ControllerMode mode_ = ControllerMode::kDisarmed;
  StampedBuffer<TrajectoryPoint> references_, nominals_;
  StampedBuffer<BodyWrench> estimates_;
  bool have_estimate_ = false;  // any estimate ever (the stale warning names only a lost stream)
  bool flying_nominal_ = false, reference_stale_ = false, estimate_stale_ = false;
  bool have_step_ = false;
  int64_t step_stamp_ = 0;  // last stamp the law was updated with (dt = t_k - this)
  bool have_state_ = false;
  int64_t state_stamp_ = 0;  // newest odometry or IMU stamp (status stamps before any step)
  bool have_odometry_ = false;
  int64_t odometry_stamp_ = 0;
  ControlState odometry_state_;
  bool have_imu_ = false;
  int64_t imu_stamp_ = 0;
  Eigen::VectorXd last_safe_command_, answer_;
  bool saturated_ = false;
  uint64_t time_jumps_ = 0;
  double geofence_yaw_ = 0.0;  // rad: heading held at the fence
  // Dead reckoning from the IMU in the failsafe: m and m/s, world.
  Eigen::Vector3d p_est_W_ = Eigen::Vector3d::Zero(), v_est_W_ = Eigen::Vector3d::Zero();
  // Descent (land, failsafe): where and when it started.
  int64_t descent_start_ = 0;
  Eigen::Vector3d descent_origin_W_ = Eigen::Vector3d::Zero();
  double descent_yaw_ = 0.0;
  // Blind failsafe: when it started, what it commands (first the rate cancel, then the trim).
  int64_t blind_start_ = 0;
  Eigen::VectorXd blind_command_, blind_trim_command_;
  bool blind_cancelling_ = false;
  Eigen::Vector3d blind_entry_rate_B_ = Eigen::Vector3d::Zero();
  double blind_thrust_ = 0.0;  // N, body z
  double blind_yaw_ = 0.0;
  // Hover thrust and trim torque learnt while armed: what the rotors produce in steady flight
  // against everything the model misses, over the last second (s: recent, and long against the
  // control period).
  HoverTrim trim_{1.0};
  // What the rotors hold since the last answer (the allocator's achieved torque, N m, body) and
  // the newest IMU body rate (rad/s, body): the blind failsafe's prediction of the entry rate.
  Eigen::Vector3d applied_torque_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d imu_omega_B_ = Eigen::Vector3d::Zero();
};

}  // namespace lockstep
}  // namespace aerial_phri
