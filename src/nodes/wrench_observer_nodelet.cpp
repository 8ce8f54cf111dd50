// wrench_observer as a nodelet, to share a manager with the simulator and the controller.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "inline_executor.h"

#include "wrench_observer.h"

namespace aerial_phri {

class WrenchObserverNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
      // All its callbacks on one queue: the inline simulator's thread runs them, else a thread of its own.
      inline_ = InlineExecutor::join(getName(), &nh, &pnh);
      observer_.reset(new WrenchObserverNode(nh, pnh));
    } catch (const std::exception& e) {
      NODELET_FATAL("wrench_observer refuses to start: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<InlineExecutor::Membership> inline_;  // outlives observer_ (its subscriptions)
  std::unique_ptr<WrenchObserverNode> observer_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::WrenchObserverNodelet, nodelet::Nodelet)
