// multirotor_controller: the lockstep loop (states, inputs, one answer per state) and the step.
#include "multirotor_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <thread>
#include <utility>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <cerrno>
#include <cstring>

#include <aerial_phri/AttitudeThrust.h>
#include <aerial_phri/RotorSpeeds.h>
#include <std_msgs/String.h>

#include "aerial_phri/common/so3.h"
#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/model/urdf_loader.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "aerial_phri/ros/conversions.h"
#include "aerial_phri/ros/reference_conversions.h"
#include "common/log_throttle.h"
#include "common/multirotor_controller_clock.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {

constexpr size_t kEstimateDepth = lockstep::kControllerInputDepth;  // periods of wrench/estimate kept

// Odometry (pose in world, twist in body: docs/conventions.md) -> ControlState; false names the field.
bool toControlState(const nav_msgs::Odometry& m, ControlState* x, std::string* field) {
  Eigen::Vector3d v_B;
  if (!ros_conv::fromOdometryMsg(m, &x->p_W, &x->R_W_B, &v_B, &x->omega_B, field)) return false;
  x->v_W = x->R_W_B * v_B;
  return true;
}

}  // namespace


bool MultirotorController::odometryStale(const ros::Time& stamp) const {
  return have_odometry_ && (stamp - odometry_stamp_).toSec() > params_.stale_odometry_timeout;
}

Eigen::VectorXd MultirotorController::holdCommand() const {
  if (!armedMode()) return Eigen::VectorXd::Zero(model_.n());
  return mode_ == Mode::kBlind ? blind_command_ : last_safe_command_;
}

void MultirotorController::publishCommand(const ros::Time& stamp, const Eigen::VectorXd& omega) {
  aerial_phri::RotorSpeeds msg;
  msg.header.stamp = stamp;
  msg.angular_velocities.assign(omega.data(), omega.data() + omega.size());
  command_pub_.publish(msg);
  if (!params_.publish_attitude_thrust || attitude_pub_.getNumSubscribers() == 0) return;
  // The attitude-level form of the same command, for a board with its own rate loop.
  aerial_phri::AttitudeThrust a;
  a.header.stamp = stamp;
  a.header.frame_id = base_frame_;
  Eigen::Matrix3d R_c = law_->commandedAttitude();
  Eigen::Vector3d rate = law_->commandedBodyRate(), thrust = law_->force_B(),
                  torque = law_->torque_B();
  if (!armedMode() || omega.isZero()) {
    thrust.setZero();
    torque.setZero();
    rate.setZero();
  } else if (mode_ == Mode::kBlind) {
    R_c = rotationFromRollPitchYaw(0.0, 0.0, blind_yaw_);
    rate.setZero();
    thrust = Eigen::Vector3d(0.0, 0.0, blind_thrust_);
    torque.setZero();
  }
  const Eigen::Quaterniond q(R_c);
  a.orientation.w = q.w();
  a.orientation.x = q.x();
  a.orientation.y = q.y();
  a.orientation.z = q.z();
  a.body_rate.x = rate.x();
  a.body_rate.y = rate.y();
  a.body_rate.z = rate.z();
  a.thrust.x = thrust.x();
  a.thrust.y = thrust.y();
  a.thrust.z = thrust.z();
  a.torque.x = torque.x();
  a.torque.y = torque.y();
  a.torque.z = torque.z();
  attitude_pub_.publish(a);
}

void MultirotorController::answer(const ros::Time& stamp, const Eigen::VectorXd& omega) {
  publishCommand(stamp, omega);
  have_answer_ = true;
  answered_stamp_ = stamp;
  answered_command_ = omega;
}

// --- time -----------------------------------------------------------------------------------

bool MultirotorController::fromStateSource(const std::string& publisher, const char* topic) {
  if (params_.state_source.empty() || publisher == params_.state_source) return true;
  ++foreign_states_;
  AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                            "multirotor_controller: foreign state: %s from %s ignored "
                            "(~state_source is %s; %lu foreign state messages so far)",
                            topic, publisher.c_str(), params_.state_source.c_str(),
                            static_cast<unsigned long>(foreign_states_));
  return false;
}

bool MultirotorController::clockReached(const ros::Time& stamp) const {
  // Free-running: never wait for /clock; only a stamp far ahead is from another clock.
  if (!params_.lockstep) return (stamp - ros::Time::now()).toSec() <= params_.future_state_tolerance;
  return clockReaches(stamp, params_.future_stamp_tolerance,
                      clockWaitFor(stamp, have_state_, state_stamp_, params_.max_state_step,
                                   params_.clock_wait, params_.future_clock_wait));
}

