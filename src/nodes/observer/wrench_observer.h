#pragma once
/**
 * @file wrench_observer.h
 * @brief The wrench_observer node's class: converts odometry, imu and motor_speed/measured into
 *        an ObserverMeasurement, runs the core WrenchObserver (momentum or acceleration mode,
 *        bias tare) and publishes the bias-free estimate. A lockstep participant (docs/conventions.md).
 *
 * Topics (relative, inside the vehicle namespace): in `odometry`, `motor_speed/measured`, `imu`
 * (acceleration mode only: the momentum observer needs no accelerometer, so a silent IMU does
 * not zero its estimate); out `wrench/estimate` (WrenchStamped, on the vehicle, CoM,
 * `<ns>/base_link`), `wrench/estimate/untared` (the same before the bias is removed: what
 * disturbance feedback cancels, so a tare does not step it), `wrench/bias` (the removed bias,
 * same frame, latched); services `tare` (std_srvs/Trigger: if the vehicle is steady, average the
 * raw estimate over the next ~tare/window and remove it; else refused, success false, with the
 * guard that failed: bias_tare.h) and `tare/force` (the same without conditions, for experts).
 *
 * Lockstep: exactly one `wrench/estimate` per odometry stamp t_k, computed from the samples
 * stamped t_k of every stream it uses (odometry is published last; a stream that covered t_{k-1}
 * is waited for). A republished t_k is answered again with the same message. A stream that
 * skipped a state is not waited for: its newest sample is held while it is at most
 * ~stale_timeout (sim s, 0.05) older than t_k; beyond that, or if any sample of t_k is not
 * finite / malformed, the estimate is zero (the untared one: the bias, the model error still known)
 * with a wall-throttled warning naming the stream and field. When good input returns after a gap
 * longer than ~stale_timeout the estimator restarts holding its residual and the bias (no
 * transient, wrench_estimator.h).
 *
 * Parameters (private): mode, urdf (else robot_description), model_mass_scale,
 * model_inertia_scale (the controller's), momentum/gain[6], acceleration/cutoff_hz[6],
 * tare/{automatic, min_altitude, min_thrust_share, max_speed, max_rate, max_change_force,
 * max_change_torque, max_push_force, max_push_torque, hold_time, window, force_frame},
 * stale_timeout; see config/<vehicle>_observer.yaml. Invalid values stop the node with the full
 * parameter name.
 *
 * Live tuning (docs/live_tuning.md): dynamic_reconfigure on ~ (cfg/WrenchObserver.cfg:
 * momentum_gain_<fx..tz>, cutoff_hz_<fx..tz>, apply_at), e.g. `rosrun dynamic_reconfigure dynparam
 * set /hex/observer momentum_gain_fx 2`. Refused values keep the old ones with a named warning;
 * accepted ones apply when the estimate for the first state stamped >= apply_at is computed.
 */
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include <aerial_phri/RotorSpeeds.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_srvs/Trigger.h>

#include <aerial_phri/WrenchObserverConfig.h>

#include "aerial_phri/common/live_tuning.h"
#include "aerial_phri/estimation/wrench_observer.h"
#include "common/live_param_server.h"
#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

class WrenchObserverNode {
 public:
  /// nh: vehicle namespace; pnh: private parameters. Throws std::runtime_error naming the
  /// parameter for invalid settings or vehicle model.
  WrenchObserverNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  /// One received sample of a stream: valid, or the reason it was rejected.
  struct Sample {
    ros::Time stamp;
    bool valid = false;
    std::string why;
    Eigen::Vector3d omega_B = Eigen::Vector3d::Zero(), specific_force_B = Eigen::Vector3d::Zero();
    Eigen::VectorXd rotor_speeds;
  };
  struct Stream {
    const char* name;
    std::deque<Sample> samples;  // ascending stamps
    void insert(const Sample& s);
    const Sample* at(const ros::Time& t) const;
    const Sample* newestValidBefore(const ros::Time& t) const;
    bool covered(const ros::Time& t) const { return !samples.empty() && samples.back().stamp >= t; }
  };
  enum class Resolve { kWait, kAnswered };

  void onOdometry(const nav_msgs::OdometryConstPtr& msg);
  void onImu(const sensor_msgs::ImuConstPtr& msg);
  void onMeasured(const aerial_phri::RotorSpeedsConstPtr& msg);
  bool onTare(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onTareForce(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);

  /// Answers the pending state if it can (or must: `force` after a republish).
  Resolve resolve(bool force);
  /// The sample of `stream` to use for t_k, nullptr = none usable (zero, *why set), or *wait.
  const Sample* pick(const Stream& stream, const ros::Time& t, bool force, bool* wait,
                     std::string* why) const;
  /// Publishes the untared estimate, then the answer (the tared one) for t.
  void answer(const ros::Time& t, const BodyWrench& w, const BodyWrench& untared);

  WrenchObserverParams params_;
  std::unique_ptr<WrenchObserver> observer_;
  std::mutex tuning_mutex_;  // guards tuning_ (its server's callback vs the answer)
  std::unique_ptr<LiveTuning<WrenchObserverParams>> tuning_;
  std::unique_ptr<LiveParamServer<WrenchObserverConfig, WrenchObserverParams>> tuning_server_;
  double stale_timeout_ = 0.05;
  bool use_imu_ = false;
  std::string frame_;
  LockstepSubscriber odometry_sub_, imu_sub_, measured_sub_;  // lockstep topics (lockstep_topic.h)
  LockstepPublisher<geometry_msgs::WrenchStamped> estimate_pub_, untared_pub_;
  ros::Publisher bias_pub_;  // latched
  ros::ServiceServer tare_srv_, tare_force_srv_;
  Stream imu_{"imu", {}}, measured_{"motor_speed/measured", {}};

  // The state waiting for its samples.
  bool pending_ = false;
  ros::Time pending_stamp_;
  bool pending_valid_ = false;
  std::string pending_why_;
  ObserverMeasurement pending_state_;  // odometry part
  // Lockstep bookkeeping.
  bool have_answer_ = false;
  ros::Time answered_stamp_;
  geometry_msgs::WrenchStampedPtr answered_, answered_untared_;
  bool have_update_ = false;
  ros::Time update_stamp_;  // last stamp the estimator advanced to
};

}  // namespace aerial_phri
