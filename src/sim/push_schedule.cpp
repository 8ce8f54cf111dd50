#include "aerial_phri/sim/push_schedule.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "aerial_phri/model/controllability.h"
#include "aerial_phri/model/model_error.h"

namespace aerial_phri {
namespace sim {

namespace {
std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}
bool positive(double x) { return x > 0.0 && std::isfinite(x); }
}  // namespace

std::string PushLimits::validate() const {
  if (!positive(max_force)) return "push/max_force must be > 0 N";
  if (!positive(max_torque)) return "push/max_torque must be > 0 N m";
  if (!positive(max_point)) return "push/max_point must be > 0 m";
  if (!positive(max_duration)) return "push/max_duration must be > 0 s";
  if (!(contact_stroke >= 0.0) || !std::isfinite(contact_stroke)) return "push/contact_stroke must be >= 0 m (0 = unbounded)";
  return "";
}

std::string PushLimits::check(const Push& p, double duration_s, const std::string& prefix) const {
  if (!p.force.allFinite()) return "force is not finite";
  if (!p.torque.allFinite()) return "torque is not finite";
  if (!p.point_B.allFinite()) return "point is not finite";
  if (!std::isfinite(duration_s) || duration_s < 0.0) return "duration must be finite and >= 0";
  const double f = p.force.norm(), c = p.torque.norm(), r = p.point_B.norm();
  if (f > max_force) return "|force| " + num(f) + " N exceeds " + prefix + "max_force " + num(max_force) + " N";
  if (c > max_torque) return "|torque| " + num(c) + " N m exceeds " + prefix + "max_torque " + num(max_torque) + " N m";
  if (r > max_point) return "|point| " + num(r) + " m exceeds " + prefix + "max_point " + num(max_point) + " m";
  if (duration_s > max_duration) return "duration " + num(duration_s) + " s exceeds " + prefix + "max_duration " + num(max_duration) + " s";
  return "";
}

std::string PushLimitRatios::validate() const {
  if (!positive(force_per_weight)) return "push/max_force_per_weight must be > 0";
  if (!positive(torque_per_authority)) return "push/max_torque_per_authority must be > 0";
  return "";
}

PushLimits pushLimitsForVehicle(const VehicleParams& vehicle, const PushLimitRatios& ratios, PushLimits base) {
  // The weight at standard gravity: the limit describes the vehicle, not the world it is in.
  base.max_force = ratios.force_per_weight * vehicle.mass * kGravity;
  const std::array<AxisRange, 6> env = hoverWrenchEnvelope(vehicle, kGravity);
  double authority = 0.0;
  for (int i = 3; i < 6; ++i)
    if (env[i].feasible) authority = std::max({authority, std::abs(env[i].min), std::abs(env[i].max)});
  if (!(authority > 0.0)) throw ModelError("push limits: the vehicle has no torque authority at hover");
  base.max_torque = ratios.torque_per_authority * authority;
  return base;
}

void PushSchedule::add(const Push& push, const std::string& source) {
  std::vector<Entry>& list = sources_[source];
  // upper_bound: a push with the same start as an earlier one comes after it (replaces it).
  auto it = std::upper_bound(list.begin(), list.end(), push.start_ns,
                             [](int64_t t, const Entry& e) { return t < e.push.start_ns; });
  Entry e;
  e.push = push;
  list.insert(it, e);
}

bool PushSchedule::letGo(const std::string& source, int64_t t_ns) {
  const auto it = sources_.find(source);
  if (it == sources_.end()) return false;
  std::vector<Entry>& list = it->second;
  const Entry* current = inForce(list, t_ns);
  bool released = false;
  for (Entry& e : list) {
    if (e.push.duration_ns != 0 || e.push.isZero() || e.beyond_stroke) continue;  // not held
    // Only the push in force now or one still to come was holding anything; an earlier held push
    // that a later one replaced is history (wrenchAt drops it).
    if (&e == current || e.push.start_ns > t_ns) released = true;
    if (e.push.start_ns < t_ns) {
      e.push.duration_ns = t_ns - e.push.start_ns;  // > 0: it ends at t_ns
    } else {
      // Not started yet: it becomes a release at its start, so it still ends what it would have
      // replaced there (erasing it would bring an earlier timed push of the source back).
      e.push.force.setZero();
      e.push.torque.setZero();
    }
  }
  return released;
}

const PushSchedule::Entry* PushSchedule::inForce(const std::vector<Entry>& list, int64_t t_ns) {
  const Entry* current = nullptr;
  for (const Entry& e : list) {
    if (e.push.start_ns > t_ns) break;
    current = &e;
  }
  if (current == nullptr) return nullptr;
  const Push& p = current->push;
  if (p.duration_ns > 0 && t_ns >= p.start_ns + p.duration_ns) return nullptr;
  return current;
}

const Push* PushSchedule::activeAt(int64_t t_ns, const std::string& source) const {
  const auto it = sources_.find(source);
  if (it == sources_.end()) return nullptr;
  const Entry* e = inForce(it->second, t_ns);
  return e == nullptr || e->beyond_stroke ? nullptr : &e->push;
}

size_t PushSchedule::size() const {
  size_t n = 0;
  for (const auto& s : sources_) n += s.second.size();
  return n;
}

std::vector<PushEvent> PushSchedule::takeEvents() {
  std::vector<PushEvent> out;
  out.swap(events_);
  return out;
}

BodyWrench PushSchedule::wrenchAt(int64_t t_ns, const Eigen::Matrix3d& R_W_B, const Eigen::Vector3d& p_W) {
  BodyWrench total;
  for (auto& src : sources_) {
    std::vector<Entry>& list = src.second;
    // The latest push of this source that has started; the ones before it are replaced.
    size_t last = 0;
    bool any = false;
    for (size_t i = 0; i < list.size() && list[i].push.start_ns <= t_ns; ++i) {
      last = i;
      any = true;
    }
    if (!any) continue;
    Entry& e = list[last];
    if (!e.anchored && !e.push.isZero() && last > 0) {
      // Replacing a push of the same source that is still in contact: the same hand pushing on,
      // so the contact keeps its anchor.
      const Entry& prev = list[last - 1];
      const bool prev_in_contact = prev.anchored && !prev.beyond_stroke && !prev.push.isZero() &&
                                   (prev.push.duration_ns == 0 || e.push.start_ns < prev.push.start_ns + prev.push.duration_ns);
      if (prev_in_contact) {
        e.anchored = true;
        e.anchor_W = prev.anchor_W;
      }
    }
    if (last > 0) list.erase(list.begin(), list.begin() + last);
    Entry& cur = list.front();
    const Push& p = cur.push;
    if (cur.beyond_stroke || (p.duration_ns > 0 && t_ns >= p.start_ns + p.duration_ns) || p.isZero()) continue;
    if (!cur.anchored) {
      cur.anchored = true;
      cur.anchor_W = p_W;
    }
    // The stroke is measured along the push: a hand follows what slides past it (a vehicle that
    // lands or drifts sideways under a held push keeps being pushed) but cannot keep up with one
    // that escapes along the push (a runaway). A couple alone has no direction: the whole distance.
    const Eigen::Vector3d force_W = p.world_frame ? p.force : Eigen::Vector3d(R_W_B * p.force);
    const Eigen::Vector3d moved_W = p_W - cur.anchor_W;
    const double f = force_W.norm();
    const double d = f > 0.0 ? moved_W.dot(force_W) / f : moved_W.norm();
    if (stroke_ > 0.0 && d > stroke_) {
      cur.beyond_stroke = true;
      PushEvent ev;
      ev.kind = PushEvent::kBeyondStroke;
      ev.source = src.first;
      ev.start_ns = p.start_ns;
      ev.t_ns = t_ns;
      ev.distance = d;
      ev.stroke = stroke_;
      events_.push_back(ev);
      continue;
    }
    const Eigen::Vector3d f_B = p.world_frame ? Eigen::Vector3d(R_W_B.transpose() * p.force) : p.force;
    const Eigen::Vector3d c_B = p.world_frame ? Eigen::Vector3d(R_W_B.transpose() * p.torque) : p.torque;
    total += BodyWrench::atPoint(f_B, p.point_B, c_B);
  }
  return total;
}

}  // namespace sim
}  // namespace aerial_phri