bool MultirotorController::clockWentBackFrom(const ros::Time& before) const {
  // Short: under load a restart is recognised at the simulator's republished state instead.
  return clockWentBack(before, params_.time_jump_tolerance, params_.future_clock_wait);
}

MultirotorController::StampVerdict MultirotorController::checkStateStamp(const ros::Time& stamp,
                                                                          const char* topic) {
  if (!clockReached(stamp)) {
    ++future_states_;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: future state: %s stamped %.6f s is ahead "
                              "of the clock (%.6f s) by more than %s (%.3f s): ignored (%lu "
                              "future-stamped states so far)", topic,
                              stamp.toSec(), ros::Time::now().toSec(),
                              params_.lockstep ? "~future_stamp_tolerance" : "~future_state_tolerance",
                              params_.lockstep ? params_.future_stamp_tolerance
                                               : params_.future_state_tolerance,
                              static_cast<unsigned long>(future_states_));
    return StampVerdict::kFuture;
  }
  if (!params_.lockstep) {
    // Free-running: a state is stale by its age on arrival (it cannot refresh the watchdogs).
    const double age = (ros::Time::now() - stamp).toSec();
    if (age > params_.max_state_age && (!have_state_ || stamp >= state_stamp_)) {
      ++stale_states_;
      AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                                "multirotor_controller: stale state: %s stamped %.6f s arrived "
                                "%.3f s after its stamp (> ~max_state_age %.3f s): ignored (%lu "
                                "stale states so far)", topic, stamp.toSec(), age,
                                params_.max_state_age, static_cast<unsigned long>(stale_states_));
      return StampVerdict::kOld;
    }
  }
  if (!have_state_ || stamp >= state_stamp_) return StampVerdict::kOk;
  if ((state_stamp_ - stamp).toSec() > params_.time_jump_tolerance && clockWentBackFrom(state_stamp_))
    return StampVerdict::kJumpBack;
  ++old_states_;
  if ((state_stamp_ - stamp).toSec() > params_.time_jump_tolerance)
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: old state: %s stamped %.6f s, %.3f s before "
                              "the newest (%.6f s), while the clock did not go back: ignored (%lu "
                              "old states so far)", topic, stamp.toSec(),
                              (state_stamp_ - stamp).toSec(), state_stamp_.toSec(),
                              static_cast<unsigned long>(old_states_));
  return StampVerdict::kOld;
}

void MultirotorController::resetAfterTimeJump(const ros::Time& from, const ros::Time& to) {
  ++time_jumps_;
  ROS_WARN("multirotor_controller: time jumped back from %.3f s to %.3f s (more than "
           "~time_jump_tolerance %.3f s; a restarted simulator or bag): law, stamps, reference "
           "and estimate buffers reset (%lu time jump(s))", from.toSec(), to.toSec(),
           params_.time_jump_tolerance, static_cast<unsigned long>(time_jumps_));
  law_->reset();
  have_answer_ = have_step_ = pending_ = false;
  have_state_ = have_odometry_ = have_imu_ = false;
  references_.reset();
  nominals_.reset();
  flying_nominal_ = false;
  estimates_.clear();
  haptic_wrenches_.clear();
  for (Input* in : {&reference_in_, &estimate_in_, &haptic_in_}) {
    in->have = false;
    in->late = false;
  }
  reference_stale_ = estimate_stale_ = false;
  feedback_.reset();
  // A descent or blind failsafe refers to stamps of the old time line: stop it.
  if (mode_ == Mode::kLanding || mode_ == Mode::kFailsafe || mode_ == Mode::kBlind ||
      mode_ == Mode::kGeofence) {
    last_safe_command_.setZero();
    setMode(Mode::kDisarmed, "time jumped back during a descent");
  }
}

// --- lockstep inputs ------------------------------------------------------------------------

bool MultirotorController::mustWaitFor(const Input& in, const ros::Time& stamp) const {
  return in.lockstep && in.have && !in.late && have_answer_ && in.newest < answered_stamp_ &&
         (stamp - in.newest).toSec() <= in.timeout;
}

bool MultirotorController::mustWait(const ros::Time& stamp) const {
  return mustWaitFor(reference_in_, stamp) || mustWaitFor(estimate_in_, stamp) ||
         mustWaitFor(haptic_in_, stamp);
}

void MultirotorController::markMissingLate(const char* why) {
  for (Input* in : {&reference_in_, &estimate_in_, &haptic_in_}) {
    if (!mustWaitFor(*in, pending_stamp_)) continue;
    in->late = true;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: %s did not answer t = %.3f s before %s: "
                              "not awaited until it catches up", in->name,
                              answered_stamp_.toSec(), why);
  }
}

