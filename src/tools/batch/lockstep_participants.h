#pragma once
/**
 * @file lockstep_participants.h
 * @brief The lockstep participants of flight.launch (wrench observer, admittance) as the batch
 *        runner runs them: the same core classes, fed in the same order with the same numbers as
 *        the ROS nodes feed them, without ROS. The controller and the trajectory player are no
 *        replicas: the node and the batch runner both run lockstep::ControllerParticipant and
 *        lockstep::TrajectoryParticipant (include/aerial_phri/lockstep/).
 *
 * Each mirrors the lockstep path of its node (wrench_observer.cpp, admittance_shaper.cpp): the answer to state t_k is
 * computed from the state t_k and the other participants' outputs stamped t_{k-1}; the runner
 * delivers each output after every participant answered t_k, which is what the nodes' "newest
 * stamped before t_k" and pending_ logic amount to when every answer arrives. What the nodes do
 * only when a message is missing, late, foreign or from a restarted clock (failsafes, holds,
 * time-jump resets, wall-clock waits) has no counterpart here: in a batch run nothing is late.
 *
 * Why a replica and not a shared class: the node logic sits in node classes that other work
 * edits at the same time (subscriptions, the executor); factoring it out is the better end state
 * and this file names, per method, the node function it follows. Stamps are int64 ns, dt are
 * computed as ros::Duration::toSec() (message_emulation.h).
 */
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/estimation/wrench_observer.h"
#include "aerial_phri/interaction/admittance.h"
#include "aerial_phri/interaction/admittance_engagement.h"
#include "aerial_phri/trajectory/trajectory_generator.h"

namespace aerial_phri {
namespace batch {

/// WrenchObserverNode::resolve on the lockstep path: odometry and motor_speed/measured of t_k.
class LockstepObserver {
 public:
  /// model: the controller's (scaled) model. Throws std::runtime_error with the message.
  LockstepObserver(const VehicleParams& model, const WrenchObserverParams& params, double stale_timeout);
  /// The `tare` service: "" if accepted, else the reason it is refused (bias_tare.h guards).
  std::string requestTare() { return observer_->requestTare(); }
  /// The `tare/force` service.
  void forceTare() { observer_->forceTare(); }
  /// The estimate answering state stamp_ns; *tared: a tare completed with it (wrench/bias sent);
  /// *untared: the same before the bias is removed (wrench/estimate/untared).
  BodyWrench answer(int64_t stamp_ns, const ObserverMeasurement& m, bool* tared, BodyWrench* untared);
  const WrenchObserver& observer() const { return *observer_; }

 private:
  std::unique_ptr<WrenchObserver> observer_;
  double stale_timeout_;
  bool have_update_ = false;
  int64_t update_stamp_ = 0;
};

/// The admittance node's behaviour settings (admittance_shaper.h).
struct AdmittanceSettings {
  bool compliant = true;
  double engage_after = 0.0;      ///< s from the first state
  bool wait_for_tare = false;
  double estimate_timeout = 0.05;  ///< s
  // admittance_engagement.h (the node's ~airborne_height, ~ground_height, ~require_controller_state)
  double airborne_height = AdmittanceEngagementParams().airborne_height;  ///< m
  double ground_height = AdmittanceEngagementParams().ground_height;      ///< m, NaN: learnt while disarmed
  bool require_controller_state = true;  ///< flight.launch: true (the controller publishes it)
};

/// AdmittanceShaper::tryAnswer on the lockstep path.
class LockstepAdmittance {
 public:
  /// Throws std::invalid_argument with AdmittanceParams::validate()'s (or the engagement's) message.
  LockstepAdmittance(const AdmittanceParams& params, const AdmittanceSettings& settings);
  void nominal(int64_t stamp_ns, const TrajectoryPoint& point);  ///< onNominal (as read)
  void estimate(int64_t stamp_ns, const BodyWrench& w);          ///< onEstimate
  void bias(int64_t stamp_ns);                                   ///< onBias (the first only)
  /// onControllerState: the controller's mode from the state stamp_ns on (setMode's
  /// controller/state, stamped with the state it stepped on last); used from the next state.
  void controllerMode(int64_t stamp_ns, ControllerMode mode);
  /// The reference answering state stamp_ns (odometry pose p_W, R_W_B), as the reader gets it.
  TrajectoryPoint answer(int64_t stamp_ns, const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_W_B);
  const Admittance& admittance() const { return *admittance_; }

 private:
  struct Nominal {
    int64_t stamp;
    TrajectoryPoint point;
  };
  struct Estimate {
    int64_t stamp;
    bool valid;
    Eigen::Vector3d force_B, torque_B;
  };
  AdmittanceSettings settings_;
  std::unique_ptr<Admittance> admittance_;
  std::unique_ptr<AdmittanceEngagement> engagement_;
  struct Status {
    int64_t stamp;
    ControllerMode mode;
  };
  std::deque<Status> statuses_;
  std::deque<Nominal> nominals_;
  std::deque<Estimate> estimates_;
  bool have_bias_ = false;
  int64_t bias_stamp_ = 0;
  bool have_answer_ = false;
  int64_t first_stamp_ = 0, answered_stamp_ = 0;
  TrajectoryPoint answered_;
  Eigen::Matrix3d R_prev_W_B_ = Eigen::Matrix3d::Identity();
};

}  // namespace batch
}  // namespace aerial_phri
