// multirotor_controller: parameters -> settings, vehicle model, the participant, topics (the constructor).
#include "multirotor_controller.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <aerial_phri/AttitudeThrust.h>
#include <aerial_phri/ControllerStatus.h>
#include <std_msgs/String.h>

#include "aerial_phri/ros/ros_param_source.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {

constexpr double kWatchdogRate = 50.0;  // Hz of ROS time: resolution of the blind failsafe

// "~<law>" as a nested map -> GainMap {"position/kp": {..}, ...}; throws naming the key.
void flattenGains(const XmlRpc::XmlRpcValue& v, const std::string& key, GainMap* out) {
  auto number = [](const XmlRpc::XmlRpcValue& x, const std::string& k) -> double {
    if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(x);
    if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(x);
    throw std::runtime_error("gain `" + k + "` must be a number or a list of numbers");
  };
  if (v.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto it = v.begin(); it != v.end(); ++it)
      flattenGains(it->second, key.empty() ? it->first : key + "/" + it->first, out);
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    std::vector<double> values;
    for (int i = 0; i < v.size(); ++i) values.push_back(number(v[i], key + "[" + std::to_string(i) + "]"));
    (*out)[key] = values;
  } else {
    (*out)[key] = {number(v, key)};
  }
}

}  // namespace