void MultirotorController::tryPending() {
  if (!pending_ || mustWait(pending_stamp_)) return;
  pending_ = false;
  step(pending_stamp_, pending_state_);
}

// --- callbacks ------------------------------------------------------------------------------

void MultirotorController::onReference(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
  Reference r;
  std::string error;
  // A rejected reference still answers its stamp for the lockstep wait (the source did answer;
  // the controller holds the last accepted reference instead of stalling the loop).
  auto answered_anyway = [this, &msg]() {
    const ros::Time stamp = msg->header.stamp;
    if (!clockReached(stamp)) return;
    if (reference_in_.have && stamp <= reference_in_.newest) return;
    reference_in_.have = true;
    reference_in_.newest = stamp;
    tryPending();
  };
  if (!fromReferenceMsg(*msg, &r.point, &error)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: reference rejected: %s; keeping the last one",
                              error.c_str());
    answered_anyway();
    return;
  }
  if (!limits_->accept(r.point)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: reference rejected by the limits: %s; "
                              "holding the last accepted reference (%lu rejected so far)",
                              limits_->rejectReason().c_str(),
                              static_cast<unsigned long>(limits_->rejected()));
    answered_anyway();
    return;
  }
  r.stamp = msg->header.stamp;
  if (!clockReached(r.stamp)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: reference stamped %.6f s is ahead of the "
                              "clock (%.6f s): ignored", r.stamp.toSec(), ros::Time::now().toSec());
    return;
  }
  if (!insertReference(&references_, r.stamp, r.point)) return;
  reference_in_.have = true;
  reference_in_.newest = r.stamp;
  if (reference_in_.late && (!have_answer_ || r.stamp >= answered_stamp_)) reference_in_.late = false;
  tryPending();  // a state may be waiting for exactly this answer
}

void MultirotorController::onNominal(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
  Reference n;
  std::string error;
  if (!fromReferenceMsg(*msg, &n.point, &error) || !limits_->accept(n.point)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: reference/nominal rejected: %s; not a "
                              "fallback", error.empty() ? limits_->rejectReason().c_str() : error.c_str());
    return;
  }
  n.stamp = msg->header.stamp;
  if (!clockReached(n.stamp)) return;  // ahead of the clock: never flown (as for reference)
  insertReference(&nominals_, n.stamp, n.point);
}

bool MultirotorController::insertReference(lockstep::StampedBuffer<TrajectoryPoint>* buffer,
                                           const ros::Time& stamp, const TrajectoryPoint& point) {
  // A restarted source (time went back with the clock) starts a new buffer; else out of order.
  const auto went_back = [this](int64_t newest_ns) {
    ros::Time newest;
    newest.fromNSec(static_cast<uint64_t>(newest_ns));
    return clockWentBackFrom(newest);
  };
  return buffer->insert(static_cast<int64_t>(stamp.toNSec()), point, went_back) !=
         lockstep::StampedBuffer<TrajectoryPoint>::Insertion::kDroppedOutOfOrder;
}

void MultirotorController::onEstimate(const geometry_msgs::WrenchStampedConstPtr& msg) {
  Estimate e;
  e.stamp = msg->header.stamp;
  const auto& f = msg->wrench.force;
  const auto& t = msg->wrench.torque;
  e.force_B = Eigen::Vector3d(f.x, f.y, f.z);
  e.torque_B = Eigen::Vector3d(t.x, t.y, t.z);
  std::string why;
  if (!e.force_B.allFinite()) why = "wrench.force is not finite";
  else if (!e.torque_B.allFinite()) why = "wrench.torque is not finite";
  else if (e.force_B.norm() > estimate_max_force_)
    why = "|wrench.force| = " + std::to_string(e.force_B.norm()) + " N is above " +
          std::to_string(estimate_max_force_) + " N (~estimate_max_force)";
  else if (e.torque_B.norm() > estimate_max_torque_)
    why = "|wrench.torque| = " + std::to_string(e.torque_B.norm()) + " N m is above " +
          std::to_string(estimate_max_torque_) + " N m (~estimate_max_torque)";
  else if (!msg->header.frame_id.empty() && msg->header.frame_id != base_frame_ &&
           msg->header.frame_id != "base_link")
    why = "header.frame_id '" + msg->header.frame_id + "' is not " + base_frame_;
  if (!why.empty()) {
    // It still answers its stamp (a lockstep state may wait for it), with zero.
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: wrench/estimate rejected: %s; treated as zero",
                              why.c_str());
    e.force_B.setZero();
    e.torque_B.setZero();
  }
  if (!clockReached(e.stamp)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: wrench/estimate stamped %.6f s is ahead of "
                              "the clock (%.6f s): ignored", e.stamp.toSec(),
                              ros::Time::now().toSec());
    return;
  }
  if (!estimates_.empty() && e.stamp < estimates_.back().stamp) {
    if ((estimates_.back().stamp - e.stamp).toSec() > params_.time_jump_tolerance &&
        clockWentBackFrom(estimates_.back().stamp)) {
      estimates_.clear();
    } else {
      return;
    }
  }
  if (!estimates_.empty() && e.stamp == estimates_.back().stamp) estimates_.pop_back();
  estimates_.push_back(e);
  while (estimates_.size() > kEstimateDepth) estimates_.pop_front();
  estimate_in_.have = true;
  estimate_in_.newest = e.stamp;
  if (estimate_in_.late && (!have_answer_ || e.stamp >= answered_stamp_)) estimate_in_.late = false;
  tryPending();
}

