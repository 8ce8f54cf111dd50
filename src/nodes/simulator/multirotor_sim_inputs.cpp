// multirotor_sim: the input callbacks (rotor commands, other participants' answers, pushes, hand
// poses). Every message is validated before it can answer the barrier or act on the world; a
// rejected one is counted per vehicle and topic (reject()) and warned, throttled on the wall clock.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>

#include <boost/make_shared.hpp>

#include "common/log_throttle.h"
#include "multirotor_sim.h"

#include "aerial_phri/ros/conversions.h"

namespace aerial_phri {

int64_t MultirotorSim::stampToNs(const ros::Time& t) const {
  return t.isZero() ? world_->timeNs() : static_cast<int64_t>(t.toNSec());
}

void MultirotorSim::reject(int index, Reject why) {
  ++rejects_[index].count[why];
  ++rejected_total_;
  rejected_dirty_ = true;
}

int MultirotorSim::checkAnswer(Participant& p, const std::string& publisher, int64_t stamp_ns) {
  const int b = p.barrier_index;
  const char* ns = configs_[p.vehicle].name.c_str();
  if (barrier_.dropped(b)) {
    reject(p.reject_index, kDropped);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/%s from %s ignored: participant %s was dropped from the lockstep "
                              "barrier after missing answers (it does not rejoin)",
                              ns, p.topic.c_str(), publisher.c_str(), p.name.c_str());
    return -1;
  }
  if (stamp_ns == barrier_.stamp()) {
    if (!barrier_.answer(b, stamp_ns)) return 0;  // the same answer again (after a republish)
    p.last_answer_ns = stamp_ns;
    if (publisher != own_node_) external_answers_ = true;  // it may read /clock: publish each period
    return 1;
  }
  if (stamp_ns == p.last_answer_ns) return 0;  // a late copy of the previous answer
  reject(p.reject_index, kStamp);
  AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/%s from %s (participant %s) rejected: stamp %.9f s is not the open "
                            "state t_k = %.9f s (a zero stamp is t = 0, never 'now')",
                            ns, p.topic.c_str(), publisher.c_str(), p.name.c_str(), 1e-9 * stamp_ns,
                            1e-9 * barrier_.stamp());
  return -1;
}

void MultirotorSim::onCommand(int pi, const ros::MessageEvent<aerial_phri::RotorSpeeds const>& ev) {
  Participant& p = participants_[pi];
  VehicleIo& io = io_[p.vehicle];
  const aerial_phri::RotorSpeeds& msg = *ev.getConstMessage();
  const std::string& publisher = ev.getPublisherName();
  // 1. Only the declared participant commands (any publisher if it declared no node).
  if (!p.node.empty() && publisher != p.node) {
    reject(p.reject_index, kForeign);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/motor_speed/command from %s rejected: only %s (participant %s) "
                              "commands this vehicle", io.name.c_str(), publisher.c_str(), p.node.c_str(), p.name.c_str());
    return;
  }
  // 2. Content: n finite speeds >= 0.
  const sim::SimVehicleConfig& c = configs_[p.vehicle];
  const std::string err = ros_conv::checkRotorSpeeds(msg, c.params.n());
  if (!err.empty()) {
    reject(p.reject_index, kInvalid);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/motor_speed/command from %s rejected: %s", io.name.c_str(),
                              publisher.c_str(), err.c_str());
    return;
  }
  // 3. Stamp: an answer carries exactly the open t_k; otherwise zero means now and a stamp ahead
  //    of the simulation (beyond one period) is rejected.
  const int64_t now = world_->timeNs();
  int64_t stamp = 0;
  if (lockstep_ && p.barrier_index >= 0) {
    stamp = static_cast<int64_t>(msg.header.stamp.toNSec());
    if (checkAnswer(p, publisher, stamp) <= 0) return;
  } else {
    stamp = stampToNs(msg.header.stamp);
    if (stamp > now + period_ns_) {
      reject(p.reject_index, kStamp);
      AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/motor_speed/command from %s rejected: stamp %.9f s is ahead of "
                                "sim time %.9f s", io.name.c_str(), publisher.c_str(), 1e-9 * stamp, 1e-9 * now);
      return;
    }
  }
  Eigen::VectorXd omega = ros_conv::fromRotorSpeedsMsg(msg);
  for (int i = 0; i < omega.size(); ++i) {
    const double lim = c.params.rotors[i].omega_max;
    if (omega(i) > lim) {
      AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/motor_speed/command angular_velocities[%d] = %g above "
                                "omega_max %g: clamped", io.name.c_str(), i, omega(i), lim);
      omega(i) = lim;
    }
  }
  if (io.commands.push(now, stamp + command_delay_ns_, omega))
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/motor_speed/command: %zu commands queued (~max_queued_commands): "
                              "the oldest was dropped", io.name.c_str(), io.commands.maxSize());
  if (io.command_timed_out) {
    io.command_timed_out = false;
    ROS_INFO("multirotor_sim: %s/motor_speed/command: commands resumed at t = %.3f s (from %s)", io.name.c_str(),
             1e-9 * now, publisher.c_str());
  }
}

