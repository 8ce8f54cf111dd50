// multirotor_controller: any law, one allocator, lockstep (see multirotor_controller.h).
#include <iostream>

#include <ros/ros.h>

#include "multirotor_controller.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "multirotor_controller");
  try {
    aerial_phri::MultirotorController controller(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("multirotor_controller refuses to start: %s", e.what());
    // Also plainly on stderr: rosconsole may not flush before the process exits.
    std::cerr << "multirotor_controller refuses to start: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