void MultirotorController::applyMemoryLock() {
  // No page fault on the control path: every page now and later stays in RAM (process-wide).
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
    ROS_INFO("multirotor_controller: ~lock_memory: memory locked (mlockall)");
  else
    ROS_WARN("multirotor_controller: ~lock_memory: mlockall failed: %s (%s): memory not locked "
             "(needs CAP_IPC_LOCK or `ulimit -l unlimited`)", std::strerror(errno),
             errno == EPERM || errno == ENOMEM ? "not permitted" : "error");
}

void MultirotorController::applyRealtimeSettings() {
  realtime_applied_ = true;
  if (params_.realtime_priority > 0) {
    // The thread that runs the state callbacks (the node's spinner; a nodelet manager's worker).
    sched_param sp{};
    sp.sched_priority = params_.realtime_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0)
      ROS_INFO("multirotor_controller: ~realtime_priority: control thread SCHED_FIFO priority %d",
               params_.realtime_priority);
    else
      ROS_WARN("multirotor_controller: ~realtime_priority %d: pthread_setschedparam(SCHED_FIFO) "
               "failed: %s (%s): normal priority (needs CAP_SYS_NICE or an rtprio limit, e.g. "
               "`ulimit -r 99`)", params_.realtime_priority, std::strerror(rc),
               rc == EPERM ? "EPERM, not permitted" : "error");
  }
}

void MultirotorController::onOdometry(const ros::MessageEvent<nav_msgs::Odometry const>& event) {
  if (!realtime_applied_) applyRealtimeSettings();
  const nav_msgs::Odometry& msg = *event.getMessage();
  if (!fromStateSource(event.getPublisherName(), "odometry")) return;
  const ros::Time stamp = msg.header.stamp;
  ControlState x;
  std::string field;
  if (!toControlState(msg, &x, &field)) {
    // Never answered nor recorded: the simulator's republished t_k (if any) gets the IMU's hold.
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: %s; state rejected, last safe command kept",
                              field.c_str());
    return;
  }
  const std::string& child = msg.child_frame_id;
  if (msg.header.frame_id != params_.world_frame || (child != base_frame_ && child != "base_link")) {
    ++frame_rejects_;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: odometry frames header.frame_id '%s', "
                              "child_frame_id '%s' are not '%s', '%s' (or 'base_link'): state "
                              "rejected (%lu so far)", msg.header.frame_id.c_str(), child.c_str(),
                              params_.world_frame.c_str(), base_frame_.c_str(),
                              static_cast<unsigned long>(frame_rejects_));
    return;
  }
  if (have_answer_ && stamp == answered_stamp_) {  // republished state: the same answer again
    publishCommand(stamp, answered_command_);
    return;
  }
  switch (checkStateStamp(stamp, "odometry")) {
    case StampVerdict::kFuture:
    case StampVerdict::kOld: return;
    case StampVerdict::kJumpBack: resetAfterTimeJump(state_stamp_, stamp); break;
    case StampVerdict::kOk: break;
  }
  if (have_answer_ && stamp < answered_stamp_) return;
  const bool repeated = pending_ && stamp == pending_stamp_;
  // The simulator republished t_k (its odometry may overtake its imu): stop waiting for good.
  if (repeated) markMissingLate("the simulator republished the state");
  if (pending_ && !repeated) {
    // A newer state while t_pending still waits: the simulator did not wait for us (real time).
    markMissingLate("the next state arrived");
    pending_ = false;
  }
  state_stamp_ = have_state_ ? std::max(state_stamp_, stamp) : stamp;
  have_state_ = true;
  have_odometry_ = true;
  odometry_stamp_ = stamp;
  odometry_state_ = x;
  // Lockstep: for t_k use the inputs' answers to t_{k-1}, never a newer one; if one is still in
  // flight, wait for it (unless the simulator already republished t_k).
  if (!repeated && mustWait(stamp)) {
    pending_ = true;
    pending_stamp_ = stamp;
    pending_state_ = x;
    return;
  }
  pending_ = false;
  const ros::WallTime wall_in = params_.lockstep ? ros::WallTime() : ros::WallTime::now();
  step(stamp, x);
  if (!params_.lockstep) recordLatency(stamp, wall_in);
}

