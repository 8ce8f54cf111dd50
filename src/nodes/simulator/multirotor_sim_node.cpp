// multirotor_sim as a stand-alone node (the same class runs as a nodelet).
#include <cstdio>

#include <ros/ros.h>

#include "multirotor_sim.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "multirotor_sim");
  try {
    aerial_phri::MultirotorSim sim{ros::NodeHandle(), ros::NodeHandle("~")};
    if (!sim.run()) return 1;  // a required lockstep participant stopped answering (logged)
  } catch (const std::exception& e) {
    ROS_FATAL("multirotor_sim: %s", e.what());
    std::fprintf(stderr, "multirotor_sim: %s\n", e.what());  // also when rosout is not up yet
    return 1;
  }
  return 0;
}
