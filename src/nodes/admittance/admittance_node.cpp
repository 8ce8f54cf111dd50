// admittance: reference/nominal + wrench/estimate -> reference (see admittance_shaper.h).
#include <iostream>

#include <ros/ros.h>

#include "admittance_shaper.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "admittance");
  try {
    aerial_phri::AdmittanceShaper shaper(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("admittance: %s", e.what());
    std::cerr << "admittance refuses to start: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
