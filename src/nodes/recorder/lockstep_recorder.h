#pragma once
/**
 * @file lockstep_recorder.h
 * @brief lockstep_recorder node/nodelet: writes chosen topics to a rosbag as a declared lockstep
 *        participant, so no message is lost at any simulation speed.
 *
 * A Python recorder subscribed beside a fast lockstep run drops messages: nothing makes the
 * simulator wait for it. This one answers each state t_k on `~ack_topic` (default
 * `recorder/ack`, a geometry_msgs/PointStamped stamped t_k) only after it has written the state,
 * and its subscriptions share one single-threaded queue: every message that arrived before the
 * state t_k (e.g. the controller's command for t_{k-1}) is written before it is answered, so the
 * simulator can be at most one period ahead of the bag. Declare it in the simulator's
 * participants as {name: recorder, topic: recorder/ack, required: false}.
 *
 * Parameters (private):
 *   bag (string, required)         output file; a relative path is relative to the working directory
 *   topics (list of strings)       topics to record, resolved in the node's namespace; any type
 *   state_topic ("odometry")       the state it answers (recorded too, added to topics if absent)
 *   ack_topic ("recorder/ack")
 *   stop_after (s sim, 0 = never)  record what is stamped up to stop_after; at the first state
 *                                  stamped later, close the bag and publish its path on the
 *                                  latched `recorder/done` (std_msgs/String), so a test can read a
 *                                  complete bag
 * Messages that start with a std_msgs/Header are written once per stamp and topic (the
 * simulator's republished t_k after a timeout is not written twice); bag time = header stamp
 * (receipt time for header-less messages such as /tf).
 */
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <geometry_msgs/PointStamped.h>
#include <topic_tools/shape_shifter.h>

#include "lockstep/lockstep_topic_shape_shifter.h"

namespace aerial_phri {

class LockstepRecorder {
 public:
  /// Throws std::runtime_error naming the parameter (missing bag, empty topics, unwritable file).
  LockstepRecorder(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~LockstepRecorder();

 private:
  struct Topic {
    std::string name;  // resolved
    bool is_state = false;
    bool checked_header = false, has_header = false;
    bool have_last = false;
    ros::Time last_stamp;
    uint64_t written = 0, duplicates = 0;
    LockstepSubscriber sub;  // lockstep_topic.h: handed over directly when the simulator runs inline
  };
  void onMessage(size_t topic, const ros::MessageEvent<topic_tools::ShapeShifter const>& event);
  void close(const char* why);
  void ack(const ros::Time& stamp);  // answers the state stamped `stamp` (once ack_pub_ exists)

  ros::NodeHandle nh_;
  std::string bag_path_;
  rosbag::Bag bag_;
  bool open_ = false;
  double stop_after_ = 0.0;
  std::vector<Topic> topics_;
  LockstepPublisher<geometry_msgs::PointStamped> ack_pub_;  // the lockstep answer
  ros::Publisher done_pub_;
  std::atomic<bool> acking_{false};  // set once ack_pub_ is advertised (after every subscription)
};

}  // namespace aerial_phri
