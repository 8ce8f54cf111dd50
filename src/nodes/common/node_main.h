#pragma once
/**
 * @file node_main.h
 * @brief main() of a stand-alone node: the same class runs as a nodelet (participant_nodelet.h).
 *        A constructor that throws (a bad parameter, URDF or gain) stops the process with the
 *        reason, on rosout and plainly on stderr (rosconsole may not flush before the exit).
 */
#include <exception>
#include <iostream>

#include <ros/ros.h>

namespace aerial_phri {

/// Runs `Node(nh, pnh)` under the ROS name `name` until shutdown; 1 if it refused to start.
template <class Node>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  try {
    Node node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s refuses to start: %s", name, e.what());
    std::cerr << name << " refuses to start: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}

}  // namespace aerial_phri
