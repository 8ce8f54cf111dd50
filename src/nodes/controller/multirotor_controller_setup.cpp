// multirotor_controller: parameters, vehicle model, law, allocator and topics (the constructor).
#include "multirotor_controller.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <aerial_phri/AttitudeThrust.h>
#include <aerial_phri/RotorSpeeds.h>
#include <std_msgs/String.h>

#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/ros/vehicle_model_param.h"
#include "common/multirotor_controller_topics.h"

namespace aerial_phri {

namespace {

constexpr double kWatchdogRate = 50.0;  // Hz of ROS time: resolution of the blind failsafe

// "~<law>" as a nested map -> GainMap {"position/kp": {..}, ...}; throws naming the key.
void flattenGains(const XmlRpc::XmlRpcValue& v, const std::string& key, GainMap* out) {
  auto number = [&key](const XmlRpc::XmlRpcValue& x, const std::string& k) -> double {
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
  // --- parameters ---------------------------------------------------------------------------
  pnh.param<std::string>("law", params_.law, "");
  pnh.param("model_mass_scale", params_.model_mass_scale, params_.model_mass_scale);
  pnh.param("model_inertia_scale", params_.model_inertia_scale, params_.model_inertia_scale);
  pnh.param("stale_odometry_timeout", params_.stale_odometry_timeout,
            params_.stale_odometry_timeout);
  pnh.param("imu_timeout", params_.imu_timeout, params_.imu_timeout);
  pnh.param("reference_timeout", params_.reference_timeout, params_.reference_timeout);
  pnh.param("blind_thrust_fraction", params_.blind_thrust_fraction, params_.blind_thrust_fraction);
  pnh.param("blind_duration", params_.blind_duration, params_.blind_duration);
  pnh.param("descent_speed", params_.descent_speed, params_.descent_speed);
  pnh.param("touchdown_lag", params_.touchdown_lag, params_.touchdown_lag);
  pnh.param("warn_throttle_period", params_.warn_throttle_period, params_.warn_throttle_period);
  pnh.param("reference_lockstep", params_.reference_lockstep, params_.reference_lockstep);
  pnh.param("nominal_fallback", params_.nominal_fallback, params_.nominal_fallback);
  pnh.param("state_source", params_.state_source, params_.state_source);
  pnh.param("future_stamp_tolerance", params_.future_stamp_tolerance,
            params_.future_stamp_tolerance);
  pnh.param("clock_wait", params_.clock_wait, params_.clock_wait);
  pnh.param("future_clock_wait", params_.future_clock_wait, params_.future_clock_wait);
  pnh.param("max_state_step", params_.max_state_step, params_.max_state_step);
  pnh.param("time_jump_tolerance", params_.time_jump_tolerance, params_.time_jump_tolerance);
  pnh.param("world_frame", params_.world_frame, params_.world_frame);
  pnh.param("disturbance_feedback", params_.disturbance_feedback, params_.disturbance_feedback);
  if (pnh.hasParam("disturbance_feedback_cutoff"))
    throw std::runtime_error("`" + pnh.resolveName("disturbance_feedback_cutoff") + "` is now `" +
                             pnh.resolveName("disturbance_feedback_shaping/cutoff_hz") + "`");
  {  // ~disturbance_feedback_shaping/ (include/aerial_phri/control/disturbance_feedback.h)
    DisturbanceFeedbackParams& f = params_.disturbance_feedback_shaping;
    const std::string k = "disturbance_feedback_shaping/";
    pnh.param(k + "gain", f.gain, f.gain);
    pnh.param(k + "lead", f.lead, f.lead);
    pnh.param(k + "lag", f.lag, f.lag);
    pnh.param(k + "cutoff_hz", f.cutoff_hz, f.cutoff_hz);
    pnh.param(k + "persistence", f.persistence, f.persistence);
    pnh.param(k + "ramp", f.ramp, f.ramp);
    pnh.param(k + "deadband_force", f.deadband_force, f.deadband_force);
    pnh.param(k + "deadband_torque", f.deadband_torque, f.deadband_torque);
    const std::string e = f.validate(pnh.resolveName("disturbance_feedback_shaping") + "/");
    if (!e.empty()) throw std::runtime_error(e);
    feedback_ = DisturbanceFeedback(f);
  }
  pnh.param("estimate_timeout", params_.estimate_timeout, params_.estimate_timeout);
  pnh.param("estimate_lockstep", params_.estimate_lockstep, params_.estimate_lockstep);
  pnh.param("estimate_max_force", params_.estimate_max_force, params_.estimate_max_force);
  pnh.param("estimate_max_torque", params_.estimate_max_torque, params_.estimate_max_torque);
  pnh.param("publish_attitude_thrust", params_.publish_attitude_thrust,
            params_.publish_attitude_thrust);
  pnh.param("haptic", params_.haptic, params_.haptic);
  pnh.param("haptic_start", params_.haptic_start, params_.haptic_start);
  pnh.param("haptic_timeout", params_.haptic_timeout, params_.haptic_timeout);
  pnh.param("haptic_lockstep", params_.haptic_lockstep, params_.haptic_lockstep);
  pnh.param("haptic_release_force", params_.haptic_release_force, params_.haptic_release_force);
  pnh.param("haptic_release_filter", params_.haptic_release_filter, params_.haptic_release_filter);
  pnh.param("lockstep", params_.lockstep, params_.lockstep);
  pnh.param("max_state_age", params_.max_state_age, params_.max_state_age);
  pnh.param("future_state_tolerance", params_.future_state_tolerance, params_.future_state_tolerance);
  pnh.param("realtime_min_timeout", params_.realtime_min_timeout, params_.realtime_min_timeout);
  pnh.param("realtime_priority", params_.realtime_priority, params_.realtime_priority);
  pnh.param("lock_memory", params_.lock_memory, params_.lock_memory);
  LossOfControlParams& lc = params_.loss_of_control;
  pnh.param("loss_of_control/enabled", lc.enabled, lc.enabled);
  pnh.param("loss_of_control/max_tilt", lc.max_tilt, lc.max_tilt);
  pnh.param("loss_of_control/tilt_time", lc.tilt_time, lc.tilt_time);
  pnh.param("loss_of_control/max_rate", lc.max_rate, lc.max_rate);
  pnh.param("loss_of_control/rate_time", lc.rate_time, lc.rate_time);
  pnh.param("loss_of_control/impact_speed", lc.impact_speed, lc.impact_speed);
  pnh.param("loss_of_control/impact_window", lc.impact_window, lc.impact_window);
  pnh.param("loss_of_control/impact_altitude", lc.impact_altitude, lc.impact_altitude);
  pnh.param("loss_of_control/ground_z", lc.ground_z, lc.ground_z);
  pnh.param("loss_of_control/saturation_time", lc.saturation_time, lc.saturation_time);
  pnh.param("loss_of_control/runaway_distance", lc.runaway_distance, lc.runaway_distance);
  pnh.param("loss_of_control/runaway_time", lc.runaway_time, lc.runaway_time);
  GeofenceParams& gf = params_.geofence;
  pnh.param("geofence/enabled", gf.enabled, gf.enabled);
  pnh.param("geofence/margin", gf.margin, gf.margin);
  pnh.param("geofence/dwell", gf.dwell, gf.dwell);
  std::string error = params_.validate();
  if (!error.empty()) throw std::runtime_error(error);
  if (!params_.lockstep) {
    // Free-running: a 50 ms hiccup must not look like a lost stream (multirotor_controller.h).
    for (double* t : {&params_.stale_odometry_timeout, &params_.imu_timeout,
                      &params_.reference_timeout, &params_.estimate_timeout})
      *t = std::max(*t, params_.realtime_min_timeout);
    ROS_INFO("multirotor_controller: free-running (~lockstep false): states acted on as they "
             "arrive (stale above %.3f s of age, future beyond %.3f s ahead); timeouts odometry "
             "%.3f s, imu %.3f s, reference %.3f s, estimate %.3f s (>= ~realtime_min_timeout)",
             params_.max_state_age, params_.future_state_tolerance,
             params_.stale_odometry_timeout, params_.imu_timeout, params_.reference_timeout,
             params_.estimate_timeout);
  }
  if (!params_.state_source.empty() && params_.state_source[0] != '/')
    params_.state_source = "/" + params_.state_source;

  // --- reference envelope: ~reference_limits/... ------------------------------------------
  ReferenceLimitsParams lp;
  auto vector3 = [&pnh](const char* key, Eigen::Vector3d* v) {
    std::vector<double> xs;
    if (!pnh.getParam(std::string("reference_limits/") + key, xs)) return;
    if (xs.size() != 3)
      throw std::runtime_error("`" + pnh.resolveName(std::string("reference_limits/") + key) +
                               "` must be a list of 3 numbers (x, y, z in m, world), got " +
                               std::to_string(xs.size()));
    *v = Eigen::Vector3d(xs[0], xs[1], xs[2]);
  };
  vector3("workspace_min", &lp.workspace_min_W);
  vector3("workspace_max", &lp.workspace_max_W);
  pnh.param("reference_limits/max_speed", lp.max_speed, lp.max_speed);
  pnh.param("reference_limits/max_acceleration", lp.max_acceleration, lp.max_acceleration);
  pnh.param("reference_limits/max_tilt", lp.max_tilt, lp.max_tilt);
  error = lp.validate();
  if (!error.empty()) throw std::runtime_error(pnh.resolveName("") + "/" + error.substr(1));
  limits_.reset(new ReferenceLimits(lp));
  monitor_.reset(new LossOfControlMonitor(params_.loss_of_control));
  params_.geofence.workspace_min_W = lp.workspace_min_W;
  params_.geofence.workspace_max_W = lp.workspace_max_W;
  error = params_.geofence.validate();
  if (!error.empty()) throw std::runtime_error(pnh.resolveName("geofence") + ": " + error);
  geofence_.reset(new Geofence(params_.geofence));

  // --- vehicle model: the URDF only (~urdf path, else robot_description) --------------------
  const VehicleParams urdf_model = ros_conv::loadVehicleModelParam(nh, pnh);
  model_ = scaledModel(urdf_model, params_.model_mass_scale, params_.model_inertia_scale);

  // --- law and gains: ~<law>/... loaded from config/<vehicle>_<law>.yaml -------------------
  GainMap gains;
  XmlRpc::XmlRpcValue gain_tree;
  if (pnh.getParam(params_.law, gain_tree)) {
    flattenGains(gain_tree, "", &gains);
  } else {
    ROS_WARN("multirotor_controller: no gains under `%s`; using the law's defaults",
             pnh.resolveName(params_.law).c_str());
  }
  law_ = makeController(params_.law, model_, gains, &error);
  if (!law_) throw std::runtime_error("`" + pnh.resolveName(params_.law) + "`: " + error);
  allocator_.reset(new Allocator(model_));
  limits_->setFullyActuated(!law_->isUnderactuated());
  tuning_.reset(new ControllerLiveTuning(pnh, params_.law, *law_, limits_->params()));
  last_safe_command_ = Eigen::VectorXd::Zero(model_.n());
  answered_command_ = last_safe_command_;
  blind_command_ = last_safe_command_;

  // Absurd estimates: twice what all rotors at full speed produce (force; torque about the CoM).
  double f_max = 0.0, tau_max = 0.0;
  for (const Rotor& r : model_.rotors) {
    const double f = r.thrust(r.omega_max);
    f_max += f;
    tau_max += f * r.position_B.norm() + r.km * r.omega_max * r.omega_max;
  }
  estimate_max_force_ = params_.estimate_max_force > 0.0 ? params_.estimate_max_force : 2.0 * f_max;
  estimate_max_torque_ =
      params_.estimate_max_torque > 0.0 ? params_.estimate_max_torque : 2.0 * tau_max;

  std::string ns = nh_.getNamespace();
  while (!ns.empty() && ns[0] == '/') ns.erase(0, 1);
  base_frame_ = ns.empty() ? "base_link" : ns + "/base_link";

  const int64_t jump_ns = static_cast<int64_t>(std::llround(1e9 * params_.time_jump_tolerance));
  references_ = lockstep::StampedBuffer<TrajectoryPoint>(kReferenceDepth, jump_ns);
  nominals_ = lockstep::StampedBuffer<TrajectoryPoint>(kReferenceDepth, jump_ns);
  reference_in_.name = "reference";
  reference_in_.lockstep = params_.reference_lockstep;
  reference_in_.timeout = params_.reference_timeout;
  estimate_in_.name = "wrench/estimate";
  estimate_in_.lockstep = params_.disturbance_feedback && params_.estimate_lockstep;
  estimate_in_.timeout = params_.estimate_timeout;

  // --- topics and services ------------------------------------------------------------------
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  command_pub_ = LockstepPublisher<aerial_phri::RotorSpeeds>(nh_, topics::kMotorCommand, 10);
  if (params_.publish_attitude_thrust)
    attitude_pub_ = nh_.advertise<aerial_phri::AttitudeThrust>(topics::kAttitudeThrust, 10);
  status_pub_ = nh_.advertise<std_msgs::String>(topics::kControllerStatus, 1, true);
  state_pub_ = nh_.advertise<aerial_phri::ControllerStatus>(topics::kControllerState, 1, true);
  // The start-up status before any callback can run: a takeoff served while this constructor is
  // still running (a loaded machine) must not be overwritten by it afterwards.
  setMode(Mode::kDisarmed, "start-up");
  if (params_.lock_memory) applyMemoryLock();
  reference_sub_ = LockstepSubscriber::subscribe(
      nh_, topics::kReference, 10, &MultirotorController::onReference, this, hints);
  // The fallback listens to reference/nominal only where it is another topic than reference (with
  // the admittance in the loop; without it, flight.launch remaps one onto the other).
  if (params_.nominal_fallback &&
      nh_.resolveName(topics::kReference) != nh_.resolveName(topics::kReferenceNominal))
    nominal_sub_ = LockstepSubscriber::subscribe(
        nh_, topics::kReferenceNominal, 10, &MultirotorController::onNominal, this, hints);
  if (params_.disturbance_feedback)
    estimate_sub_ = LockstepSubscriber::subscribe(
        nh_, topics::kWrenchEstimate, 10, &MultirotorController::onEstimate, this, hints);
  imu_sub_ = LockstepSubscriber::subscribe(nh_, topics::kImu, 10, &MultirotorController::onImu, this, hints);
  odometry_sub_ = LockstepSubscriber::subscribe(
      nh_, topics::kOdometry, 10, &MultirotorController::onOdometry, this, hints);
  if (params_.haptic) setupHaptic(pnh);
  takeoff_srv_ = nh_.advertiseService(topics::kTakeoff, &MultirotorController::onTakeoff, this);
  land_srv_ = nh_.advertiseService(topics::kLand, &MultirotorController::onLand, this);
  watchdog_ = nh_.createTimer(ros::Duration(1.0 / kWatchdogRate), &MultirotorController::onWatchdog, this);
  ROS_INFO("multirotor_controller: law %s, %d rotors, model mass %.4f kg (x%.2f), inertia x%.2f",
           law_->name().c_str(), model_.n(), model_.mass, params_.model_mass_scale,
           params_.model_inertia_scale);
  if (params_.state_source.empty())
    ROS_INFO("multirotor_controller: `%s` is empty: odometry and imu from any publisher are "
             "accepted", pnh.resolveName("state_source").c_str());
  else
    ROS_INFO("multirotor_controller: states only from %s (`%s`)", params_.state_source.c_str(),
             pnh.resolveName("state_source").c_str());
  if (params_.disturbance_feedback)
    ROS_INFO("multirotor_controller: disturbance feedback from %s (timeout %.3f s, shaping: gain "
             "%.2f, lead-lag %.3f/%.3f s, low-pass %.1f Hz, persistence %.3f s over %.3f N / %.4f N m, "
             "ramp %.3f s; %s, absurd above %.2f N / %.3f N m)", estimate_sub_.getTopic().c_str(),
             params_.estimate_timeout, params_.disturbance_feedback_shaping.gain,
             params_.disturbance_feedback_shaping.lead, params_.disturbance_feedback_shaping.lag,
             params_.disturbance_feedback_shaping.cutoff_hz,
             params_.disturbance_feedback_shaping.persistence,
             params_.disturbance_feedback_shaping.deadband_force,
             params_.disturbance_feedback_shaping.deadband_torque,
             params_.disturbance_feedback_shaping.ramp,
             estimate_in_.lockstep ? "lockstep" : "not awaited", estimate_max_force_,
             estimate_max_torque_);
}

}  // namespace aerial_phri