void MultirotorController::recordLatency(const ros::Time& stamp, const ros::WallTime& wall_in) {
  // Free-running only (wall-clock figures never enter a lockstep run): the reaction (odometry
  // callback entry -> command published, wall) and the state's age on arrival (ROS time).
  ++stats_states_;
  if (reaction_s_.size() < 100000) {
    reaction_s_.push_back((ros::WallTime::now() - wall_in).toSec());
    age_s_.push_back((ros::Time::now() - stamp).toSec());
  }
}

void MultirotorController::reportLatency() {
  const ros::WallTime now = ros::WallTime::now();
  if (stats_start_.isZero()) stats_start_ = now;
  if ((now - stats_start_).toSec() < 10.0 || reaction_s_.empty()) return;
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
  };
  const double r50 = pct(reaction_s_, 0.5), r99 = pct(reaction_s_, 0.99), rmax = pct(reaction_s_, 1.0);
  const double a50 = pct(age_s_, 0.5), a99 = pct(age_s_, 0.99), amax = pct(age_s_, 1.0);
  ROS_INFO("multirotor_controller: free-running, last %.1f s: %lu states answered; state -> "
           "command (callback to publish) p50 %.3f ms, p99 %.3f ms, max %.3f ms; state age on "
           "arrival p50 %.3f ms, p99 %.3f ms, max %.3f ms; %lu stale, %lu future states in total",
           (now - stats_start_).toSec(), static_cast<unsigned long>(stats_states_), 1e3 * r50,
           1e3 * r99, 1e3 * rmax, 1e3 * a50, 1e3 * a99, 1e3 * amax,
           static_cast<unsigned long>(stale_states_), static_cast<unsigned long>(future_states_));
  // For bench/realtime_latency.py: ~stats/... (ms, counts) of the last window. On a thread of its
  // own: a parameter call is a round trip to the master (a Python process, slow under load),
  // which must never hold up the control path (seen: 0.2 s without commands).
  const std::vector<std::pair<std::string, double>> values = {
      {"window_s", (now - stats_start_).toSec()}, {"states", static_cast<double>(stats_states_)},
      {"reaction_p50_ms", 1e3 * r50}, {"reaction_p99_ms", 1e3 * r99}, {"reaction_max_ms", 1e3 * rmax},
      {"age_p50_ms", 1e3 * a50}, {"age_p99_ms", 1e3 * a99}, {"age_max_ms", 1e3 * amax}};
  ros::NodeHandle pnh = pnh_;
  std::thread([pnh, values]() mutable {
    for (const auto& kv : values) pnh.setParam("stats/" + kv.first, kv.second);
  }).detach();
  stats_start_ = now;
  stats_states_ = 0;
  reaction_s_.clear();
  age_s_.clear();
}

