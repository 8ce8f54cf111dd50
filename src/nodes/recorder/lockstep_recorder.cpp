#include "lockstep_recorder.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <geometry_msgs/PointStamped.h>
#include <std_msgs/String.h>

#include "common/log_throttle.h"

namespace aerial_phri {

// startsWithHeader, headerStamp: lockstep_topic_shape_shifter.h.

LockstepRecorder::LockstepRecorder(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
  if (!pnh.getParam("bag", bag_path_) || bag_path_.empty())
    throw std::runtime_error("`" + pnh.resolveName("bag") + "` (the output bag file) is required");
  std::vector<std::string> names;
  if (!pnh.getParam("topics", names) || names.empty())
    throw std::runtime_error("`" + pnh.resolveName("topics") + "` must be a non-empty list of topic names");
  const std::string state = nh_.resolveName(pnh.param<std::string>("state_topic", "odometry"));
  const std::string ack = pnh.param<std::string>("ack_topic", "recorder/ack");
  stop_after_ = pnh.param("stop_after", 0.0);
  if (!std::isfinite(stop_after_) || stop_after_ < 0.0)
    throw std::runtime_error("`" + pnh.resolveName("stop_after") + "` must be >= 0 s");
  bool have_state = false;
  for (const std::string& n : names) {
    if (n.empty()) throw std::runtime_error("`" + pnh.resolveName("topics") + "` holds an empty name");
    Topic t;
    t.name = nh_.resolveName(n);
    t.is_state = t.name == state;
    have_state |= t.is_state;
    topics_.push_back(t);
  }
  if (!have_state) {
    Topic t;
    t.name = state;
    t.is_state = true;
    topics_.push_back(t);
  }
  try {
    bag_.open(bag_path_, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("`" + pnh.resolveName("bag") + "` = '" + bag_path_ + "' cannot be written: " + e.what());
  }
  open_ = true;
  for (size_t i = 0; i < topics_.size(); ++i) {
    // Deep queues: lockstep bounds the backlog to about one period, this only absorbs bursts.
    topics_[i].sub = LockstepSubscriber::subscribe<topic_tools::ShapeShifter>(
        nh_, topics_[i].name, 10000,
        boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)>(
            [this, i](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) { onMessage(i, e); }),
        ros::TransportHints().tcpNoDelay());
  }
  // Only now, with every topic subscribed: the simulator awaits this publisher and sends its first
  // state soon after, so an earlier one let a loaded machine lose the first answers (issue 20:
  // executor_identical once found 10001 vs 10000 motor_speed/command).
  ack_pub_ = LockstepPublisher<geometry_msgs::PointStamped>(nh_, ack, 100);
  done_pub_ = nh_.advertise<std_msgs::String>("recorder/done", 1, true);
  acking_.store(true, std::memory_order_release);
  ROS_INFO("lockstep_recorder: %zu topic(s) -> %s, answering %s on %s%s", topics_.size(), bag_path_.c_str(),
           state.c_str(), nh_.resolveName(ack).c_str(), stop_after_ > 0.0 ? " (closes at stop_after)" : "");
}

LockstepRecorder::~LockstepRecorder() { close("shutdown"); }

void LockstepRecorder::close(const char* why) {
  if (!open_) return;
  open_ = false;
  bag_.close();
  std::ostringstream s;
  for (const Topic& t : topics_) s << " " << t.name << " " << t.written << (t.duplicates ? " (+dup skipped)" : "");
  ROS_INFO("lockstep_recorder: %s closed (%s):%s", bag_path_.c_str(), why, s.str().c_str());
  std_msgs::String done;
  done.data = bag_path_;
  done_pub_.publish(done);
}

void LockstepRecorder::onMessage(size_t i, const ros::MessageEvent<topic_tools::ShapeShifter const>& event) {
  Topic& t = topics_[i];
  const boost::shared_ptr<topic_tools::ShapeShifter const>& m = event.getConstMessage();
  if (!t.checked_header) {
    t.checked_header = true;
    t.has_header = startsWithHeader(m->getMessageDefinition());
    if (t.is_state && !t.has_header)
      ROS_ERROR("lockstep_recorder: state topic %s (%s) has no header: nothing to answer",
                t.name.c_str(), m->getDataType().c_str());
  }
  ros::Time stamp = event.getReceiptTime();
  if (t.has_header) {
    stamp = headerStamp(*m);
    if (t.have_last && stamp == t.last_stamp) {  // a republished state or a repeated answer
      ++t.duplicates;
      if (t.is_state) ack(stamp);
      return;
    }
    t.have_last = true;
    t.last_stamp = stamp;
  }
  if (!open_) {  // closed (stop_after): still a participant, so go on answering states
    if (t.is_state && t.has_header) ack(stamp);
    return;
  }
  if (stop_after_ > 0.0 && t.has_header && stamp.toSec() > stop_after_ + 1e-9) {
    // The first state after stop_after: everything stamped up to it has arrived (the simulator
    // published this state only after every participant answered the one before), so the bag is
    // complete.
    if (t.is_state) {
      close("stop_after reached");
      ack(stamp);
    }
    return;
  }
  try {
    // A bag cannot hold time zero (the first state of a simulation): ros::TIME_MIN instead.
    bag_.write(t.name, stamp < ros::TIME_MIN ? ros::TIME_MIN : stamp, m);
    ++t.written;
  } catch (const rosbag::BagException& e) {
    AERIAL_PHRI_ERROR_THROTTLE(1.0, "lockstep_recorder: writing %s to %s failed: %s", t.name.c_str(),
                               bag_path_.c_str(), e.what());
  }
  if (t.is_state && t.has_header) ack(stamp);
}

void LockstepRecorder::ack(const ros::Time& stamp) {
  // A state before the constructor advertised the answer (a run already going): not yet a participant.
  if (!acking_.load(std::memory_order_acquire)) return;
  geometry_msgs::PointStamped a;
  a.header.stamp = stamp;
  ack_pub_.publish(a);
}

}  // namespace aerial_phri
