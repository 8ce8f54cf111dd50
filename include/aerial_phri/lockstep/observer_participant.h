#pragma once
/**
 * @file observer_participant.h
 * @brief The wrench observer as a lockstep participant, without ROS: every rule of the
 *        wrench_observer node's answer (src/nodes/observer/) lives here once, and the node and
 *        the batch runner both run it.
 *
 * Inputs are (stamp_ns, value); the answer to state t_k uses the samples stamped t_k of every
 * stream it needs (odometry, motor_speed/measured, and imu in acceleration mode):
 *  - a sample of t_k that is malformed (the host's conversion says why) or not finite makes the
 *    estimate zero with a warning naming the stream and field;
 *  - a stream that has no sample of t_k but covered the previous answered state is waited for
 *    (resolve() returns false) unless the host forces the answer (the state was republished, or
 *    a newer one came);
 *  - otherwise its newest valid sample is held while it is at most `stale_timeout` older than
 *    t_k; beyond that the estimate is zero ("<stream> stale: ...");
 *  - when good input returns after a gap longer than `stale_timeout` the estimator restarts
 *    holding its residual and the bias (no transient: wrench_estimator.h).
 * An unusable state is answered with a zero estimate and the bias as the untared one (no push is
 * known; the model error still is). Live changes (LiveTuning, docs/live_tuning.md) apply when the
 * answer to the first state stamped >= apply_at is computed. Tare requests (`tare`, `tare/force`)
 * return the service's reply text. What the observer has to say goes to events() (keys:
 * "odometry", "stale", "input", "rejected", "restart", "tare_abort", "tare", "tuning").
 *
 * Stamps are int64 ns of the run's clock; every dt is lockstep::durationSec (the nodes' ros::Duration
 * arithmetic), so a node and the batch runner compute the same bits. Units SI, frames as
 * WrenchObserver (the estimate on the vehicle at the CoM, body frame).
 */
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "aerial_phri/common/live_tuning.h"
#include "aerial_phri/estimation/wrench_observer.h"
#include "aerial_phri/lockstep/observer_settings.h"
#include "aerial_phri/lockstep/participant_events.h"

namespace aerial_phri {
namespace lockstep {

class ObserverParticipant {
 public:
  /// What the observer publishes for one state.
  struct Answer {
    int64_t stamp_ns = 0;
    BodyWrench estimate;  ///< wrench/estimate: bias-free (N; N m, CoM, body)
    BodyWrench untared;   ///< wrench/estimate/untared: the same before the bias is removed
    bool tared = false;   ///< a tare completed with this answer: publish `bias` on wrench/bias
    BodyWrench bias;      ///< the bias removed (valid when tared)
  };
  /// The reply of a `tare` / `tare/force` service call.
  struct TareReply {
    bool success = false;
    std::string message;
  };

  /// urdf_model: the vehicle as described (scaled here by settings.model_*_scale, as the
  /// controller scales it). Throws std::runtime_error with the message of the invalid setting or
  /// model.
  ObserverParticipant(const VehicleParams& urdf_model, const ObserverSettings& settings);

  // --- inputs --------------------------------------------------------------------------------------
  /// motor_speed/measured: rotor speeds by index (rad/s, >= 0, one per rotor, finite), or a
  /// message the host's conversion refused (`why` names the field: "motor_speed/measured.<...>").
  void rotorSpeeds(int64_t stamp_ns, const Eigen::VectorXd& omega);
  void rotorSpeedsRejected(int64_t stamp_ns, const std::string& why);
  /// imu (used in acceleration mode only): gyro omega_B (rad/s) and accelerometer specific force
  /// (m/s^2), body frame. A non-finite field makes the sample invalid, named.
  void imu(int64_t stamp_ns, const Eigen::Vector3d& omega_B, const Eigen::Vector3d& specific_force_B);
  /// odometry of state t_k: the state to answer next (pose p_W, R_W_B, body twist v_B, omega_B
  /// in `m`; its rotor speeds and specific force are ignored), or a message the host refused
  /// (`why` names the field). The host answers a pending older state first (resolve(true)) and
  /// handles republished and older states itself (the same answer again; ignored).
  void odometry(int64_t stamp_ns, const ObserverMeasurement& m);
  void odometryRejected(int64_t stamp_ns, const std::string& why);

  // --- lockstep ------------------------------------------------------------------------------------
  /// A state waits for its samples.
  bool pending() const { return pending_; }
  int64_t pendingStamp() const { return pending_stamp_; }
  /// Answers the pending state if its samples are there, or if `force` (republished t_k, a newer
  /// state): true and *out filled; false: keep waiting (or nothing pending).
  bool resolve(bool force, Answer* out);
  /// The batch runner's path: every input of t_k at hand (m complete: odometry, rotor speeds,
  /// and in acceleration mode the imu's omega_B and specific force). Never waits.
  Answer answer(int64_t stamp_ns, const ObserverMeasurement& m);
  bool hasAnswer() const { return have_answer_; }
  int64_t answeredStamp() const { return answered_stamp_; }

  // --- services ----------------------------------------------------------------------------------
  /// `tare`: accepted if the vehicle is steady (bias_tare.h guards), else refused with the guard.
  TareReply requestTare();
  /// `tare/force`: tare over the next window whatever the motion.
  TareReply forceTare();

  /// Live tuning of momentum/gain and acceleration/cutoff_hz (the host's dynamic_reconfigure
  /// server requests, guarded by the host's mutex; applied by resolve()/answer()).
  LiveTuning<WrenchObserverParams>& liveTuning() { return *tuning_; }

  ParticipantEvents& events() { return events_; }
  const WrenchObserver& observer() const { return *observer_; }
  const ObserverSettings& settings() const { return settings_; }

 private:
  struct Sample {
    int64_t stamp = 0;
    bool valid = false;
    std::string why;
    Eigen::Vector3d omega_B = Eigen::Vector3d::Zero(), specific_force_B = Eigen::Vector3d::Zero();
    Eigen::VectorXd rotor_speeds;
  };
  struct Stream {
    const char* name;
    std::deque<Sample> samples;  // ascending stamps
    void insert(const Sample& s);
    const Sample* at(int64_t t) const;
    const Sample* newestValidBefore(int64_t t) const;
    bool covered(int64_t t) const { return !samples.empty() && samples.back().stamp >= t; }
  };
  const Sample* pick(const Stream& stream, int64_t t, bool force, bool* wait, std::string* why) const;
  void applyTuning(int64_t t);
  Answer finish(int64_t t, const BodyWrench& w, const BodyWrench& untared);

  ObserverSettings settings_;
  std::unique_ptr<WrenchObserver> observer_;
  std::unique_ptr<LiveTuning<WrenchObserverParams>> tuning_;
  ParticipantEvents events_;
  Stream imu_{"imu", {}}, measured_{"motor_speed/measured", {}};
  bool pending_ = false;
  int64_t pending_stamp_ = 0;
  bool pending_valid_ = false;
  std::string pending_why_;
  ObserverMeasurement pending_state_;
  bool have_answer_ = false;
  int64_t answered_stamp_ = 0;
  bool have_update_ = false;
  int64_t update_stamp_ = 0;  // the last stamp the estimator advanced to
};

}  // namespace lockstep
}  // namespace aerial_phri
