// VirtualEnvironmentParticipant: the virtual environment server's lockstep rules
// (virtual_environment_participant.h).
#include "aerial_phri/lockstep/virtual_environment_participant.h"

#include <cstdio>

#include <Eigen/Geometry>

#include "aerial_phri/lockstep/stamp.h"

namespace aerial_phri {
namespace lockstep {

VirtualEnvironmentParticipant::VirtualEnvironmentParticipant(const VirtualEnvironmentSettings& settings)
    : settings_(settings), env_(new VirtualEnvironment(settings.environment)) {}

bool VirtualEnvironmentParticipant::handledByStamp(int64_t stamp, VirtualEnvironmentAnswer* out, bool* done) {
  if (have_answer_ && stamp == answered_stamp_ns_) {  // republished state: the same answer again
    *out = answered_;
    out->repeated = true;
    *done = true;
    return true;
  }
  if (have_answer_ && stamp < answered_stamp_ns_) {  // old (the controller handles time jumps)
    *done = false;
    return true;
  }
  return false;
}

void VirtualEnvironmentParticipant::finish(int64_t stamp, const Eigen::Vector3d& force_W,
                                           const Eigen::Vector3d& torque_W, VirtualEnvironmentAnswer* out) {
  answered_.force_W = force_W;
  answered_.torque_W = torque_W;
  answered_.repeated = false;
  have_answer_ = true;
  answered_stamp_ns_ = stamp;
  *out = answered_;
}

void VirtualEnvironmentParticipant::reject(int64_t stamp, const std::string& why, VirtualEnvironmentAnswer* out) {
  ++rejected_;
  events_.warn("rejected", "virtual_environment: " + why + "; answering a zero wrench (" + std::to_string(rejected_) +
                               " rejected so far)");
  finish(stamp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), out);
}

bool VirtualEnvironmentParticipant::answerUnreadable(int64_t stamp, const std::string& why,
                                                     VirtualEnvironmentAnswer* out) {
  bool done = false;
  if (handledByStamp(stamp, out, &done)) return done;
  reject(stamp, why, out);
  return true;
}

bool VirtualEnvironmentParticipant::answer(int64_t stamp, const HandleState& x, VirtualEnvironmentAnswer* out) {
  bool done = false;
  if (handledByStamp(stamp, out, &done)) return done;
  const double dt = have_answer_ ? durationSec(stamp - answered_stamp_ns_) : 0.0;
  const Eigen::Vector3d& P = settings_.handle_point_B;
  // The handle's pose and velocity (rigid body): p + R P, R (v + omega x P), omega_W = R omega.
  env_->setHandPose(x.p_W + x.R_W_B * P, Eigen::Quaterniond(x.R_W_B));
  env_->setHandVelocity(x.R_W_B * (x.v_B + x.omega_B.cross(P)), x.R_W_B * x.omega_B);
  if (!env_->update(dt)) {
    reject(stamp, env_->rejectReason(), out);
    return true;
  }
  bool contact = false;
  for (bool c : env_->wallContact()) contact = contact || c;
  if (contact && !contact_logged_) {
    char t[32];
    std::snprintf(t, sizeof(t), "%.3f", durationSec(stamp));
    events_.info("wall_contact", std::string("virtual_environment: the handle touches a wall at t = ") + t + " s");
  }
  contact_logged_ = contact;
  if (env_->saturated()) {
    char m[128];
    std::snprintf(m, sizeof(m), "virtual_environment: wrench saturated at max_force %.2f N / max_torque %.2f N m",
                  env_->params().max_force, env_->params().max_torque);
    events_.warn("saturated", m);
  }
  finish(stamp, env_->force_W(), env_->torque_W(), out);
  return true;
}

}  // namespace lockstep
}  // namespace aerial_phri
