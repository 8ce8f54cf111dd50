// The virtual environment as a nodelet: shares a manager with the simulator and the controller,
// so its lockstep hop is intra-process.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "virtual_environment_server.h"

namespace aerial_phri {

class VirtualEnvironmentNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      server_.reset(new VirtualEnvironmentServer(getNodeHandle(), getPrivateNodeHandle()));
    } catch (const std::exception& e) {
      NODELET_FATAL("virtual_environment: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<VirtualEnvironmentServer> server_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::VirtualEnvironmentNodelet, nodelet::Nodelet)
