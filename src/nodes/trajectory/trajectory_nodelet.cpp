// The trajectory player as a nodelet: shares a manager with the simulator and the controller,
// so a lockstep period costs intra-process hops only.
#include <pluginlib/class_list_macros.hpp>

#include "trajectory_player.h"
#include "lockstep/participant_nodelet.h"

namespace aerial_phri {

class TrajectoryNodelet : public ParticipantNodelet<TrajectoryPlayer> {
 public:
  TrajectoryNodelet() : ParticipantNodelet("trajectory") {}
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::TrajectoryNodelet, nodelet::Nodelet)