void MultirotorController::onImu(const ros::MessageEvent<sensor_msgs::Imu const>& event) {
  const sensor_msgs::Imu& msg = *event.getMessage();
  if (!fromStateSource(event.getPublisherName(), "imu")) return;
  const auto& q = msg.orientation;
  const auto& w = msg.angular_velocity;
  const auto& f = msg.linear_acceleration;
  const std::pair<const char*, double> fields[] = {
      {"orientation.w", q.w}, {"orientation.x", q.x}, {"orientation.y", q.y},
      {"orientation.z", q.z}, {"angular_velocity.x", w.x}, {"angular_velocity.y", w.y},
      {"angular_velocity.z", w.z}, {"linear_acceleration.x", f.x},
      {"linear_acceleration.y", f.y}, {"linear_acceleration.z", f.z}};
  for (const auto& fl : fields) {
    if (!std::isfinite(fl.second)) {
      AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                                "multirotor_controller: imu.%s is not finite; sample rejected",
                                fl.first);
      return;
    }
  }
  const Eigen::Quaterniond quat(q.w, q.x, q.y, q.z);
  if (quat.norm() < 0.5) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: imu.orientation has norm %.3f; sample "
                              "rejected", quat.norm());
    return;
  }
  const ros::Time stamp = msg.header.stamp;
  const bool repeated = have_imu_ && stamp == imu_stamp_;
  if (!repeated) {
    switch (checkStateStamp(stamp, "imu")) {
      case StampVerdict::kFuture:
      case StampVerdict::kOld: return;
      case StampVerdict::kJumpBack: resetAfterTimeJump(state_stamp_, stamp); break;
      case StampVerdict::kOk: break;
    }
  }
  const Eigen::Matrix3d R_W_B = quat.normalized().toRotationMatrix();
  const Eigen::Vector3d f_B(f.x, f.y, f.z), omega_B(w.x, w.y, w.z);
  if (mode_ == Mode::kFailsafe && have_imu_ && stamp > imu_stamp_) {
    // Dead reckoning: dv/dt = R f_B - g e_z (specific force), semi-implicit Euler.
    const double dt = (stamp - imu_stamp_).toSec();
    v_est_W_ += dt * (R_W_B * f_B - kGravity * Eigen::Vector3d::UnitZ());
    p_est_W_ += dt * v_est_W_;
  }
  have_imu_ = true;
  imu_stamp_ = stamp;
  state_stamp_ = have_state_ ? std::max(state_stamp_, stamp) : stamp;
  have_state_ = true;
  if (have_answer_ && stamp <= answered_stamp_) return;  // this state is answered already

  if (mode_ == Mode::kBlind) {  // odometry lost for good: the blind command, at the state's stamp
    answer(stamp, blind_command_);
    return;
  }
  if (odometryStale(stamp)) {
    if (mode_ == Mode::kArmed || mode_ == Mode::kLanding || mode_ == Mode::kGeofence) {
      // Start dead reckoning from the last good odometry.
      p_est_W_ = odometry_state_.p_W;
      v_est_W_ = odometry_state_.v_W;
      ControlState x = odometry_state_;
      enterDescent(Mode::kFailsafe, stamp, x, "stale odometry");
      ROS_ERROR("multirotor_controller: odometry stale for %.3f s (> %.3f s): failsafe, level "
                "attitude from the IMU and descent at %.2f m/s",
                (stamp - odometry_stamp_).toSec(), params_.stale_odometry_timeout,
                params_.descent_speed);
    }
    if (mode_ == Mode::kFailsafe) {
      ControlState x;
      x.p_W = p_est_W_;
      x.v_W = v_est_W_;
      x.R_W_B = R_W_B;
      x.omega_B = omega_B;
      step(stamp, x);
    } else {
      answer(stamp, Eigen::VectorXd::Zero(model_.n()));
    }
    return;
  }
  if (repeated) {
    if (pending_ && pending_stamp_ == stamp) {  // an input never answered t_{k-1}: go without it
      markMissingLate("the simulator republished the state");
      pending_ = false;
      step(stamp, pending_state_);
      return;
    }
    // The simulator republished t_k and no odometry came for it: hold the last safe command.
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: no odometry for t = %.3f s; holding the "
                              "last command", stamp.toSec());
    answer(stamp, holdCommand());
  }
}

TrajectoryPoint MultirotorController::referenceFor(const ros::Time& stamp, const ControlState& x) {
  const int64_t t_ns = static_cast<int64_t>(stamp.toNSec());
  const auto* r = references_.newestBefore(t_ns);
  TrajectoryPoint point;
  if (!r) {
    point.p_W = x.p_W;  // armed without any reference yet: hold where it is, level
    point.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, rollPitchYaw(x.R_W_B)(2));
    return point;
  }
  const double age = 1e-9 * static_cast<double>(t_ns - r->stamp_ns);
  if (age <= params_.reference_timeout) {
    if (reference_stale_) {
      reference_stale_ = flying_nominal_ = false;
      ROS_INFO("multirotor_controller: reference fresh again at t = %.3f s: flying it", stamp.toSec());
    }
    return r->value;
  }
  // Stale, but the admittance's input is fresh: fly that (a killed admittance leaves the vehicle
  // on its trajectory, as without the admittance).
  const auto* n = nominals_.newestBefore(t_ns);
  if (n && 1e-9 * static_cast<double>(t_ns - n->stamp_ns) <= params_.reference_timeout) {
    if (!flying_nominal_) {
      ROS_WARN("multirotor_controller: reference stale: the newest is %.3f s old at t = %.3f s (> "
               "~reference_timeout %.3f s): flying reference/nominal (%.3f s old) instead, as "
               "without the admittance (~nominal_fallback)",
               age, stamp.toSec(), params_.reference_timeout, 1e-9 * static_cast<double>(t_ns - n->stamp_ns));
      reference_stale_ = flying_nominal_ = true;
    }
    return n->value;
  }
  // Both stale: hold the last one flown, at its position, level, its yaw, at rest. The nominal was
  // flown last iff it outlived the reference by more than the timeout (it was fresh when the
  // reference went stale); kept stateless so every period picks the same point.
  if (n && 1e-9 * static_cast<double>(n->stamp_ns - r->stamp_ns) > params_.reference_timeout) r = n;
  const bool was_flying_nominal = flying_nominal_;
  flying_nominal_ = false;
  point.p_W = r->value.p_W;
  point.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, rollPitchYaw(r->value.R_W_B)(2));
  if (!reference_stale_ || was_flying_nominal) {
    reference_stale_ = true;
    ROS_WARN("multirotor_controller: reference stale: the newest is %.3f s old at t = %.3f s (> "
             "~reference_timeout %.3f s): holding (%.3f, %.3f, %.3f) m, level, yaw %.3f rad",
             age, stamp.toSec(), params_.reference_timeout, point.p_W.x(), point.p_W.y(),
             point.p_W.z(), rollPitchYaw(point.R_W_B)(2));
  }
  AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                            "multirotor_controller: reference stale for %.3f s: holding", age);
  return point;
}

