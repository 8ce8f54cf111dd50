#pragma once
/**
 * @file participant_nodelet.h
 * @brief The one nodelet wrapper every lockstep participant uses (controller, trajectory,
 *        observer, admittance, recorder, virtual environment): it joins the inline executor
 *        (inline_executor.h) so all the participant's callbacks are on one queue, run by the
 *        inline simulator's thread or else by a thread of its own, and builds the participant on
 *        the nodelet's handles. A participant that refuses to start (bad parameters) is logged
 *        FATAL with its name and the manager's load fails.
 *
 *   class AdmittanceNodelet : public ParticipantNodelet<AdmittanceShaper> {
 *    public:
 *     AdmittanceNodelet() : ParticipantNodelet("admittance") {}
 *   };
 */
#include <exception>
#include <memory>
#include <string>

#include <nodelet/nodelet.h>

#include "inline_executor.h"

namespace aerial_phri {

template <class Participant>
class ParticipantNodelet : public nodelet::Nodelet {
 public:
  /// Unloaded (a killed loader, the end of a run): the nodelet manager waits for callbacks on the
  /// nodelet's own queues only, not on the inline executor's, so first make sure the simulator's
  /// thread is out of (and stays out of) this participant's callbacks, then destroy it, then its
  /// queue (its subscriptions still refer to it while they shut down).
  ~ParticipantNodelet() override {
    if (inline_) inline_->detach();
    participant_.reset();
  }

 protected:
  explicit ParticipantNodelet(const char* name) : name_(name) {}

 private:
  void onInit() override {
    try {
      ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
      inline_ = InlineExecutor::join(getName(), &nh, &pnh);
      participant_.reset(new Participant(nh, pnh));
    } catch (const std::exception& e) {
      NODELET_FATAL("%s refuses to start: %s", name_.c_str(), e.what());
      throw;
    }
  }
  const std::string name_;
  std::unique_ptr<InlineExecutor::Membership> inline_;  // declared first: outlives participant_ (its subscriptions)
  std::unique_ptr<Participant> participant_;
};

}  // namespace aerial_phri