void MultirotorSim::onAnyAnswer(int pi, const ros::MessageEvent<AnyStamped const>& ev) {
  Participant& p = participants_[pi];
  const std::string& publisher = ev.getPublisherName();
  if (!p.node.empty() && publisher != p.node) {
    reject(p.reject_index, kForeign);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/%s from %s rejected: only %s (participant %s) answers on it",
                              configs_[p.vehicle].name.c_str(), p.topic.c_str(), publisher.c_str(), p.node.c_str(),
                              p.name.c_str());
    return;
  }
  if (lockstep_ && p.barrier_index >= 0) checkAnswer(p, publisher, static_cast<int64_t>(ev.getConstMessage()->stamp.toNSec()));
}

void MultirotorSim::onPush(int vi, const ros::MessageEvent<aerial_phri::Push const>& ev) {
  const VehicleIo& io = io_[vi];
  const aerial_phri::Push& m = *ev.getConstMessage();
  // The source: who pushes. A new push replaces only that publisher's own push; pushes from
  // different publishers add (PushSchedule).
  const std::string& source = ev.getPublisherName();
  const char* ns = io.name.c_str();
  const std::string& frame = m.header.frame_id;
  sim::Push p;
  if (frame.empty() || frame == "world") {
    p.world_frame = true;
  } else if (frame == "base_link" || frame == io.frame) {
    p.world_frame = false;
  } else {
    reject(io.reject_push, kInvalid);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/push from %s rejected: header.frame_id '%s' is unknown (use "
                              "world, base_link or %s)", ns, source.c_str(), frame.c_str(), io.frame.c_str());
    return;
  }
  p.force = ros_conv::toEigen(m.force);
  p.torque = ros_conv::toEigen(m.torque);
  p.point_B = ros_conv::toEigen(m.point);
  // Over a limit: rejected whole, not clipped (push_schedule.h), the limit named with its number.
  const sim::PushLimits& lim = push_limits_[vi];
  const std::string bad = lim.check(p, m.duration, "push/");
  if (!bad.empty()) {
    reject(io.reject_push, kInvalid);
    char hint[256] = "";
    const double weight = configs_[vi].params.mass * kGravity;
    if (bad.find("max_force") != std::string::npos)
      std::snprintf(hint, sizeof hint, " (this vehicle's limit %smax_force; default ~push/max_force_per_weight %g x its "
                    "weight %.4g N)", push_limits_where_[vi].c_str(), push_ratios_.force_per_weight, weight);
    else if (bad.find("max_torque") != std::string::npos)
      std::snprintf(hint, sizeof hint, " (this vehicle's limit %smax_torque; default ~push/max_torque_per_authority %g x "
                    "its largest torque at hover)", push_limits_where_[vi].c_str(), push_ratios_.torque_per_authority);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/push from %s rejected: %s%s", ns, source.c_str(), bad.c_str(), hint);
    return;
  }
  p.start_ns = stampToNs(m.header.stamp);
  p.duration_ns = secondsToNs(m.duration);
  world_->pushes(vi).add(p, source);
  // A held push lasts while its hand is there: once its publisher is gone, it lets go.
  if (p.duration_ns == 0 && !p.isZero()) watchPushSource(vi, source);
  // It acts from its stamp, or from now if that has passed (PushSchedule: the latest started push
  // of its source), until its duration ends.
  publishApplied(vi, source, "accepted", frame.empty() ? "world" : frame, &m, std::max(p.start_ns, world_->timeNs()),
                 p.duration_ns > 0 ? p.start_ns + p.duration_ns : 0);
}

