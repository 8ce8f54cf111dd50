// The virtual environment as a nodelet: shares a manager with the simulator and the controller,
// so its lockstep hop is intra-process.
#include <pluginlib/class_list_macros.hpp>

#include "virtual_environment_server.h"
#include "lockstep/participant_nodelet.h"

namespace aerial_phri {

class VirtualEnvironmentNodelet : public ParticipantNodelet<VirtualEnvironmentServer> {
 public:
  VirtualEnvironmentNodelet() : ParticipantNodelet("virtual_environment") {}
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::VirtualEnvironmentNodelet, nodelet::Nodelet)