void MultirotorController::applyDisturbanceFeedback(const ros::Time& stamp, const ControlState& x,
                                                    double dt) {
  if (!params_.disturbance_feedback) return;
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero(), torque_B = Eigen::Vector3d::Zero();
  const Estimate* e = nullptr;
  for (auto it = estimates_.rbegin(); it != estimates_.rend(); ++it) {
    if (it->stamp < stamp) {  // t_{k-1}: the newest stamped strictly before t_k
      e = &*it;
      break;
    }
  }
  const bool usable = mode_ == Mode::kArmed || mode_ == Mode::kLanding;
  if (e && (stamp - e->stamp).toSec() <= params_.estimate_timeout) {
    force_W = x.R_W_B * e->force_B;
    torque_B = e->torque_B;
    if (estimate_stale_) {
      estimate_stale_ = false;
      ROS_INFO("multirotor_controller: wrench/estimate fresh again at t = %.3f s", stamp.toSec());
    }
  } else if (estimate_in_.have && usable && !estimate_stale_) {
    estimate_stale_ = true;
    ROS_WARN("multirotor_controller: wrench/estimate stale at t = %.3f s (> ~estimate_timeout "
             "%.3f s): disturbance feedback zero", stamp.toSec(), params_.estimate_timeout);
  }
  if (!usable) {
    // Not flying: nothing to cancel; the shaping restarts from the first estimate when armed.
    feedback_.reset();
    law_->setWrenchCompensation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    return;
  }
  // The shaping (lead-lag, low-pass, persistence gate, share) lives in the core class, which the
  // batch runner calls the same way (src/tools/batch/lockstep_participants.cpp).
  if (!feedback_.update(force_W, torque_B, dt))
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period, "multirotor_controller: %s",
                              feedback_.rejectReason().c_str());
  law_->setWrenchCompensation(feedback_.force_W(), feedback_.torque_B());
}

