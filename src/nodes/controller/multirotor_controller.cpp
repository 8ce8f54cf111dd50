// multirotor_controller: the lockstep transport (states, inputs, one answer per state) around
// lockstep::ControllerParticipant, which holds every behaviour rule.
#include "multirotor_controller.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <aerial_phri/AttitudeThrust.h>
#include <aerial_phri/ControllerStatus.h>
#include <std_msgs/String.h>

#include "aerial_phri/ros/conversions.h"
#include "aerial_phri/ros/reference_conversions.h"
#include "common/multirotor_controller_clock.h"

namespace aerial_phri {

namespace {

int64_t ns(const ros::Time& t) { return static_cast<int64_t>(t.toNSec()); }
ros::Time rosTime(int64_t stamp_ns) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(std::max<int64_t>(0, stamp_ns)));
  return t;
}

// Odometry (pose in world, twist in body: docs/conventions.md) -> ControlState; false names the field.
bool toControlState(const nav_msgs::Odometry& m, ControlState* x, std::string* field) {
  Eigen::Vector3d v_B;
  if (!ros_conv::fromOdometryMsg(m, &x->p_W, &x->R_W_B, &v_B, &x->omega_B, field)) return false;
  x->v_W = x->R_W_B * v_B;
  return true;
}

}  // namespace

// --- publishing and logging -------------------------------------------------------------------

void MultirotorController::flush() {
  for (const lockstep::ParticipantEvent& e : core_->events().take()) {
    uint64_t suppressed = 0;
    if (e.throttle) {
      std::unique_ptr<LogThrottle>& t = throttles_[e.key];
      if (!t) t.reset(new LogThrottle);
      if (!t->allow(params_.warn_throttle_period, &suppressed)) continue;
    }
    std::string text = "multirotor_controller: " + e.text;
    if (suppressed > 0) text += " (" + std::to_string(suppressed) + " similar messages suppressed)";
    using L = lockstep::ParticipantEvent::Level;
    if (e.level == L::kError) ROS_ERROR("%s", text.c_str());
    else if (e.level == L::kWarn) ROS_WARN("%s", text.c_str());
    else ROS_INFO("%s", text.c_str());
  }
  for (const lockstep::ControllerModeChange& c : core_->takeModeChanges()) {
    std_msgs::String s;
    s.data = controllerModeName(c.mode);
    status_pub_.publish(s);
    aerial_phri::ControllerStatus st;
    st.header.stamp = rosTime(c.stamp_ns);
    st.mode = s.data;
    st.armed = c.armed;
    st.reason = c.why;
    state_pub_.publish(st);
  }
}

void MultirotorController::publishCommand(const ros::Time& stamp, const Eigen::VectorXd& omega) {
  aerial_phri::RotorSpeeds msg;
  msg.header.stamp = stamp;
  msg.angular_velocities.assign(omega.data(), omega.data() + omega.size());
  command_pub_.publish(msg);
  if (!params_.publish_attitude_thrust || attitude_pub_.getNumSubscribers() == 0) return;
  // The attitude-level form of the same command, for a board with its own rate loop.
  const lockstep::AttitudeThrustCommand c = core_->attitudeThrust(omega);
  aerial_phri::AttitudeThrust a;
  a.header.stamp = stamp;
  a.header.frame_id = base_frame_;
  const Eigen::Quaterniond q(c.R_W_B);
  a.orientation.w = q.w();
  a.orientation.x = q.x();
  a.orientation.y = q.y();
  a.orientation.z = q.z();
  a.body_rate.x = c.body_rate_B.x();
  a.body_rate.y = c.body_rate_B.y();
  a.body_rate.z = c.body_rate_B.z();
  a.thrust.x = c.thrust_B.x();
  a.thrust.y = c.thrust_B.y();
  a.thrust.z = c.thrust_B.z();
  a.torque.x = c.torque_B.x();
  a.torque.y = c.torque_B.y();
  a.torque.z = c.torque_B.z();
  attitude_pub_.publish(a);
}

