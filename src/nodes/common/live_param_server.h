#pragma once
/**
 * @file live_param_server.h
 * @brief The dynamic_reconfigure protocol for a node's LiveTuning (include/aerial_phri/common/
 *        live_tuning.h, docs/live_tuning.md): `~set_parameters` (dynamic_reconfigure/Reconfigure),
 *        `~parameter_descriptions` and `~parameter_updates` (latched), so `rosrun
 *        dynamic_reconfigure dynparam set /hex/admittance K_x 20` and rqt_reconfigure work. The
 *        description is the one generated from cfg/<Node>.cfg (ConfigType).
 *
 * Why not dynamic_reconfigure::Server: it clamps every request to the .cfg's [min, max] before
 * the callback sees it, so K_x = -5 would silently become 0 and be applied; here a value the
 * validation refuses is refused with its name and number, the old one is kept, and the reply and
 * `~parameter_updates` show the old value. It also never writes the values to the parameter
 * server (the YAML stays the start-up source) and never applies a change at once: the owner
 * applies queued changes at a period boundary (LiveTuning::takeDue).
 *
 * `apply_at` (double, sim s, in every .cfg): per request, 0 = the next period.
 */
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>

#include "aerial_phri/common/live_tuning.h"

namespace aerial_phri {

template <class ConfigType, class Settings>
class LiveParamServer {
 public:
  /// pnh: the node's private handle (`~set_parameters`, ...); tuning and mutex: the owner's
  /// (the owner holds mutex while it calls takeDue); who: for messages, e.g. "admittance /hex".
  LiveParamServer(ros::NodeHandle pnh, LiveTuning<Settings>* tuning, std::mutex* mutex, std::string who)
      : tuning_(tuning), mutex_(mutex), who_(std::move(who)) {
    descriptions_pub_ = pnh.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions", 1, true);
    updates_pub_ = pnh.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true);
    descriptions_pub_.publish(ConfigType::__getDescriptionMessage__());
    {
      std::lock_guard<std::mutex> lock(*mutex_);
      updates_pub_.publish(configMsg());
    }
    service_ = pnh.advertiseService("set_parameters", &LiveParamServer::onSet, this);
  }

  /// Republishes `~parameter_updates` after the owner queued a change itself (e.g. the
  /// admittance's ~compliant service); the caller holds the owner's mutex.
  void publishUpdate() { updates_pub_.publish(configMsg()); }

 private:
  // The current latest() values in the generated layout (groups, every parameter).
  dynamic_reconfigure::Config configMsg() const {
    dynamic_reconfigure::Config msg;
    ConfigType::__getDefault__().__toMessage__(msg);
    for (auto& d : msg.doubles) {
      if (d.name == "apply_at") d.value = last_apply_at_s_;
      else d.value = tuning_->value(d.name);
    }
    for (auto& b : msg.bools) b.value = tuning_->flag(b.name);
    return msg;
  }

  bool onSet(dynamic_reconfigure::Reconfigure::Request& req, dynamic_reconfigure::Reconfigure::Response& res) {
    std::lock_guard<std::mutex> lock(*mutex_);
    std::map<std::string, double> numbers;
    std::map<std::string, bool> flags;
    double apply_at = 0.0;
    std::string error;
    for (const auto& d : req.config.doubles) {
      if (d.name == "apply_at") apply_at = d.value;
      else numbers[d.name] = d.value;
    }
    for (const auto& b : req.config.bools) flags[b.name] = b.value;
    for (const auto& i : req.config.ints) error = "`" + i.name + "` is not a live parameter (integer)";
    for (const auto& s : req.config.strs) error = "`" + s.name + "` is not a live parameter (string)";
    if (error.empty() && (!std::isfinite(apply_at) || apply_at < 0.0 || apply_at > 1e9))
      error = "`apply_at` must be in [0, 1e9] s of sim time, got " + std::to_string(apply_at);
    if (error.empty() && numbers.empty() && flags.empty() && !req.config.doubles.empty()) {
      // apply_at alone: nothing to change.
    } else if (error.empty()) {
      const auto r = tuning_->request(numbers, flags, static_cast<int64_t>(std::llround(apply_at * 1e9)));
      if (r.accepted) {
        last_apply_at_s_ = apply_at;
        ROS_INFO("%s: dynamic_reconfigure: %s", who_.c_str(), r.message.c_str());
      } else {
        error = r.message;
      }
    }
    if (!error.empty()) ROS_WARN("%s: dynamic_reconfigure: %s", who_.c_str(), error.c_str());
    res.config = configMsg();
    updates_pub_.publish(res.config);
    return true;
  }

  LiveTuning<Settings>* tuning_;
  std::mutex* mutex_;
  std::string who_;
  double last_apply_at_s_ = 0.0;
  ros::Publisher descriptions_pub_, updates_pub_;
  ros::ServiceServer service_;
};

}  // namespace aerial_phri
