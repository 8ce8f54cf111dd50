// virtual_environment: odometry (the handle pose) -> haptic/wrench_desired (see virtual_environment_server.h).
#include <iostream>

#include <ros/ros.h>

#include "virtual_environment_server.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "virtual_environment");
  try {
    aerial_phri::VirtualEnvironmentServer server(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("virtual_environment: %s", e.what());
    std::cerr << "virtual_environment refuses to start: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