void MultirotorController::answer(const ros::Time& stamp, const Eigen::VectorXd& omega) {
  publishCommand(stamp, omega);
  have_answer_ = true;
  answered_stamp_ = stamp;
  answered_command_ = omega;
}

void MultirotorController::step(const ros::Time& stamp, const ControlState& x) {
  const Eigen::VectorXd omega = core_->answer(ns(stamp), x);
  flush();  // mode changes reach controller/state before the command
  answer(stamp, omega);
}

// --- time -----------------------------------------------------------------------------------

bool MultirotorController::fromStateSource(const std::string& publisher, const char* topic) {
  if (params_.state_source.empty() || publisher == params_.state_source) return true;
  ++foreign_states_;
  AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                            "multirotor_controller: foreign state: %s from %s ignored (~state_source is %s; %lu "
                            "foreign state messages so far)", topic, publisher.c_str(), params_.state_source.c_str(),
                            static_cast<unsigned long>(foreign_states_));
  return false;
}

bool MultirotorController::clockReached(const ros::Time& stamp, const char* what) const {
  // Free-running: never wait for /clock; only a stamp far ahead is from another clock.
  const bool ok = !params_.lockstep
                      ? (stamp - ros::Time::now()).toSec() <= params_.future_state_tolerance
                      : clockReaches(stamp, params_.future_stamp_tolerance,
                                     clockWaitFor(stamp, have_state_, state_stamp_, params_.max_state_step,
                                                  params_.clock_wait, params_.future_clock_wait));
  if (!ok && what)
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: %s stamped %.6f s is ahead of the clock (%.6f s): ignored", what,
                              stamp.toSec(), ros::Time::now().toSec());
  return ok;
}

bool MultirotorController::clockWentBackFrom(const ros::Time& before) const {
  // Short: under load a restart is recognised at the simulator's republished state instead.
  return clockWentBack(before, core_->settings().time_jump_tolerance, params_.future_clock_wait);
}

MultirotorController::StampVerdict MultirotorController::checkStateStamp(const ros::Time& stamp, const char* topic) {
  if (!clockReached(stamp)) {
    ++future_states_;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: future state: %s stamped %.6f s is ahead of the clock (%.6f s) "
                              "by more than %s (%.3f s): ignored (%lu future-stamped states so far)", topic,
                              stamp.toSec(), ros::Time::now().toSec(),
                              params_.lockstep ? "~future_stamp_tolerance" : "~future_state_tolerance",
                              params_.lockstep ? params_.future_stamp_tolerance : params_.future_state_tolerance,
                              static_cast<unsigned long>(future_states_));
    return StampVerdict::kFuture;
  }
  if (!params_.lockstep) {
    // Free-running: a state is stale by its age on arrival (it cannot refresh the watchdogs).
    const double age = (ros::Time::now() - stamp).toSec();
    if (age > params_.max_state_age && (!have_state_ || stamp >= state_stamp_)) {
      ++stale_states_;
      AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                                "multirotor_controller: stale state: %s stamped %.6f s arrived %.3f s after its stamp "
                                "(> ~max_state_age %.3f s): ignored (%lu stale states so far)", topic, stamp.toSec(),
                                age, params_.max_state_age, static_cast<unsigned long>(stale_states_));
      return StampVerdict::kOld;
    }
  }
  if (!have_state_ || stamp >= state_stamp_) return StampVerdict::kOk;
  const double back = (state_stamp_ - stamp).toSec(), tolerance = core_->settings().time_jump_tolerance;
  if (back > tolerance && clockWentBackFrom(state_stamp_)) return StampVerdict::kJumpBack;
  ++old_states_;
  if (back > tolerance)
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: old state: %s stamped %.6f s, %.3f s before the newest (%.6f s), "
                              "while the clock did not go back: ignored (%lu old states so far)", topic, stamp.toSec(),
                              back, state_stamp_.toSec(), static_cast<unsigned long>(old_states_));
  return StampVerdict::kOld;
}