namespace {
/// Runs a function on the queue it is added to (the loop thread's, for the watch's findings).
class PostedCall : public ros::CallbackInterface {
 public:
  explicit PostedCall(std::function<void()> f) : f_(std::move(f)) {}
  CallResult call() override {
    f_();
    return Success;
  }

 private:
  std::function<void()> f_;
};
}  // namespace

void MultirotorSim::watchPushSource(int vi, const std::string& source) {
  if (!push_watch_) {
    push_watch_ = std::make_unique<PublisherWatch>(
        [this](const std::string& topic, const std::string& node, const std::string& why) {
          queue_.addCallback(boost::make_shared<PostedCall>([this, topic, node, why] { onPublisherGone(topic, node, why); }));
        });
  }
  push_watch_->watch(io_[vi].push.getTopic(), source);
}

void MultirotorSim::onPublisherGone(const std::string& topic, const std::string& node, const std::string& why) {
  for (size_t i = 0; i < io_.size(); ++i) {
    if (io_[i].push.getTopic() != topic) continue;
    // The open period's sim time: the state of t_k is out, physics has not stepped past it.
    const int64_t t = world_->timeNs();
    if (!world_->pushes(static_cast<int>(i)).letGo(node, t)) return;  // it had released already
    publishApplied(static_cast<int>(i), node, "publisher_left", "world", nullptr, t, 0);
    ROS_INFO("multirotor_sim: %s/push from %s let go at t = %.3f s: its publisher %s; a held push (duration 0) lasts "
             "while its publisher runs", io_[i].name.c_str(), node.c_str(), 1e-9 * t, why.c_str());
    return;
  }
}

void MultirotorSim::publishApplied(int vi, const std::string& source, const char* event, const std::string& frame,
                                   const aerial_phri::Push* push, int64_t from_ns, int64_t end_ns) {
  aerial_phri::AppliedPush a;
  a.stamp.fromNSec(static_cast<uint64_t>(std::max<int64_t>(from_ns, 0)));
  a.end.fromNSec(static_cast<uint64_t>(std::max<int64_t>(end_ns, 0)));
  a.source = source;
  a.event = event;
  a.frame_id = frame;
  if (push != nullptr) {
    a.force = push->force;
    a.torque = push->torque;
    a.point = push->point;
  }
  io_[vi].push_applied.publish(a);
}

void MultirotorSim::reportPushEvents() {
  // One warning per push that stopped (each push stops at most once); throttled per vehicle on the
  // wall clock, so a source streaming pushes beyond the stroke cannot flood the log.
  push_warned_wall_.resize(io_.size(), -1e9);
  const double now = ros::WallTime::now().toSec();
  for (size_t i = 0; i < io_.size(); ++i) {
    for (const sim::PushEvent& e : world_->pushes(static_cast<int>(i)).takeEvents()) {
      if (e.kind != sim::PushEvent::kBeyondStroke) continue;
      publishApplied(static_cast<int>(i), e.source, "beyond_stroke", "world", nullptr, e.t_ns, 0);
      if (now - push_warned_wall_[i] < 1.0) continue;
      push_warned_wall_[i] = now;
      ROS_WARN("multirotor_sim: %s/push from %s (started t = %.3f s) stopped acting at t = %.3f s: the vehicle is "
               "%.3f m from where the push started, beyond the contact stroke %.3f m (%scontact_stroke, default "
               "~push/contact_stroke; a hand cannot follow it)", io_[i].name.c_str(),
               e.source.empty() ? "(unnamed source)" : e.source.c_str(), 1e-9 * e.start_ns, 1e-9 * e.t_ns, e.distance,
               e.stroke, push_limits_where_[i].c_str());
    }
  }
}

const char* MultirotorSim::checkHandPose(int vi, const geometry_msgs::PoseStamped& m, bool* released) {
  const VehicleIo& io = io_[vi];
  const char* ns = io.name.c_str();
  *released = m.header.frame_id == kHandReleasedFrame;
  if (*released) return nullptr;
  if (!m.header.frame_id.empty() && m.header.frame_id != "world") {
    reject(io.reject_hand, kInvalid);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/hand/pose rejected: header.frame_id '%s' is not world (or '%s': "
                              "the hand holds nothing)", ns, m.header.frame_id.c_str(), kHandReleasedFrame);
    return "frame";
  }
  const Eigen::Vector3d p = ros_conv::toEigen(m.pose.position);
  const Eigen::Quaterniond q = ros_conv::toEigen(m.pose.orientation);
  if (!p.allFinite() || p.norm() > 1e4) {
    reject(io.reject_hand, kInvalid);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/hand/pose rejected: pose.position is not finite or absurd", ns);
    return "position";
  }
  if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 0.1) {
    reject(io.reject_hand, kInvalid);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/hand/pose rejected: pose.orientation is not a unit quaternion", ns);
    return "orientation";
  }
  return nullptr;
}

