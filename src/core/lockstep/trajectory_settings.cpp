// The trajectory player's settings reader and envelope fit (trajectory_settings.h).
#include "aerial_phri/lockstep/trajectory_settings.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "aerial_phri/model/wrench_envelope.h"

namespace aerial_phri {
namespace lockstep {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// "`key` must be in [lo, hi], got v", or "" if v is in range.
std::string range(const char* key, double v, double lo, double hi, bool open_lo) {
  if (std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi) return "";
  return std::string("`") + key + "` must be in " + (open_lo ? "(" : "[") + num(lo) + ", " + num(hi) + "], got " +
         num(v);
}

}  // namespace

void failSetting(const ParamSource& src, const std::string& key, const std::string& what) {
  const std::string where = src.where();
  // A ROS namespace (RosParamSource: "/hex/trajectory") names the parameter in full, as the nodes
  // always have; YAML files ("/path/a.yaml + /path/b.yaml") name the file, then the key.
  const bool ros_namespace = !where.empty() && where[0] == '/' && where.find(' ') == std::string::npos &&
                             where.find(".yaml") == std::string::npos && where.find(".yml") == std::string::npos;
  if (ros_namespace)
    throw std::runtime_error("parameter `" + (where == "/" ? "" : where) + "/" + key + "` " + what);
  src.fail(key, what);
}

std::string TrajectorySettings::validate() const {
  for (const std::string& e :
       {range("future_stamp_tolerance", future_stamp_tolerance, 0.0, 1.0, false),
        range("clock_wait", clock_wait, 0.0, 5.0, false), range("future_clock_wait", future_clock_wait, 0.0, 1.0, false),
        range("max_state_step", max_state_step, 0.0, 1.0, true),
        range("time_jump_tolerance", time_jump_tolerance, 0.0, 100.0, true), envelope.validate()})
    if (!e.empty()) return e;
  return "";
}

TrajectorySettings readTrajectorySettings(const ParamSource& src) {
  TrajectorySettings s;
  src.get("timeline", &s.timeline);
  src.get("frame_id", &s.frame_id);
  src.get("urdf", &s.urdf);
  src.get("envelope_share", &s.envelope.share);
  src.get("envelope_stretch", &s.envelope.stretch);
  src.get("envelope_max_stretch", &s.envelope.max_stretch);
  src.get("state_source", &s.state_source);
  src.get("future_stamp_tolerance", &s.future_stamp_tolerance);
  src.get("clock_wait", &s.clock_wait);
  src.get("future_clock_wait", &s.future_clock_wait);
  src.get("max_state_step", &s.max_state_step);
  src.get("time_jump_tolerance", &s.time_jump_tolerance);
  const std::string bad = s.validate();  // "`key` must ..." -> the key named by its host
  if (!bad.empty()) {
    const size_t end = bad.find('`', 1);
    failSetting(src, bad.substr(1, end - 1), bad.substr(end + 2));
  }
  if (!s.state_source.empty() && s.state_source[0] != '/') s.state_source = "/" + s.state_source;
  return s;
}

Timeline fitTimelineToEnvelope(const Timeline& timeline, const VehicleParams* vehicle,
                               const EnvelopeStretchParams& params, ParticipantEvents* events,
                               EnvelopeFitReport* report) {
  EnvelopeFitReport local;
  EnvelopeFitReport& r = report ? *report : local;
  r = EnvelopeFitReport();
  const std::string invalid = params.validate();
  if (!invalid.empty()) throw std::runtime_error(invalid);
  if (!vehicle) {
    events->info("envelope", "trajectory: no vehicle description: the timeline is not checked against the rotor "
                             "envelope");
    return timeline;
  }
  const WrenchEnvelope envelope(*vehicle);
  if (!envelope.fullyActuated()) {
    events->info("envelope", "trajectory: `" + vehicle->name + "` is not fully actuated (its law tilts to move "
                             "and does not follow the reference attitude): the timeline is not checked against "
                             "the rotor envelope");
    return timeline;
  }
  std::vector<SegmentStretch> segments;
  const Timeline fitted = EnvelopeStretcher(envelope, params).fit(timeline, &segments);
  for (const SegmentStretch& s : segments) {
    const std::string line = s.describe(params.share);
    if (s.stretched) {
      ++r.stretched;
      r.lines.push_back(line);
      events->warn("envelope", "trajectory: envelope stretch: " + line, false);
    } else if (s.peak > params.share) {
      ++r.over;
      r.lines.push_back(line);
      // A timeline that keeps its timing on purpose says so in its file: no warning for that.
      if (params.stretch)
        events->info("envelope", "trajectory: envelope exceeded, kept (the timeline's envelope_stretch is false): " +
                                     line);
      else
        events->warn("envelope", "trajectory: envelope exceeded, not stretched (`envelope_stretch` is false): " +
                                     line, false);
    }
  }
  r.checked = true;
  r.segments = segments.size();
  char summary[160];
  std::snprintf(summary, sizeof(summary), " (share %.2f): %d stretched, %d over the share; end_time %.3f s",
                params.share, r.stretched, r.over, fitted.end_time);
  events->info("envelope", "trajectory: " + std::to_string(segments.size()) + " segments checked against `" +
                               vehicle->name + "`'s rotor envelope" + summary);
  return fitted;
}

}  // namespace lockstep
}  // namespace aerial_phri
