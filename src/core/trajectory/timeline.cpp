#include "aerial_phri/trajectory/timeline.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace aerial_phri {

namespace {

std::string fmt(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

std::string eventKey(size_t i, const char* key) {
  return "events[" + std::to_string(i) + "]." + key;
}

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

double segmentEnd(const TimelineEvent& e, bool attitude, double attitude_step) {
  return e.t + (attitude && e.duration <= 0.0 ? attitude_step : e.duration);
}

// --- YAML helpers: every error names the key path -----------------------------------------
double readDouble(const YAML::Node& node, const std::string& key) {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    throw TimelineError("`" + key + "` must be a number");
  }
}

Eigen::Vector3d readVector3(const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() != 3)
    throw TimelineError("`" + key + "` must be a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v(i) = readDouble(node[i], key + "[" + std::to_string(i) + "]");
  return v;
}

void rejectUnknownKeys(const YAML::Node& map, const std::set<std::string>& known,
                       const std::string& where) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k)) throw TimelineError("unknown key `" + where + k + "`");
  }
}

}  // namespace

double Timeline::lastSegmentEnd() const {
  double end = 0.0;
  for (const TimelineEvent& e : events) {
    if (e.has_position) end = std::max(end, segmentEnd(e, false, attitude_step_duration));
    if (e.has_attitude) end = std::max(end, segmentEnd(e, true, attitude_step_duration));
    end = std::max(end, e.t);
  }
  return end;
}

std::string Timeline::validate() const {
  if (!std::isfinite(end_time) || end_time <= 0.0)
    return "`end_time` must be finite and > 0, got " + fmt(end_time);
  if (!std::isfinite(attitude_step_duration) || attitude_step_duration <= 0.0 ||
      attitude_step_duration > kMaxAttitudeStepDuration)
    return "`attitude_step_duration` must be in (0, " + fmt(kMaxAttitudeStepDuration) +
           "] s, got " + fmt(attitude_step_duration);
  if (!finite3(start_position_W)) return "`start.position` is not finite";
  if (!finite3(start_rpy)) return "`start.rpy` is not finite";
  if (std::abs(start_rpy(1)) >= M_PI / 2) return "`start.rpy[1]` (pitch) must be in (-pi/2, pi/2)";

  double last_position_end = -1.0, last_attitude_end = -1.0;
  for (size_t i = 0; i < events.size(); ++i) {
    const TimelineEvent& e = events[i];
    if (!std::isfinite(e.t)) return "`" + eventKey(i, "t") + "` is not finite";
    if (e.t < 0.0) return "`" + eventKey(i, "t") + "` must be >= 0, got " + fmt(e.t);
    if (i > 0 && e.t < events[i - 1].t)
      return "`" + eventKey(i, "t") + "` = " + fmt(e.t) + " is before `" + eventKey(i - 1, "t") +
             "` = " + fmt(events[i - 1].t) + " (times must be non-decreasing)";
    if (!std::isfinite(e.duration)) return "`" + eventKey(i, "duration") + "` is not finite";
    if (e.duration < 0.0)
      return "`" + eventKey(i, "duration") + "` must be >= 0, got " + fmt(e.duration);
    if (e.has_position && !finite3(e.position_W))
      return "`" + eventKey(i, "position") + "` is not finite";
    if (e.has_attitude && !finite3(e.rpy)) return "`" + eventKey(i, "rpy") + "` is not finite";
    if (e.has_attitude && std::abs(e.rpy(1)) >= M_PI / 2)
      return "`" + eventKey(i, "rpy") + "[1]` (pitch) must be in (-pi/2, pi/2), got " +
             fmt(e.rpy(1));
    if (!e.has_position && !e.has_attitude && e.action == TimelineAction::kNone)
      return "`events[" + std::to_string(i) + "]` has no position, rpy or action";
    if (e.has_position) {
      if (e.t < last_position_end)
        return "`" + eventKey(i, "t") + "` = " + fmt(e.t) +
               " starts a position segment before the previous one ends at " +
               fmt(last_position_end);
      last_position_end = segmentEnd(e, false, attitude_step_duration);
    }
    if (e.has_attitude) {
      if (e.t < last_attitude_end)
        return "`" + eventKey(i, "t") + "` = " + fmt(e.t) +
               " starts an attitude segment before the previous one ends at " +
               fmt(last_attitude_end);
      last_attitude_end = segmentEnd(e, true, attitude_step_duration);
    }
  }
  if (lastSegmentEnd() > end_time)
    return "`end_time` = " + fmt(end_time) + " is before the last event ends at " +
           fmt(lastSegmentEnd());
  return "";
}

