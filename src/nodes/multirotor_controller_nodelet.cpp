// multirotor_controller as a nodelet, to share a manager with the simulator (intra-process hops).
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "inline_executor.h"

#include "multirotor_controller.h"

namespace aerial_phri {

class MultirotorControllerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
      // All its callbacks on one queue: the inline simulator's thread runs them, else a thread of its own.
      inline_ = InlineExecutor::join(getName(), &nh, &pnh);
      controller_.reset(new MultirotorController(nh, pnh));
    } catch (const std::exception& e) {
      NODELET_FATAL("multirotor_controller refuses to start: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<InlineExecutor::Membership> inline_;  // outlives controller_ (its subscriptions)
  std::unique_ptr<MultirotorController> controller_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::MultirotorControllerNodelet, nodelet::Nodelet)
