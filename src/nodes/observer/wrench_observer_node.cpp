// wrench_observer: external wrench estimate, lockstep participant (see wrench_observer.h).
#include <iostream>

#include <ros/ros.h>

#include "wrench_observer.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "wrench_observer");
  try {
    aerial_phri::WrenchObserverNode observer(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("wrench_observer refuses to start: %s", e.what());
    std::cerr << "wrench_observer refuses to start: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
