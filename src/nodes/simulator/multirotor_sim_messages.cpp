// multirotor_sim: building and publishing the state messages of t_k, the rejected-message counts
// and the run statistics.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <sstream>

#include <std_msgs/String.h>
#include <std_msgs/UInt64.h>

#include "lockstep/inline_executor.h"
#include "multirotor_sim.h"

#include "aerial_phri/ros/conversions.h"

namespace aerial_phri {

void MultirotorSim::buildState() {
  const ros::Time stamp = ros::Time().fromNSec(static_cast<uint64_t>(world_->timeNs()));
  clock_msg_.reset(new rosgraph_msgs::Clock);
  clock_msg_->clock = stamp;
  auto tf = boost::make_shared<tf2_msgs::TFMessage>();
  const bool want_tf = tf_pub_.getNumSubscribers() > 0;
  state_msgs_.resize(io_.size());
  for (size_t i = 0; i < io_.size(); ++i) {
    VehicleIo& io = io_[i];
    StateMsgs& out = state_msgs_[i];
    const sim::SimVehicleState& s = world_->state(static_cast<int>(i));
    sim::SensorReading r;
    r.p_W = s.x.p_W;
    r.q_W_B = s.x.q_W_B;
    r.v_B = s.x.R_W_B().transpose() * s.x.v_W;  // ODE: world velocity; odometry: body
    r.omega_B = s.x.omega_B;
    r.specific_force_B = s.specific_force_B;
    io.noise->apply(&r);  // always drawn (fixed sequence), whoever listens
    const sim::SensorNoiseParams& np = io.noise->params();
    const bool n = np.enabled;

    auto odom = boost::make_shared<nav_msgs::Odometry>();
    odom->header.stamp = stamp;
    odom->header.frame_id = "world";
    odom->child_frame_id = io.frame;
    ros_conv::toOdometryMsg(r.p_W, r.q_W_B, r.v_B, r.omega_B, odom.get(), n ? np.position : 0.0,
                            n ? np.attitude : 0.0, n ? np.velocity : 0.0, n ? np.body_rate : 0.0);

    // Messages nobody listens to are not built (the noise above is drawn regardless).
    out = StateMsgs();
    out.odom = odom;
    if (io.imu.getNumSubscribers() > 0) {
      auto imu = boost::make_shared<sensor_msgs::Imu>();
      imu->header.stamp = stamp;
      imu->header.frame_id = io.frame;
      ros_conv::toImuMsg(r.q_W_B, r.omega_B, r.specific_force_B, imu.get(), n ? np.attitude : 0.0,
                         n ? np.body_rate : 0.0, n ? np.accelerometer : 0.0);
      out.imu = imu;
    }

    if (io.measured.getNumSubscribers() > 0) {
      auto meas = boost::make_shared<aerial_phri::RotorSpeeds>();
      meas->header.stamp = stamp;
      meas->header.frame_id = io.frame;
      ros_conv::toRotorSpeedsMsg(s.x.rotor_speeds, meas.get());
      out.measured = meas;
    }

    if (io.joints.getNumSubscribers() > 0) {
      auto js = boost::make_shared<sensor_msgs::JointState>();
      js->header.stamp = stamp;
      js->name = io.joint_names;
      js->position.assign(s.rotor_angles.data(), s.rotor_angles.data() + s.rotor_angles.size());
      js->velocity.resize(io.joint_names.size());
      for (size_t j = 0; j < io.joint_names.size(); ++j)
        js->velocity[j] = configs_[i].params.rotors[j].spin * s.x.rotor_speeds(j);
      out.joints = js;
    }

    if (io.wrench.getNumSubscribers() > 0) {
      auto w = boost::make_shared<geometry_msgs::WrenchStamped>();
      w->header.stamp = stamp;
      w->header.frame_id = io.frame;
      w->wrench = ros_conv::toWrenchMsg(s.external_mean_B);  // mean over [t_{k-1}, t_k)
      out.wrench = w;
    }

    if (s.hand.engaged && io.hand_wrench.getNumSubscribers() > 0) {
      auto h = boost::make_shared<geometry_msgs::WrenchStamped>();
      h->header.stamp = stamp;
      h->header.frame_id = "world";
      h->wrench.force = ros_conv::toVector3Msg(s.hand.force_on_hand_W);
      h->wrench.torque = ros_conv::toVector3Msg(s.hand.torque_on_hand_W);
      out.hand = h;
    }

    if (want_tf) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = "world";
      t.child_frame_id = io.frame;
      t.transform.translation = ros_conv::toVector3Msg(s.x.p_W);
      t.transform.rotation = ros_conv::toQuaternionMsg(s.x.q_W_B);
      tf->transforms.push_back(t);
    }
  }
  tf_msg_ = tf;
}

void MultirotorSim::publishState() {
  // The clock first, so a participant reading ros::Time::now() sees t_k with the state. Inline, the
  // participants of this process read the clock the loop sets (syncClock): while no answer came from
  // another process, the 6+ TCP subscribers every ROS process has on /clock (nodelet loaders,
  // rosout, tools) get it at 20 Hz of sim time instead of waking up 500 times a second of it (at
  // 60-90x real time still over a thousand messages a wall second; each costs a TCP write and a
  // wake-up of roscpp's poll thread: at 100 Hz they were a third of the period's wall time).
  clock_published_ = !inline_members_ || external_answers_ || periods_ % kInlineClockEvery == 0;
  if (clock_published_) clock_pub_.publish(clock_msg_);
  if (!tf_msg_->transforms.empty()) tf_pub_.publish(tf_msg_);
  for (size_t i = 0; i < io_.size(); ++i) {
    VehicleIo& io = io_[i];
    const StateMsgs& m = state_msgs_[i];
    // Aids first (imu, rotors, wrench), odometry last: it is what participants answer.
    if (m.imu) io.imu.publish(m.imu);
    if (m.measured) io.measured.publish(m.measured);
    if (m.joints) io.joints.publish(m.joints);
    if (m.wrench) io.wrench.publish(m.wrench);
    if (m.hand) io.hand_wrench.publish(m.hand);
  }
  // The round trip starts with the first odometry: participants answer that (benchmark figure).
  odom_published_ = ros::WallTime::now();
  for (size_t i = 0; i < io_.size(); ++i) io_[i].odom.publish(state_msgs_[i].odom);
}

