// wrench_observer as a nodelet, to share a manager with the simulator and the controller.
#include <pluginlib/class_list_macros.hpp>

#include "wrench_observer.h"
#include "lockstep/participant_nodelet.h"

namespace aerial_phri {

class WrenchObserverNodelet : public ParticipantNodelet<WrenchObserverNode> {
 public:
  WrenchObserverNodelet() : ParticipantNodelet("wrench_observer") {}
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::WrenchObserverNodelet, nodelet::Nodelet)
