// multirotor_controller as a nodelet, to share a manager with the simulator (intra-process hops).
#include <pluginlib/class_list_macros.hpp>

#include "multirotor_controller.h"
#include "lockstep/participant_nodelet.h"

namespace aerial_phri {

class MultirotorControllerNodelet : public ParticipantNodelet<MultirotorController> {
 public:
  MultirotorControllerNodelet() : ParticipantNodelet("multirotor_controller") {}
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::MultirotorControllerNodelet, nodelet::Nodelet)
