// The admittance shaper as a nodelet: shares a manager with the simulator, the controller, the
// trajectory player and the observer, so its lockstep hops are intra-process.
#include <pluginlib/class_list_macros.hpp>

#include "admittance_shaper.h"
#include "lockstep/participant_nodelet.h"

namespace aerial_phri {

class AdmittanceNodelet : public ParticipantNodelet<AdmittanceShaper> {
 public:
  AdmittanceNodelet() : ParticipantNodelet("admittance") {}
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::AdmittanceNodelet, nodelet::Nodelet)
