// The scripted hand (scripted_hand.h): scripts/haptic_hand.py in C++, operation for operation.
#include "scripted_hand.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace aerial_phri {
namespace batch {

namespace {

using Q = double[4];  // (x, y, z, w), haptic_hand.py's tuples

// haptic_hand.py qmul: the Hamilton product, its terms summed left to right as Python does.
void qmul(const double* a, const double* b, double* o) {
  const double ax = a[0], ay = a[1], az = a[2], aw = a[3];
  const double bx = b[0], by = b[1], bz = b[2], bw = b[3];
  o[0] = aw * bx + ax * bw + ay * bz - az * by;
  o[1] = aw * by - ax * bz + ay * bw + az * bx;
  o[2] = aw * bz + ax * by - ay * bx + az * bw;
  o[3] = aw * bw - ax * bx - ay * by - az * bz;
}

// haptic_hand.py rotate: q v q*.
Eigen::Vector3d rotate(const double* q, const Eigen::Vector3d& v) {
  const Q vq = {v.x(), v.y(), v.z(), 0.0};
  const Q qc = {-q[0], -q[1], -q[2], q[3]};
  Q t, r;
  qmul(q, vq, t);
  qmul(t, qc, r);
  return {r[0], r[1], r[2]};
}

// haptic_hand.py from_rpy: R = Rz(y) Ry(p) Rx(r) as (x, y, z, w).
void fromRpy(double r, double p, double y, double* o) {
  const double cr = std::cos(r / 2), sr = std::sin(r / 2), cp = std::cos(p / 2), sp = std::sin(p / 2),
               cy = std::cos(y / 2), sy = std::sin(y / 2);
  o[0] = sr * cp * cy - cr * sp * sy;
  o[1] = cr * sp * cy + sr * cp * sy;
  o[2] = cr * cp * sy - sr * sp * cy;
  o[3] = cr * cp * cy + sr * sp * sy;
}

[[noreturn]] void fail(const std::string& m) { throw std::runtime_error(m); }

Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) {
  if (!n) return Eigen::Vector3d::Zero();  // w.get("offset", [0, 0, 0])
  try {
    if (!n.IsSequence() || n.size() != 3) fail("");
    Eigen::Vector3d v(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
    if (!v.allFinite()) fail("");
    return v;
  } catch (const std::exception&) {
    fail(key + " must be 3 finite numbers");
  }
}

}  // namespace

HandScript loadHandScript(const std::string& file, const Eigen::Vector3d& handle_point_B) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    fail(file + ": " + e.what());
  }
  const YAML::Node s = root["hand_script"];
  if (!s || !s.IsMap()) fail(file + ": ~hand_script missing (the scripted hand needs it)");
  HandScript h;
  h.handle_point_B = handle_point_B;
  try {
    if (!s["grab_time"]) fail(file + ": ~hand_script/grab_time missing");
    h.grab_time = s["grab_time"].as<double>();
    if (s["release_time"]) h.release_time = s["release_time"].as<double>();
    const YAML::Node w = s["waypoints"];
    for (size_t i = 0; w && i < w.size(); ++i) {
      const std::string key = file + ": ~hand_script/waypoints[" + std::to_string(i) + "]";
      HandScript::Waypoint p;
      if (!w[i]["t"]) fail(key + "/t missing");
      p.t = w[i]["t"].as<double>();
      p.offset_W = vec3(w[i]["offset"], key + "/offset");
      p.rpy = vec3(w[i]["rpy"], key + "/rpy");
      if (i && p.t <= h.waypoints.back().t) fail(key + "/t must be after the previous waypoint's");
      h.waypoints.push_back(p);
    }
  } catch (const YAML::Exception& e) {
    fail(file + ": ~hand_script: " + e.what());
  }
  if (h.release_time <= h.grab_time) fail(file + ": ~hand_script/release_time must be after grab_time");
  return h;
}

void ScriptedHand::offset(double t, Eigen::Vector3d* off, Eigen::Vector3d* rpy) const {
  const auto& w = script_.waypoints;
  if (w.empty()) {
    off->setZero();
    rpy->setZero();
    return;
  }
  if (t <= w[0].t) {
    *off = w[0].offset_W;
    *rpy = w[0].rpy;
    return;
  }
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const double t0 = w[i].t, t1 = w[i + 1].t;
    if (t0 <= t && t <= t1) {
      const double s = 0.5 - 0.5 * std::cos(M_PI * (t - t0) / (t1 - t0));
      for (int j = 0; j < 3; ++j) {
        (*off)(j) = w[i].offset_W(j) + s * (w[i + 1].offset_W(j) - w[i].offset_W(j));
        (*rpy)(j) = w[i].rpy(j) + s * (w[i + 1].rpy(j) - w[i].rpy(j));
      }
      return;
    }
  }
  *off = w.back().offset_W;
  *rpy = w.back().rpy;
}

HandAnswer ScriptedHand::answer(int64_t t_ns, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W_B) {
  // rospy Time.to_sec(): float(secs) + float(nsecs) / 1e9.
  const int64_t secs = t_ns / 1000000000, nsecs = t_ns % 1000000000;
  const double t = static_cast<double>(secs) + static_cast<double>(nsecs) / 1e9;
  HandAnswer a;  // frame `none`, orientation w = 1
  if (grab_time_ <= t && t < script_.release_time) {
    if (!grabbed_) {
      const Q qb = {q_W_B.x(), q_W_B.y(), q_W_B.z(), q_W_B.w()};
      const Eigen::Vector3d r = rotate(qb, script_.handle_point_B);
      grab_p_W_ = Eigen::Vector3d(p_W.x() + r.x(), p_W.y() + r.y(), p_W.z() + r.z());
      for (int i = 0; i < 4; ++i) grab_q_[i] = qb[i];
      grabbed_ = true;
    }
    Eigen::Vector3d off, rpy;
    offset(t, &off, &rpy);
    a.holding = true;
    a.p_W = Eigen::Vector3d(grab_p_W_.x() + off.x(), grab_p_W_.y() + off.y(), grab_p_W_.z() + off.z());
    Q r, qh;
    fromRpy(rpy.x(), rpy.y(), rpy.z(), r);
    qmul(r, grab_q_, qh);  // rotation composed in world
    a.q_W = Eigen::Quaterniond(qh[3], qh[0], qh[1], qh[2]);
  } else if (t >= script_.release_time && grabbed_) {
    grabbed_ = false;
    grab_time_ = std::numeric_limits<double>::infinity();
  }
  return a;
}

}  // namespace batch
}  // namespace aerial_phri
