#include "controller_live_tuning.h"

#include <aerial_phri/ControllerCascadedPidConfig.h>
#include <aerial_phri/ControllerFeedbackLinearizationConfig.h>
#include <aerial_phri/ControllerGeometricConfig.h>
#include <aerial_phri/ControllerSuperTwistingConfig.h>

#include "aerial_phri/control/controller_factory.h"
#include "common/live_param_server.h"

namespace aerial_phri {

std::string ControllerLiveSettings::validate() const {
  const std::string e = checkControllerGains(law, gains);
  return e.empty() ? limits.validate() : e;
}

double* ControllerLiveSettings::member(const std::string& key, int index) {
  auto it = gains.find(key);
  if (it != gains.end()) return index >= 0 && index < static_cast<int>(it->second.size()) ? &it->second[index] : nullptr;
  if (index != 0) return nullptr;
  if (key == "max_speed") return &limits.max_speed;
  if (key == "max_acceleration") return &limits.max_acceleration;
  if (key == "max_tilt") return &limits.max_tilt;
  return nullptr;
}

namespace {

template <class Config>
std::shared_ptr<void> makeServer(ros::NodeHandle pnh, LiveTuning<ControllerLiveSettings>* t, std::mutex* m) {
  return std::make_shared<LiveParamServer<Config, ControllerLiveSettings>>(pnh, t, m, "multirotor_controller");
}

}  // namespace

ControllerLiveTuning::ControllerLiveTuning(ros::NodeHandle pnh, const std::string& law_name,
                                           const WrenchController& law, const ReferenceLimitsParams& limits) {
  ControllerLiveSettings s;
  s.law = law_name;
  s.gains = controllerGains(law);
  s.limits = limits;
  tuning_.reset(new LiveTuning<ControllerLiveSettings>(
      {law_name, "reference_limits"}, s,
      [](ControllerLiveSettings& x, const std::string& key, int index) { return x.member(key, index); }));
  if (law_name == CascadedPidGains::kLaw)
    server_ = makeServer<ControllerCascadedPidConfig>(pnh, tuning_.get(), &mutex_);
  else if (law_name == GeometricGains::kLaw)
    server_ = makeServer<ControllerGeometricConfig>(pnh, tuning_.get(), &mutex_);
  else if (law_name == FeedbackLinearizationGains::kLaw)
    server_ = makeServer<ControllerFeedbackLinearizationConfig>(pnh, tuning_.get(), &mutex_);
  else if (law_name == SuperTwistingGains::kLaw)
    server_ = makeServer<ControllerSuperTwistingConfig>(pnh, tuning_.get(), &mutex_);
}

ControllerLiveTuning::~ControllerLiveTuning() { server_.reset(); }

void ControllerLiveTuning::applyDue(const ros::Time& stamp, WrenchController* law, ReferenceLimits* limits) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string note;
  if (!tuning_->takeDue(static_cast<int64_t>(stamp.toNSec()), &note)) return;
  const ControllerLiveSettings& s = tuning_->current();
  std::string error = setControllerGains(law, s.gains);
  if (error.empty()) error = limits->setParams(s.limits);
  if (error.empty())
    ROS_INFO("multirotor_controller: live change applied at t = %.3f s: %s", stamp.toSec(), note.c_str());
  else  // validated on request: cannot happen
    ROS_ERROR("multirotor_controller: live change not applied at t = %.3f s: %s", stamp.toSec(), error.c_str());
}

}  // namespace aerial_phri