void MultirotorController::step(const ros::Time& stamp, const ControlState& x) {
  const double dt = have_step_ ? std::max(0.0, (stamp - step_stamp_).toSec()) : 0.0;
  have_step_ = true;
  step_stamp_ = stamp;
  tuning_->applyDue(stamp, law_.get(), limits_.get());  // live changes at this period boundary
  if (mode_ == Mode::kBlind) {
    // Odometry is back after the blind failsafe: land from here.
    law_->reset();
    enterDescent(Mode::kFailsafe, stamp, x, "odometry back after the blind failsafe: descent");
  }
  if (!armedMode()) {  // disarmed or crashed: the rotors stay off
    answer(stamp, Eigen::VectorXd::Zero(model_.n()));
    return;
  }
  if (mode_ == Mode::kGeofence && geofence_->dwellOver()) {
    law_->reset();  // the hold's integrators would pull the descent sideways
    enterDescent(Mode::kLanding, stamp, x, "geofence: held for ~geofence/dwell, landing");
  }
  TrajectoryPoint point = (mode_ == Mode::kLanding || mode_ == Mode::kFailsafe)
                              ? descentReference(stamp)
                              : mode_ == Mode::kGeofence ? geofenceReference() : referenceFor(stamp, x);
  if (params_.haptic) applyHaptic(stamp, x, &point);
  applyDisturbanceFeedback(stamp, x, dt);
  // Integrators hold their values while descending (on the ground they would only wind up).
  law_->setIntegrationEnabled(mode_ == Mode::kArmed);
  if (!law_->update(x, toControlReference(point), dt)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: law rejected the input: %s; last safe "
                              "command kept", law_->rejectReason().c_str());
    answer(stamp, last_safe_command_);
    return;
  }
  if (law_->rollPitchReferenceIgnored())
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: %s is underactuated: the roll/pitch of the "
                              "reference is ignored (position and yaw tracked)",
                              law_->name().c_str());
  if (!allocator_->allocate(law_->wrench())) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: allocator refused the wrench: %s; last safe "
                              "command kept", allocator_->rejectReason().c_str());
    answer(stamp, last_safe_command_);
    return;
  }
  if (allocator_->saturated()) {
    static const char* kAxes[6] = {"f_x", "f_y", "f_z", "tau_x", "tau_y", "tau_z"};
    std::string clipped;  // per clipped axis: achieved - demanded (N, N m) of the demand
    for (int i = 0; i < 6; ++i) {
      if (!allocator_->clipped()(i)) continue;
      char buf[96];
      std::snprintf(buf, sizeof(buf), " %s %+.3g of %.3g%s", kAxes[i], allocator_->axisError()(i),
                    allocator_->achievedWrench()(i) - allocator_->axisError()(i), i < 3 ? " N" : " N m");
      clipped += buf;
    }
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: rotor limits: demand clipped (achieved - demanded):%s; %s",
                              clipped.c_str(), allocator_->saturationSummary().c_str());
  }
  // Anti-windup: the law's integrators hold while the rotors cannot deliver its demand.
  law_->setAllocationSaturated(allocator_->saturated());
  if (mode_ == Mode::kArmed && !allocator_->saturated() && dt > 0.0) {
    // Hover thrust for the blind failsafe: first-order low-pass, time constant 1 s.
    const double f = law_->force_B().z();
    const double alpha = 1.0 - std::exp(-dt / 1.0);
    hover_thrust_ = have_hover_thrust_ ? hover_thrust_ + alpha * (f - hover_thrust_) : f;
    hover_torque_B_ = have_hover_thrust_ ? hover_torque_B_ + alpha * (law_->torque_B() - hover_torque_B_)
                                         : law_->torque_B();
    have_hover_thrust_ = true;
  }
  last_safe_command_ = allocator_->omega();
  if (checkSafety(stamp, x, point, dt)) {  // crashed: rotors off from this very answer
    answer(stamp, Eigen::VectorXd::Zero(model_.n()));
    return;
  }
  if ((mode_ == Mode::kLanding || mode_ == Mode::kFailsafe) &&
      x.p_W.z() - point.p_W.z() > params_.touchdown_lag) {
    // The ground holds the vehicle while the reference keeps descending: touchdown.
    setMode(Mode::kDisarmed, "touchdown");
    law_->reset();
    last_safe_command_.setZero();
  }
  answer(stamp, mode_ == Mode::kDisarmed ? Eigen::VectorXd::Zero(model_.n()) : last_safe_command_);
}

TrajectoryPoint MultirotorController::geofenceReference() const {
  TrajectoryPoint r;
  r.p_W = geofence_->holdPosition_W();
  r.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, geofence_yaw_);
  return r;
}

bool MultirotorController::checkSafety(const ros::Time& stamp, const ControlState& x,
                                      const TrajectoryPoint& point, double dt) {
  monitor_->setState(x);
  monitor_->setReference(point.p_W, point.v_W);
  monitor_->setSaturated(allocator_->saturated());
  monitor_->update(dt);
  if (monitor_->tripped()) {
    ROS_ERROR("multirotor_controller: LOSS OF CONTROL (%s) at t = %.3f s: %s; position (%.2f, "
              "%.2f, %.2f) m, speed %.2f m/s: rotors off, mode crashed (only `takeoff` re-arms)",
              LossOfControlMonitor::reasonName(monitor_->reason()), stamp.toSec(),
              monitor_->description().c_str(), x.p_W.x(), x.p_W.y(), x.p_W.z(), x.v_W.norm());
    law_->reset();
    last_safe_command_.setZero();
    setMode(Mode::kCrashed, std::string("loss of control: ") + monitor_->description());
    return true;
  }
  if (mode_ == Mode::kArmed) {
    geofence_->setPosition(x.p_W);
    geofence_->update(dt);
    if (geofence_->breached()) {
      geofence_yaw_ = rollPitchYaw(x.R_W_B)(2);
      ROS_ERROR("multirotor_controller: GEOFENCE at t = %.3f s: %s: holding at (%.2f, %.2f, "
                "%.2f) m, landing after %.1f s (~geofence/dwell)", stamp.toSec(),
                geofence_->description().c_str(), geofence_->holdPosition_W().x(),
                geofence_->holdPosition_W().y(), geofence_->holdPosition_W().z(),
                params_.geofence.dwell);
      setMode(Mode::kGeofence, geofence_->description());
    }
  } else if (mode_ == Mode::kGeofence) {
    geofence_->update(dt);  // the dwell runs (the land decision is taken at the next step)
  }
  return false;
}

}  // namespace aerial_phri