void MultirotorController::resetAfterTimeJump(const ros::Time& from, const ros::Time& to) {
  core_->resetAfterTimeJump(ns(from), ns(to));  // law, stamps, buffers; a descent stops
  flush();
  have_answer_ = pending_ = false;
  have_state_ = have_imu_ = false;
  for (Input* in : {&reference_in_, &estimate_in_, &haptic_in_}) in->have = in->late = false;
}

// --- lockstep inputs ------------------------------------------------------------------------

bool MultirotorController::mustWaitFor(const Input& in, const ros::Time& stamp) const {
  return in.lockstep && in.have && !in.late && have_answer_ && in.newest < answered_stamp_ &&
         (stamp - in.newest).toSec() <= in.timeout;
}

bool MultirotorController::mustWait(const ros::Time& stamp) const {
  return mustWaitFor(reference_in_, stamp) || mustWaitFor(estimate_in_, stamp) || mustWaitFor(haptic_in_, stamp);
}

void MultirotorController::markMissingLate(const char* why) {
  for (Input* in : {&reference_in_, &estimate_in_, &haptic_in_}) {
    if (!mustWaitFor(*in, pending_stamp_)) continue;
    in->late = true;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: %s did not answer t = %.3f s before %s: not awaited until it "
                              "catches up", in->name, answered_stamp_.toSec(), why);
  }
}

void MultirotorController::tryPending() {
  if (!pending_ || mustWait(pending_stamp_)) return;
  pending_ = false;
  step(pending_stamp_, pending_state_);
}

void MultirotorController::inputArrived(Input* in, const ros::Time& stamp, Participant::Input how) {
  flush();
  if (how == Participant::Input::kDroppedOutOfOrder) return;
  if (how == Participant::Input::kRejected) {
    // The source did answer its stamp: the controller holds the last accepted input instead of
    // stalling the loop (a rejected input never clears `late`).
    if (in->have && stamp <= in->newest) return;
  } else if (in->late && (!have_answer_ || stamp >= answered_stamp_)) {
    in->late = false;
  }
  in->have = true;
  in->newest = stamp;
  tryPending();  // a state may be waiting for exactly this answer
}

// --- callbacks ------------------------------------------------------------------------------

void MultirotorController::onReference(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
  const ros::Time stamp = msg->header.stamp;
  TrajectoryPoint point;
  std::string error;
  if (!fromReferenceMsg(*msg, &point, &error)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: reference rejected: %s; keeping the last one", error.c_str());
    if (clockReached(stamp)) inputArrived(&reference_in_, stamp, Participant::Input::kRejected);
    return;
  }
  if (!clockReached(stamp, "reference")) return;
  inputArrived(&reference_in_, stamp, core_->reference(ns(stamp), point));
}

void MultirotorController::onNominal(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
  TrajectoryPoint point;
  std::string error;
  if (!fromReferenceMsg(*msg, &point, &error)) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: reference/nominal rejected: %s; not a fallback", error.c_str());
    return;
  }
  if (!clockReached(msg->header.stamp)) return;  // ahead of the clock: never flown (as for reference)
  core_->nominal(ns(msg->header.stamp), point);  // not awaited
  flush();
}

