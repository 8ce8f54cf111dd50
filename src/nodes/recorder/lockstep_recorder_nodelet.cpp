// lockstep_recorder as a nodelet, in the simulator's manager (intra-process messages). Its one
// queue (participant_nodelet.h) is run by one thread at a time, so messages are written in the
// order they arrived and a state is answered only after everything before it is written.
#include <pluginlib/class_list_macros.hpp>

#include "lockstep_recorder.h"
#include "lockstep/participant_nodelet.h"

namespace aerial_phri {

class LockstepRecorderNodelet : public ParticipantNodelet<LockstepRecorder> {
 public:
  LockstepRecorderNodelet() : ParticipantNodelet("lockstep_recorder") {}
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::LockstepRecorderNodelet, nodelet::Nodelet)