MultirotorController::MultirotorController(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  // --- settings: the behaviour's through the shared reader, the transport's here -------------
  const RosParamSource params(pnh);
  params_ = MultirotorControllerParams::read(params);
  lockstep::ControllerSettings settings = lockstep::readControllerSettings(params);
  if (!params_.lockstep) {
    // Free-running: a 50 ms hiccup must not look like a lost stream (multirotor_controller.h).
    for (double* t : {&settings.stale_odometry_timeout, &settings.imu_timeout, &settings.reference_timeout,
                      &settings.estimate_timeout})
      *t = std::max(*t, params_.realtime_min_timeout);
    ROS_INFO("multirotor_controller: free-running (~lockstep false): states acted on as they arrive (stale above "
             "%.3f s of age, future beyond %.3f s ahead); timeouts odometry %.3f s, imu %.3f s, reference %.3f s, "
             "estimate %.3f s (>= ~realtime_min_timeout)", params_.max_state_age, params_.future_state_tolerance,
             settings.stale_odometry_timeout, settings.imu_timeout, settings.reference_timeout,
             settings.estimate_timeout);
  }

  // --- the vehicle (the URDF only: ~urdf path, else robot_description) and the law's gains ----
  const VehicleParams urdf_model = ros_conv::loadVehicleModelParam(nh, pnh);
  GainMap gains;
  XmlRpc::XmlRpcValue gain_tree;
  if (pnh.getParam(settings.law, gain_tree))
    flattenGains(gain_tree, "", &gains);
  else
    ROS_WARN("multirotor_controller: no gains under `%s`; using the law's defaults",
             pnh.resolveName(settings.law).c_str());
  try {
    core_.reset(new Participant(urdf_model, gains, settings));
  } catch (const std::exception& e) {
    throw std::runtime_error(pnh.resolveName("") + ": " + e.what());
  }
  const lockstep::ControllerSettings& s = core_->settings();
  core_->setClockWentBack([this](int64_t newest_ns) {
    ros::Time t;
    t.fromNSec(static_cast<uint64_t>(newest_ns));
    return clockWentBackFrom(t);
  });
  tuning_.reset(new ControllerLiveTuning(pnh, s.law, core_->law(), core_->limits().params()));
  core_->setStepHook([this](int64_t stamp_ns) {  // live changes at the period boundary
    ros::Time t;
    t.fromNSec(static_cast<uint64_t>(stamp_ns));
    tuning_->applyDue(t, core_->mutableLaw(), core_->mutableLimits());
  });
  answered_command_ = Eigen::VectorXd::Zero(core_->model().n());
  std::string vehicle_ns = nh_.getNamespace();
  while (!vehicle_ns.empty() && vehicle_ns[0] == '/') vehicle_ns.erase(0, 1);
  base_frame_ = vehicle_ns.empty() ? "base_link" : vehicle_ns + "/base_link";
  reference_in_.name = "reference";
  reference_in_.lockstep = params_.reference_lockstep;
  reference_in_.timeout = s.reference_timeout;
  estimate_in_.name = "wrench/estimate";
  estimate_in_.lockstep = s.disturbance_feedback && params_.estimate_lockstep;
  estimate_in_.timeout = s.estimate_timeout;

  // --- topics and services ------------------------------------------------------------------
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  command_pub_ = LockstepPublisher<aerial_phri::RotorSpeeds>(nh_, topics::kMotorCommand, 10);
  if (params_.publish_attitude_thrust)
    attitude_pub_ = nh_.advertise<aerial_phri::AttitudeThrust>(topics::kAttitudeThrust, 10);
  status_pub_ = nh_.advertise<std_msgs::String>(topics::kControllerStatus, 1, true);
  state_pub_ = nh_.advertise<aerial_phri::ControllerStatus>(topics::kControllerState, 1, true);
  // The start-up status before any callback can run: a takeoff served while this constructor is
  // still running (a loaded machine) must not be overwritten by it afterwards.
  flush();
  if (params_.lock_memory) applyMemoryLock();
  reference_sub_ = LockstepSubscriber::subscribe(nh_, topics::kReference, 10, &MultirotorController::onReference,
                                                 this, hints);
  // The fallback listens to reference/nominal only where it is another topic than reference (with
  // the admittance in the loop; without it, flight.launch remaps one onto the other).
  if (s.nominal_fallback && nh_.resolveName(topics::kReference) != nh_.resolveName(topics::kReferenceNominal))
    nominal_sub_ = LockstepSubscriber::subscribe(nh_, topics::kReferenceNominal, 10, &MultirotorController::onNominal,
                                                 this, hints);
  if (s.disturbance_feedback)
    estimate_sub_ = LockstepSubscriber::subscribe(nh_, topics::kWrenchEstimate, 10, &MultirotorController::onEstimate,
                                                  this, hints);
  imu_sub_ = LockstepSubscriber::subscribe(nh_, topics::kImu, 10, &MultirotorController::onImu, this, hints);
  odometry_sub_ =
      LockstepSubscriber::subscribe(nh_, topics::kOdometry, 10, &MultirotorController::onOdometry, this, hints);
  if (s.haptic.enabled) setupHaptic(pnh);
  takeoff_srv_ = nh_.advertiseService(topics::kTakeoff, &MultirotorController::onTakeoff, this);
  land_srv_ = nh_.advertiseService(topics::kLand, &MultirotorController::onLand, this);
  watchdog_ = nh_.createTimer(ros::Duration(1.0 / kWatchdogRate), &MultirotorController::onWatchdog, this);
  ROS_INFO("multirotor_controller: law %s, %d rotors, model mass %.4f kg (x%.2f), inertia x%.2f",
           core_->law().name().c_str(), core_->model().n(), core_->model().mass, s.model_mass_scale,
           s.model_inertia_scale);
  if (params_.state_source.empty())
    ROS_INFO("multirotor_controller: `%s` is empty: odometry and imu from any publisher are accepted",
             pnh.resolveName("state_source").c_str());
  else
    ROS_INFO("multirotor_controller: states only from %s (`%s`)", params_.state_source.c_str(),
             pnh.resolveName("state_source").c_str());
  if (s.disturbance_feedback) {
    const DisturbanceFeedbackParams& f = s.disturbance_feedback_shaping;
    ROS_INFO("multirotor_controller: disturbance feedback from %s (timeout %.3f s, shaping: gain %.2f, lead-lag "
             "%.3f/%.3f s, low-pass %.1f Hz, persistence %.3f s over %.3f N / %.4f N m, ramp %.3f s; %s, absurd above "
             "%.2f N / %.3f N m)", estimate_sub_.getTopic().c_str(), s.estimate_timeout, f.gain, f.lead, f.lag,
             f.cutoff_hz, f.persistence, f.deadband_force, f.deadband_torque, f.ramp,
             estimate_in_.lockstep ? "lockstep" : "not awaited", core_->estimateMaxForce(), core_->estimateMaxTorque());
  }
}

}  // namespace aerial_phri