void MultirotorController::onEstimate(const geometry_msgs::WrenchStampedConstPtr& msg) {
  const ros::Time stamp = msg->header.stamp;
  BodyWrench w;
  const auto& f = msg->wrench.force;
  const auto& t = msg->wrench.torque;
  w.force_B = Eigen::Vector3d(f.x, f.y, f.z);
  w.torque_B = Eigen::Vector3d(t.x, t.y, t.z);
  const std::string& frame = msg->header.frame_id;
  if (!frame.empty() && frame != base_frame_ && frame != "base_link") {
    // It still answers its stamp (a lockstep state may wait for it), with zero.
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: wrench/estimate rejected: header.frame_id '%s' is not %s; "
                              "treated as zero", frame.c_str(), base_frame_.c_str());
    w = BodyWrench();
  }
  if (!clockReached(stamp, "wrench/estimate")) return;
  // A rejected (absurd, non-finite) estimate is zero and still answers its stamp.
  const Participant::Input how = core_->estimate(ns(stamp), w);
  inputArrived(&estimate_in_, stamp,
               how == Participant::Input::kDroppedOutOfOrder ? how : Participant::Input::kAccepted);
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
                              "multirotor_controller: %s; state rejected, last safe command kept", field.c_str());
    return;
  }
  const std::string& child = msg.child_frame_id;
  if (msg.header.frame_id != params_.world_frame || (child != base_frame_ && child != "base_link")) {
    ++frame_rejects_;
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: odometry frames header.frame_id '%s', child_frame_id '%s' are "
                              "not '%s', '%s' (or 'base_link'): state rejected (%lu so far)",
                              msg.header.frame_id.c_str(), child.c_str(), params_.world_frame.c_str(),
                              base_frame_.c_str(), static_cast<unsigned long>(frame_rejects_));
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
  core_->odometry(ns(stamp), x);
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

void MultirotorController::onImu(const ros::MessageEvent<sensor_msgs::Imu const>& event) {
  const sensor_msgs::Imu& msg = *event.getMessage();
  if (!fromStateSource(event.getPublisherName(), "imu")) return;
  const auto& q = msg.orientation;
  const auto& w = msg.angular_velocity;
  const auto& f = msg.linear_acceleration;
  const std::pair<const char*, double> fields[] = {
      {"orientation.w", q.w}, {"orientation.x", q.x}, {"orientation.y", q.y}, {"orientation.z", q.z},
      {"angular_velocity.x", w.x}, {"angular_velocity.y", w.y}, {"angular_velocity.z", w.z},
      {"linear_acceleration.x", f.x}, {"linear_acceleration.y", f.y}, {"linear_acceleration.z", f.z}};
  for (const auto& fl : fields) {
    if (!std::isfinite(fl.second)) {
      AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                                "multirotor_controller: imu.%s is not finite; sample rejected", fl.first);
      return;
    }
  }
  const Eigen::Quaterniond quat(q.w, q.x, q.y, q.z);
  if (quat.norm() < 0.5) {
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: imu.orientation has norm %.3f; sample rejected", quat.norm());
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
  lockstep::ControllerImu s;
  s.R_W_B = quat.normalized().toRotationMatrix();
  s.omega_B = Eigen::Vector3d(w.x, w.y, w.z);
  s.specific_force_B = Eigen::Vector3d(f.x, f.y, f.z);
  core_->imu(ns(stamp), s);  // dead reckoning in the failsafe
  have_imu_ = true;
  imu_stamp_ = stamp;
  state_stamp_ = have_state_ ? std::max(state_stamp_, stamp) : stamp;
  have_state_ = true;
  if (have_answer_ && stamp <= answered_stamp_) return;  // this state is answered already
  Eigen::VectorXd omega;
  if (core_->answerImu(ns(stamp), s, &omega)) {  // blind failsafe, or odometry stale: the IMU answers
    flush();
    answer(stamp, omega);
    return;
  }
  if (!repeated) return;
  if (pending_ && pending_stamp_ == stamp) {  // an input never answered t_{k-1}: go without it
    markMissingLate("the simulator republished the state");
    pending_ = false;
    step(stamp, pending_state_);
    return;
  }
  // The simulator republished t_k and no odometry came for it: hold the last safe command.
  AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                            "multirotor_controller: no odometry for t = %.3f s; holding the last command", stamp.toSec());
  answer(stamp, core_->holdCommand());
}

}  // namespace aerial_phri
