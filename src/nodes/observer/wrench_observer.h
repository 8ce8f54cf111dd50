#pragma once
/**
 * @file wrench_observer.h
 * @brief The wrench_observer node: a thin ROS host of the core lockstep::ObserverParticipant
 *        (aerial_phri/lockstep/observer_participant.h: every rule of its answer, stale restart,
 *        tare; the same class the batch runner runs). Parameters -> ObserverSettings
 *        (readObserverSettings over ~), messages <-> core, topics, services, logs.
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
 * Lockstep: exactly one `wrench/estimate` per odometry stamp t_k, from the samples stamped t_k
 * (odometry is published last; a stream that covered t_{k-1} is waited for); a republished t_k
 * is answered again with the same message; an older one is ignored; a newer one while t_k waits
 * answers t_k first with what there is.
 *
 * Parameters (private): urdf (else robot_description) and the keys of observer_settings.h (mode,
 * model_mass_scale, model_inertia_scale, momentum/gain[6], acceleration/cutoff_hz[6], tare/...,
 * stale_timeout; config/<vehicle>_observer.yaml). Invalid values stop the node naming the key.
 *
 * Live tuning (docs/live_tuning.md): dynamic_reconfigure on ~ (cfg/WrenchObserver.cfg:
 * momentum_gain_<fx..tz>, cutoff_hz_<fx..tz>, apply_at), e.g. `rosrun dynamic_reconfigure dynparam
 * set /hex/observer momentum_gain_fx 2`. Refused values keep the old ones with a named warning;
 * accepted ones apply when the estimate for the first state stamped >= apply_at is computed.
 */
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

#include "aerial_phri/lockstep/observer_participant.h"
#include "common/live_param_server.h"
#include "common/participant_event_log.h"
#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

class WrenchObserverNode {
 public:
  /// nh: vehicle namespace; pnh: private parameters. Throws std::runtime_error naming the
  /// parameter for invalid settings or vehicle model.
  WrenchObserverNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  using Answer = lockstep::ObserverParticipant::Answer;
  void onOdometry(const nav_msgs::OdometryConstPtr& msg);
  void onImu(const sensor_msgs::ImuConstPtr& msg);
  void onMeasured(const aerial_phri::RotorSpeedsConstPtr& msg);
  bool onTare(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onTareForce(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  /// Resolves the pending state (if `force`, or if its samples are in) and publishes its answer;
  /// caller holds mutex_.
  void resolve(bool force);
  /// After an input stamped `stamp`: answers the pending state if it was waiting for it.
  void inputArrived(const ros::Time& stamp);

  std::mutex mutex_;  // participant_: the callbacks vs the live-tuning server's thread
  std::unique_ptr<lockstep::ObserverParticipant> participant_;
  std::unique_ptr<LiveParamServer<WrenchObserverConfig, WrenchObserverParams>> tuning_server_;
  ParticipantEventLog log_;
  std::string frame_;
  LockstepSubscriber odometry_sub_, imu_sub_, measured_sub_;  // lockstep topics (lockstep_topic.h)
  LockstepPublisher<geometry_msgs::WrenchStamped> estimate_pub_, untared_pub_;
  ros::Publisher bias_pub_;  // latched
  ros::ServiceServer tare_srv_, tare_force_srv_;
  geometry_msgs::WrenchStampedPtr answered_, answered_untared_;  // the last answer (republished t_k)
};

}  // namespace aerial_phri