void MultirotorSim::applyHandPose(int vi, const geometry_msgs::PoseStamped& m, bool released, int64_t apply_ns) {
  sim::HandCoupling& hand = world_->hand(vi);
  const bool kept = released ? hand.releaseHand(apply_ns)
                             : hand.setHandPose(apply_ns, ros_conv::toEigen(m.pose.position),
                                                ros_conv::toEigen(m.pose.orientation).normalized());
  if (!kept) {
    reject(io_[vi].reject_hand, kDropped);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/hand/pose: %zu poses buffered ahead of the physics "
                              "(hand/max_pending): the oldest was dropped", io_[vi].name.c_str(), hand.pending());
  }
}

bool MultirotorSim::handApplyTime(int vi, const ros::Time& stamp, const std::string& publisher, int64_t* apply_ns) {
  // Outside lockstep (a person in real time): a pose stamped zero or in the past applies now, one
  // at most a period ahead from its stamp. One further ahead (a tool stamping the wall clock, not
  // /clock) also applies now, with a warning: a person's hand is never ignored for its stamp.
  const int64_t now = world_->timeNs();
  const int64_t t = stampToNs(stamp);
  if (t > now + period_ns_) {
    AERIAL_PHRI_WARN_THROTTLE(5.0, "multirotor_sim: %s/hand/pose from %s: stamp %.6f s is ahead of sim time %.6f s "
                              "(the wall clock? stamp with /clock, e.g. rostopic pub -s, or zero): applied now",
                              io_[vi].name.c_str(), publisher.c_str(), 1e-9 * t, 1e-9 * now);
    *apply_ns = now;
    return true;
  }
  *apply_ns = std::max(t, now);
  return true;
}

void MultirotorSim::onHandPose(int vi, const geometry_msgs::PoseStampedConstPtr& m) {
  // A vehicle with a declared hand participant takes hand/pose only through it (onHandAnswer:
  // publisher checked, stamped, awaited); this plain subscription serves everyone else.
  if (io_[vi].hand_participant >= 0) return;
  bool released = false;
  if (checkHandPose(vi, *m, &released)) return;
  int64_t t = 0;
  if (handApplyTime(vi, m->header.stamp, "(anyone)", &t)) applyHandPose(vi, *m, released, t);
}

void MultirotorSim::onHandAnswer(int pi, const ros::MessageEvent<geometry_msgs::PoseStamped const>& ev) {
  // The hand participant's answer is its pose (frame kHandReleasedFrame: it holds nothing): in
  // lockstep, stamped exactly the open t_k, it applies from the physics step that starts at t_k,
  // like every other answer, whatever the order the answers arrive in.
  Participant& p = participants_[pi];
  const std::string& publisher = ev.getPublisherName();
  const geometry_msgs::PoseStamped& m = *ev.getConstMessage();
  if (!p.node.empty() && publisher != p.node) {
    reject(p.reject_index, kForeign);
    AERIAL_PHRI_WARN_THROTTLE(1.0, "multirotor_sim: %s/hand/pose from %s rejected: only %s (participant %s) holds the "
                              "handle", configs_[p.vehicle].name.c_str(), publisher.c_str(), p.node.c_str(),
                              p.name.c_str());
    return;
  }
  bool released = false;
  if (checkHandPose(p.vehicle, m, &released)) return;
  int64_t t = 0;
  if (lockstep_ && p.barrier_index >= 0) {
    t = static_cast<int64_t>(m.header.stamp.toNSec());
    if (checkAnswer(p, publisher, t) <= 0) return;
  } else if (!handApplyTime(p.vehicle, m.header.stamp, publisher, &t)) {
    return;
  }
  applyHandPose(p.vehicle, m, released, t);
}

}  // namespace aerial_phri
