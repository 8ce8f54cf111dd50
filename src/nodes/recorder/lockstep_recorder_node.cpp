// lockstep_recorder: records topics to a bag as a lockstep participant (see lockstep_recorder.h).
#include <iostream>

#include <ros/ros.h>

#include "lockstep_recorder.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "lockstep_recorder");
  try {
    aerial_phri::LockstepRecorder recorder(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("lockstep_recorder refuses to start: %s", e.what());
    std::cerr << "lockstep_recorder refuses to start: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
