// A nodelet that subscribes to lockstep topics the way a user's own nodelet would: plain
// ros::Subscriber on the nodelet's own queue, no LockstepSubscriber, no inline executor
// (test/ros/executor/plain_subscriber.test, issue 20: "a plain ros::Subscriber in the simulator's
// manager gets nothing while the direct hand-over is active"). It counts every odometry (the
// simulator's state) and motor_speed/command (the controller's answer, an inline participant's), and
// from sim t = ~late_from it also subscribes to ~late_topic (a plain subscriber that appears after
// the simulator claimed the executor). It answers each state on probe/ack with a plain publisher,
// so the simulator awaits it at start-up (declared optional participant) and no message comes
// before it listens; at the first state after ~stop_after it publishes what it saw on the latched
// probe/result (YAML) for the test to assert.
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <aerial_phri/RotorSpeeds.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/String.h>

namespace aerial_phri_test {

class PlainSubscriberProbe : public nodelet::Nodelet {
 private:
  /// What arrived on one topic, stamps in sim ns, up to stop_after.
  struct Seen {
    std::vector<int64_t> stamps;
    std::string yaml(const std::string& name) const {
      size_t repeats = 0, gaps = 0;
      for (size_t i = 1; i < stamps.size(); ++i) {
        if (stamps[i] <= stamps[i - 1]) ++repeats;
        else if (stamps[i] - stamps[i - 1] != period_ns) ++gaps;
      }
      std::ostringstream s;
      s << name << ": {count: " << stamps.size() << ", first_ns: " << (stamps.empty() ? -1 : stamps.front())
        << ", last_ns: " << (stamps.empty() ? -1 : stamps.back()) << ", repeats_or_out_of_order: " << repeats
        << ", gaps: " << gaps << "}\n";
      return s.str();
    }
    int64_t period_ns = 0;
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    stop_after_ = pnh.param("stop_after", 4.0);
    late_from_ = pnh.param("late_from", 2.0);
    late_topic_ = pnh.param<std::string>("late_topic", "imu");
    const int64_t period_ns = static_cast<int64_t>(pnh.param("period", 0.002) * 1e9 + 0.5);
    odometry_.period_ns = command_.period_ns = late_.period_ns = period_ns;
    odometry_sub_ = nh.subscribe("odometry", 100, &PlainSubscriberProbe::onOdometry, this);
    command_sub_ = nh.subscribe("motor_speed/command", 100, &PlainSubscriberProbe::onCommand, this);
    result_pub_ = nh.advertise<std_msgs::String>("probe/result", 1, true);
    // Last: the simulator waits for this publisher, so both subscriptions exist before its first state.
    ack_pub_ = nh.advertise<geometry_msgs::PointStamped>("probe/ack", 100);
    NODELET_INFO("plain_subscriber_probe: plain ros::Subscribers on %s and %s, %s from t = %.3f s",
                 odometry_sub_.getTopic().c_str(), command_sub_.getTopic().c_str(), late_topic_.c_str(), late_from_);
  }

  void onOdometry(const nav_msgs::OdometryConstPtr& m) {
    const double t = m->header.stamp.toSec();
    if (t <= stop_after_ + 1e-9) {
      odometry_.stamps.push_back(static_cast<int64_t>(m->header.stamp.toNSec()));
      if (!late_sub_ && t >= late_from_ - 1e-9) {
        late_sub_ = getNodeHandle().subscribe(late_topic_, 100, &PlainSubscriberProbe::onLate, this);
        late_subscribed_ns_ = static_cast<int64_t>(m->header.stamp.toNSec());
      }
    } else if (!reported_) {
      reported_ = true;
      std_msgs::String r;
      r.data = odometry_.yaml("odometry") + command_.yaml("command") + late_.yaml("late") +
               "late_topic: " + late_topic_ + "\nlate_subscribed_ns: " + std::to_string(late_subscribed_ns_) + "\n";
      result_pub_.publish(r);
      NODELET_INFO("plain_subscriber_probe: %s", r.data.c_str());
    }
    geometry_msgs::PointStamped ack;
    ack.header.stamp = m->header.stamp;
    ack_pub_.publish(ack);
  }
  void onCommand(const aerial_phri::RotorSpeedsConstPtr& m) {
    if (m->header.stamp.toSec() <= stop_after_ + 1e-9) command_.stamps.push_back(static_cast<int64_t>(m->header.stamp.toNSec()));
  }
  void onLate(const sensor_msgs::ImuConstPtr& m) {
    if (m->header.stamp.toSec() <= stop_after_ + 1e-9) late_.stamps.push_back(static_cast<int64_t>(m->header.stamp.toNSec()));
  }

  double stop_after_ = 4.0, late_from_ = 2.0;
  std::string late_topic_;
  Seen odometry_, command_, late_;
  int64_t late_subscribed_ns_ = -1;
  bool reported_ = false;
  ros::Subscriber odometry_sub_, command_sub_, late_sub_;
  ros::Publisher ack_pub_, result_pub_;
};

}  // namespace aerial_phri_test

PLUGINLIB_EXPORT_CLASS(aerial_phri_test::PlainSubscriberProbe, nodelet::Nodelet)