std::string MultirotorSim::rejectedYaml() const {
  // One line per vehicle/topic that has rejected something, e.g.
  //   "  hex/motor_speed/command: {total: 3, foreign: 1, invalid: 2, stamp: 0, dropped: 0}".
  std::ostringstream s;
  for (const RejectCount& r : rejects_) {
    const uint64_t total = std::accumulate(r.count.begin(), r.count.end(), uint64_t{0});
    if (total == 0) continue;
    s << "  " << r.key << ": {total: " << total << ", foreign: " << r.count[kForeign] << ", invalid: "
      << r.count[kInvalid] << ", stamp: " << r.count[kStamp] << ", dropped: " << r.count[kDropped] << "}\n";
  }
  return s.str();
}

void MultirotorSim::publishRejected() {
  rejected_dirty_ = false;
  std_msgs::UInt64 total;
  total.data = rejected_total_;
  rejected_pub_.publish(total);
  std_msgs::String by_topic;
  by_topic.data = rejectedYaml();
  rejected_by_topic_pub_.publish(by_topic);
}

void MultirotorSim::writeStats(double wall_s) {
  const double sim_s = periods_ * 1e-9 * static_cast<double>(period_ns_);
  std::vector<double> lat = answer_latency_s_;
  double median = 0.0, mean = 0.0, p99 = 0.0;
  if (!lat.empty()) {
    std::sort(lat.begin(), lat.end());
    median = lat[lat.size() / 2];
    p99 = lat[std::min(lat.size() - 1, lat.size() * 99 / 100)];
    mean = std::accumulate(lat.begin(), lat.end(), 0.0) / lat.size();
  }
  const double period_s = 1e-9 * static_cast<double>(period_ns_);
  std::ostringstream s;
  s << "vehicles: " << io_.size() << "\nparticipants: " << barrier_.size() << "\nsim_time: " << sim_s
    << "\nwall_time: " << wall_s << "\nrealtime_factor: " << (wall_s > 0 ? sim_s / wall_s : 0.0)
    << "\nperiods: " << periods_ << "\nanswer_latency_median_us: " << 1e6 * median
    << "\nanswer_latency_mean_us: " << 1e6 * mean << "\nanswer_latency_p99_us: " << 1e6 * p99
    << "\nceiling_realtime_factor: " << (median > 0 ? period_s / median : 0.0)
    << "\nphysics_us_per_period: " << (periods_ ? 1e6 * step_s_ / periods_ : 0.0)
    << "\nbuild_us_per_period: " << (periods_ ? 1e6 * build_s_ / periods_ : 0.0)
    << "\npublish_us_per_period: " << (periods_ ? 1e6 * publish_s_ / periods_ : 0.0)
    << "\nloop_thread_cpu_us_per_period: " << (periods_ ? 1e6 * thread_cpu_s_ / periods_ : 0.0)
    << "\nprocess_cpu_us_per_period: " << (periods_ ? 1e6 * process_cpu_s_ / periods_ : 0.0)
    << "\ntarget_real_time_factor: " << (pacer_ ? real_time_factor_ : 0.0)
    << "\npace_wait_us_per_period: " << (periods_ ? 1e6 * pace_wait_s_ / periods_ : 0.0)
    << "\npace_reanchors: " << (pacer_ ? pacer_->reanchors() : 0)
    << "\nmin_window_real_time_factor: " << (pacer_ ? pacer_->minWindowFactor() : 0.0)
    << "\nlockstep_timeouts: " << timeouts_ << "\nrejected_messages: " << rejected_total_
    << "\nexecutor: " << (inline_claimed_ ? "inline" : "threads")
    << "\ninline_participants: " << (inline_claimed_ ? InlineExecutor::instance().size() : 0)
    << "\ninline_stalls: " << (inline_claimed_ ? InlineExecutor::instance().stalls() : 0)
    << "\ninline_clock_sets: " << clock_sets_ << "\ninline_clock_waits: " << clock_waits_
    << "\ninline_clock_wait_us_per_period: " << (periods_ ? 1e6 * clock_wait_s_ / periods_ : 0.0);
  const std::string by_topic = rejectedYaml();
  s << "\nrejected_by_topic:" << (by_topic.empty() ? " {}\n" : "\n" + by_topic);
  std::string dropped;
  for (const Participant& p : participants_)
    if (lockstep_ && p.barrier_index >= 0 && barrier_.dropped(p.barrier_index))
      dropped += (dropped.empty() ? "" : ", ") + configs_[p.vehicle].name + "/" + p.name;
  s << "dropped_participants: [" << dropped << "]\n";
  ROS_INFO_STREAM("multirotor_sim: stopped after " << sim_s << " s sim time:\n" << s.str());
  if (!stats_file_.empty()) {
    const std::string tmp = stats_file_ + ".tmp";
    std::ofstream(tmp) << s.str();
    std::rename(tmp.c_str(), stats_file_.c_str());
  }
}

}  // namespace aerial_phri
