// trajectory: plays a timeline into reference/nominal (see trajectory_player.h).
#include <iostream>

#include <ros/ros.h>

#include "trajectory_player.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "trajectory");
  try {
    aerial_phri::TrajectoryPlayer player(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("trajectory: %s", e.what());
    std::cerr << "trajectory refuses to start: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
