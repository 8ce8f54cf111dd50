// The trajectory player as a nodelet: shares a manager with the simulator and the controller,
// so a lockstep period costs intra-process hops only.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "inline_executor.h"

#include "trajectory_player.h"

namespace aerial_phri {

class TrajectoryNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
      // All its callbacks on one queue: the inline simulator's thread runs them, else a thread of its own.
      inline_ = InlineExecutor::join(getName(), &nh, &pnh);
      player_.reset(new TrajectoryPlayer(nh, pnh));
    } catch (const std::exception& e) {
      NODELET_FATAL("trajectory: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<InlineExecutor::Membership> inline_;  // outlives player_ (its subscriptions)
  std::unique_ptr<TrajectoryPlayer> player_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::TrajectoryNodelet, nodelet::Nodelet)
