// lockstep_recorder as a nodelet, in the simulator's manager (intra-process messages).
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "inline_executor.h"

#include "lockstep_recorder.h"

namespace aerial_phri {

class LockstepRecorderNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      // One queue, run by one thread at a time (inline_executor.h), so messages are written in the
      // order they arrived and a state is answered only after everything before it is written.
      ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
      // All its callbacks on one queue: the inline simulator's thread runs them, else a thread of its own.
      inline_ = InlineExecutor::join(getName(), &nh, &pnh);
      recorder_.reset(new LockstepRecorder(nh, pnh));
    } catch (const std::exception& e) {
      NODELET_FATAL("lockstep_recorder refuses to start: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<InlineExecutor::Membership> inline_;  // outlives recorder_ (its subscriptions)
  std::unique_ptr<LockstepRecorder> recorder_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::LockstepRecorderNodelet, nodelet::Nodelet)
