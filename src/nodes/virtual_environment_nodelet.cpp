// The virtual environment as a nodelet: shares a manager with the simulator and the controller,
// so its lockstep hop is intra-process.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "inline_executor.h"
#include "virtual_environment_server.h"

namespace aerial_phri {

class VirtualEnvironmentNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
      // All its callbacks on one queue: the inline simulator's thread runs them, else a thread of its own.
      inline_ = InlineExecutor::join(getName(), &nh, &pnh);
      server_.reset(new VirtualEnvironmentServer(nh, pnh));
    } catch (const std::exception& e) {
      NODELET_FATAL("virtual_environment: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<InlineExecutor::Membership> inline_;  // outlives server_ (its subscriptions)
  std::unique_ptr<VirtualEnvironmentServer> server_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::VirtualEnvironmentNodelet, nodelet::Nodelet)
