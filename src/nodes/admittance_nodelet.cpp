// The admittance shaper as a nodelet: shares a manager with the simulator, the controller, the
// trajectory player and the observer, so its lockstep hops are intra-process.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "inline_executor.h"

#include "admittance_shaper.h"

namespace aerial_phri {

class AdmittanceNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
      // All its callbacks on one queue: the inline simulator's thread runs them, else a thread of its own.
      inline_ = InlineExecutor::join(getName(), &nh, &pnh);
      shaper_.reset(new AdmittanceShaper(nh, pnh));
    } catch (const std::exception& e) {
      NODELET_FATAL("admittance: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<InlineExecutor::Membership> inline_;  // outlives shaper_ (its subscriptions)
  std::unique_ptr<AdmittanceShaper> shaper_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::AdmittanceNodelet, nodelet::Nodelet)
