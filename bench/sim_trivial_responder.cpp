// Benchmark participant (nodelet aerial_phri/SimTrivialResponder): answers every vehicle's odometry
// at once with a constant rotor command stamped like the state, so the lockstep loop's cost is the
// simulator plus the two hops and nothing else. Through lockstep_topic.h like every aerial_phri
// participant, so a simulator running inline in the same manager hands it the state directly.
//   ~vehicles (string list): vehicle namespaces;  ~speeds (list, rad/s): the command (default 6 x 0)
#include <aerial_phri/RotorSpeeds.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "../src/nodes/lockstep/lockstep_topic.h"

namespace aerial_phri {

class SimTrivialResponder : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
    std::vector<std::string> vehicles;
    pnh.getParam("vehicles", vehicles);
    std::vector<double> speeds(6, 0.0);
    pnh.getParam("speeds", speeds);
    for (const std::string& v : vehicles) {
      pubs_.emplace_back(nh, v + "/motor_speed/command", 10);
      const size_t i = pubs_.size() - 1;
      subs_.push_back(LockstepSubscriber::subscribe<nav_msgs::Odometry>(
          nh, v + "/odometry", 10,
          boost::function<void(const ros::MessageEvent<nav_msgs::Odometry const>&)>(
              [this, i, speeds](const ros::MessageEvent<nav_msgs::Odometry const>& e) {
                auto cmd = boost::make_shared<aerial_phri::RotorSpeeds>();
                cmd->header.stamp = e.getConstMessage()->header.stamp;  // the lockstep answer for t_k
                cmd->angular_velocities = speeds;
                pubs_[i].publish(cmd);
              }),
          ros::TransportHints().tcpNoDelay()));
    }
    NODELET_INFO("sim_trivial_responder: answering %zu vehicle(s)", vehicles.size());
  }
  std::vector<LockstepPublisher<aerial_phri::RotorSpeeds>> pubs_;
  std::vector<LockstepSubscriber> subs_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::SimTrivialResponder, nodelet::Nodelet)