Timeline parseTimelineYaml(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw TimelineError(std::string("timeline is not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) throw TimelineError("timeline must be a YAML map");
  rejectUnknownKeys(root, {"name", "vehicle", "end_time", "attitude_step_duration", "start",
                           "events", "envelope_stretch"}, "");
  Timeline tl;
  if (root["name"]) tl.name = root["name"].as<std::string>();
  if (root["vehicle"]) tl.vehicle = root["vehicle"].as<std::string>();
  if (!root["end_time"]) throw TimelineError("`end_time` is missing");
  tl.end_time = readDouble(root["end_time"], "end_time");
  if (root["attitude_step_duration"])
    tl.attitude_step_duration = readDouble(root["attitude_step_duration"], "attitude_step_duration");
  if (root["envelope_stretch"]) {
    try {
      tl.envelope_stretch = root["envelope_stretch"].as<bool>();
    } catch (const YAML::Exception&) {
      throw TimelineError("`envelope_stretch` must be true or false");
    }
  }
  if (const YAML::Node start = root["start"]) {
    if (!start.IsMap()) throw TimelineError("`start` must be a map");
    rejectUnknownKeys(start, {"position", "rpy", "from_odometry"}, "start.");
    if (start["position"]) tl.start_position_W = readVector3(start["position"], "start.position");
    if (start["rpy"]) tl.start_rpy = readVector3(start["rpy"], "start.rpy");
    if (start["from_odometry"]) {
      try {
        tl.start_from_odometry = start["from_odometry"].as<bool>();
      } catch (const YAML::Exception&) {
        throw TimelineError("`start.from_odometry` must be true or false");
      }
    }
  }
  const YAML::Node events = root["events"];
  if (!events || !events.IsSequence()) throw TimelineError("`events` must be a list");
  for (size_t i = 0; i < events.size(); ++i) {
    const YAML::Node ev = events[i];
    const std::string where = "events[" + std::to_string(i) + "].";
    if (!ev.IsMap()) throw TimelineError("`events[" + std::to_string(i) + "]` must be a map");
    rejectUnknownKeys(ev, {"t", "duration", "position", "rpy", "action", "name"}, where);
    TimelineEvent e;
    if (!ev["t"]) throw TimelineError("`" + where + "t` is missing");
    e.t = readDouble(ev["t"], where + "t");
    if (ev["name"]) e.name = ev["name"].as<std::string>();
    if (ev["duration"]) e.duration = readDouble(ev["duration"], where + "duration");
    if (ev["position"]) {
      e.has_position = true;
      e.position_W = readVector3(ev["position"], where + "position");
    }
    if (ev["rpy"]) {
      e.has_attitude = true;
      e.rpy = readVector3(ev["rpy"], where + "rpy");
    }
    if (ev["action"]) {
      const std::string a = ev["action"].as<std::string>();
      if (a == "takeoff") e.action = TimelineAction::kTakeoff;
      else if (a == "land") e.action = TimelineAction::kLand;
      else throw TimelineError("`" + where + "action` must be takeoff or land, got `" + a + "`");
    }
    tl.events.push_back(e);
  }
  const std::string error = tl.validate();
  if (!error.empty()) throw TimelineError(error);
  return tl;
}

Timeline loadTimelineFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TimelineError("cannot read timeline file `" + path + "`");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parseTimelineYaml(ss.str());
  } catch (const TimelineError& e) {
    throw TimelineError(path + ": " + e.what());
  }
}

}  // namespace aerial_phri
