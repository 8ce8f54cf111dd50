// multirotor_controller: the lifecycle (disarmed -> armed -> landing / failsafe / blind ->
// disarmed), the watchdog that drives the blind failsafe, and the takeoff / land services.
#include "multirotor_controller.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <std_msgs/String.h>

#include "aerial_phri/common/so3.h"
#include "common/log_throttle.h"

namespace aerial_phri {

namespace {

const char* modeName(MultirotorController::Mode m) {
  switch (m) {
    case MultirotorController::Mode::kDisarmed: return "disarmed";
    case MultirotorController::Mode::kArmed: return "armed";
    case MultirotorController::Mode::kLanding: return "landing";
    case MultirotorController::Mode::kFailsafe: return "failsafe";
    case MultirotorController::Mode::kBlind: return "blind_failsafe";
    case MultirotorController::Mode::kCrashed: return "crashed";
    case MultirotorController::Mode::kGeofence: return "geofence";
  }
  return "?";
}

}  // namespace

void MultirotorController::setMode(Mode mode, const std::string& why) {
  if (mode == mode_ && why != "start-up") return;
  mode_ = mode;
  ROS_INFO("multirotor_controller: %s (%s)", modeName(mode), why.c_str());
  std_msgs::String s;
  s.data = modeName(mode);
  status_pub_.publish(s);
  // Stamped with the last state the controller stepped on: a participant answering t_k uses the
  // newest status stamped before t_k, so a change inside a step reaches it at the next state.
  aerial_phri::ControllerStatus st;
  st.header.stamp = have_step_ ? step_stamp_ : (have_state_ ? state_stamp_ : ros::Time(0));
  st.mode = s.data;
  st.armed = armedMode();
  st.reason = why;
  state_pub_.publish(st);
}

void MultirotorController::onWatchdog(const ros::TimerEvent&) {
  if (!params_.lockstep) reportLatency();
  const ros::Time now = ros::Time::now();
  if (!armedMode() || !have_odometry_) return;
  const double odometry_age = (now - odometry_stamp_).toSec();
  const double imu_age = have_imu_ ? (now - imu_stamp_).toSec() : odometry_age;
  if (mode_ == Mode::kBlind) {
    if ((now - blind_start_).toSec() >= params_.blind_duration) {
      blind_command_.setZero();
      last_safe_command_.setZero();
      law_->reset();
      setMode(Mode::kDisarmed, "blind failsafe over: motors off");
    }
    // Not an answer to a state (none came): the barrier never sees it (see the file comment).
    publishCommand(now, holdCommand());
    return;
  }
  if (odometry_age > params_.stale_odometry_timeout && imu_age > params_.imu_timeout) {
    enterBlind(now);
    publishCommand(now, blind_command_);
    return;
  }
  if (have_imu_ && imu_age > params_.imu_timeout)
    AERIAL_PHRI_WARN_THROTTLE(params_.warn_throttle_period,
                              "multirotor_controller: imu stale for %.3f s (> ~imu_timeout %.3f "
                              "s): no IMU failsafe if odometry stops", imu_age,
                              params_.imu_timeout);
}

void MultirotorController::enterBlind(const ros::Time& now) {
  // Level, no torque, a little less thrust than the law last asked for (clamped around m g):
  // a descent of about (1 - fraction) g, bounded in time.
  const double mg = model_.mass * kGravity;
  const double hover = have_hover_thrust_ ? hover_thrust_ : mg;
  blind_thrust_ = params_.blind_thrust_fraction * std::max(0.8 * mg, std::min(1.2 * mg, hover));
  blind_yaw_ = rollPitchYaw(odometry_state_.R_W_B)(2);
  BodyWrench w;
  w.force_B = Eigen::Vector3d(0.0, 0.0, blind_thrust_);
  w.torque_B = have_hover_thrust_ ? hover_torque_B_ : Eigen::Vector3d::Zero();
  blind_command_ = allocator_->allocate(w) ? allocator_->omega() : last_safe_command_;
  blind_start_ = now;
  ROS_ERROR("multirotor_controller: odometry stale for %.3f s (> ~stale_odometry_timeout %.3f s) "
            "and imu for %.3f s (> ~imu_timeout %.3f s): blind failsafe, the trim torque (%.4f, "
            "%.4f, %.4f) N m learnt in flight and %.3f N (%.2f of the hover thrust) for %.2f s, then motors off",
            (now - odometry_stamp_).toSec(), params_.stale_odometry_timeout,
            have_imu_ ? (now - imu_stamp_).toSec() : -1.0, params_.imu_timeout, w.torque_B.x(),
            w.torque_B.y(), w.torque_B.z(), blind_thrust_,
            params_.blind_thrust_fraction, params_.blind_duration);
  setMode(Mode::kBlind, "odometry and imu stale");
}

TrajectoryPoint MultirotorController::descentReference(const ros::Time& stamp) const {
  TrajectoryPoint r;
  const double tau = std::max(0.0, (stamp - descent_start_).toSec());
  r.p_W = descent_origin_W_ - params_.descent_speed * tau * Eigen::Vector3d::UnitZ();
  r.v_W = -params_.descent_speed * Eigen::Vector3d::UnitZ();
  r.R_W_B = rotationFromRollPitchYaw(0.0, 0.0, descent_yaw_);
  return r;
}

void MultirotorController::enterDescent(Mode mode, const ros::Time& stamp, const ControlState& x,
                                        const char* why) {
  descent_start_ = stamp;
  descent_origin_W_ = x.p_W;
  descent_yaw_ = rollPitchYaw(x.R_W_B)(2);
  setMode(mode, why);
}

bool MultirotorController::onTakeoff(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (mode_ == Mode::kArmed) {
    res.success = true;
    res.message = "already armed";
  } else if (mode_ != Mode::kDisarmed && mode_ != Mode::kCrashed) {
    res.success = false;
    res.message = std::string("cannot take off while ") + modeName(mode_);
  } else if (!have_odometry_ || (have_imu_ && odometryStale(imu_stamp_))) {
    res.success = false;
    res.message = "no fresh odometry";
  } else if (odometry_state_.R_W_B(2, 2) < std::cos(params_.loss_of_control.max_tilt)) {
    // Crashed upside down or on its side: arming would only spin the rotors into the ground.
    res.success = false;
    res.message = "tilted " + std::to_string(std::acos(std::max(-1.0, odometry_state_.R_W_B(2, 2)))) +
                  " rad (> loss_of_control/max_tilt): set the vehicle upright first";
  } else {
    // A crashed vehicle re-arms only here (an explicit takeoff): monitor and fence start afresh.
    const bool after_crash = mode_ == Mode::kCrashed;
    law_->reset();
    monitor_->reset();
    geofence_->reset();
    setMode(Mode::kArmed, after_crash ? "takeoff after a crash" : "takeoff");
    res.success = true;
    res.message = "armed: climbing to the reference";
  }
  return true;
}

bool MultirotorController::onLand(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (mode_ == Mode::kArmed || mode_ == Mode::kGeofence) {
    enterDescent(Mode::kLanding, have_step_ ? step_stamp_ : odometry_stamp_, odometry_state_,
                 "land requested");
    res.success = true;
    res.message = "landing";
  } else {
    res.success = mode_ != Mode::kFailsafe && mode_ != Mode::kBlind;
    res.message = std::string("already ") + modeName(mode_);
  }
  return true;
}

}  // namespace aerial_phri
