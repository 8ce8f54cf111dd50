#pragma once
/**
 * @file inline_executor.h
 * @brief The inline lockstep executor (docs/executor.md): a process-wide registry of the callback
 *        queues of lockstep participants that live in the simulator's nodelet manager, so the
 *        simulator's own thread can run their callbacks right after it published a state,
 *        instead of waking a manager worker per participant and hop.
 *
 * Participant side (every participant nodelet, unconditionally, before it subscribes):
 *
 *   ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
 *   inline_ = InlineExecutor::join(getName(), &nh, &pnh);   // all its callbacks on one queue
 *   participant_.reset(new Participant(nh, pnh));
 *
 * (declare `inline_` before the participant so the participant, and its subscriptions, go first.)
 * The member's queue carries every callback of the participant (subscriptions, services, timers),
 * so they never run concurrently, as on the nodelet's single-threaded queue. Whoever services it
 * holds the member's service lock: either the member's own fallback thread (no inline simulator
 * in this process, a simulator with `~executor: threads`, before a simulator claimed or after its
 * run ended), or the simulator's thread once it claimed the registry. Load order does not matter:
 * a member that joins after the claim is serviced inline from then on.
 *
 * Simulator side (its loop thread only): claim() at start, serviceAvailable() after publishing a
 * state (repeat while it returns > 0 and the barrier is not complete), release() when the run ends.
 *
 * Blocking callbacks: a member callback that waits for another member (the trajectory player's
 * blocking takeoff/land service call to the controller) would deadlock the simulator's thread. A
 * watchdog thread notices that the simulator's thread has been inside one member's callbacks for
 * more than a few ms and hands every other member back to its fallback thread until that callback
 * returns ("stall"); the lockstep protocol makes the results independent of who runs a callback.
 */
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <ros/callback_queue.h>
#include <ros/node_handle.h>

namespace aerial_phri {

class InlineExecutor {
 public:
  /// One participant's queue and its fallback thread. Destroying the handle join() returned
  /// leaves the registry (stops the fallback thread); the queue lives on while the simulator's
  /// thread still holds it.
  class Member;
  class Membership {
   public:
    explicit Membership(std::shared_ptr<Member> m) : member_(std::move(m)) {}
    ~Membership();
    Membership(const Membership&) = delete;
    Membership& operator=(const Membership&) = delete;
    ros::CallbackQueue* queue();
    /// Leaves the registry now and waits until no thread runs this member's callbacks any more;
    /// none will again. Call it before destroying the participant whose callbacks are on the
    /// queue (a nodelet unloaded during a run); the queue itself lives until this handle goes.
    void detach();

   private:
    std::shared_ptr<Member> member_;
  };

  static InlineExecutor& instance();

  /// Participant side: a fresh queue for all of this participant's callbacks, set on *nh and
  /// *pnh (either may be null). Serviced by its fallback thread until a simulator claims.
  static std::unique_ptr<Membership> join(const std::string& name, ros::NodeHandle* nh, ros::NodeHandle* pnh);

  /// Simulator side. claim(): from now on the caller's thread services every member (present and
  /// future); false (and nothing changes) if another simulator of this process holds the claim.
  bool claim(const std::string& by);
  /// Hands every member back to its fallback thread (the run ended). Only the claimer calls it.
  void release();
  /// Runs the available callbacks of every member no fallback thread holds; returns how many
  /// member queues had callbacks (0: nothing to do). Only the claimer's thread calls it.
  int serviceAvailable();
  /// Members in the registry now (for the simulator's start-up log).
  size_t size() const;
  /// Times a member callback blocked the simulator's thread long enough to hand the others back.
  uint64_t stalls() const { return stalls_.load(); }

 private:
  InlineExecutor() = default;
  ~InlineExecutor();
  void leave(const std::shared_ptr<Member>& m);
  void fallbackLoop(Member* m);
  void watchdogLoop();
  /// Wakes every member's fallback thread (it re-reads whether it should service or park).
  void wakeAll();
  bool inlineWanted() const { return claimed_.load(std::memory_order_acquire) && !stalled_.load(std::memory_order_acquire); }

  mutable std::mutex list_mutex_;
  std::vector<std::shared_ptr<Member>> members_;  // guarded by list_mutex_
  std::atomic<uint64_t> generation_{0};           // bumped on join/leave
  std::string claimer_;                           // guarded by list_mutex_

  // Claimer's thread only:
  std::vector<std::shared_ptr<Member>> snapshot_;
  uint64_t snapshot_generation_ = ~0ull;

  std::atomic<bool> claimed_{false}, stalled_{false};
  std::atomic<uint64_t> progress_{0};  // odd while the claimer's thread is inside a member's callbacks
  std::atomic<uint64_t> stalls_{0};
  std::thread watchdog_;
  std::mutex watchdog_mutex_;
  std::condition_variable watchdog_cv_;
  bool watchdog_stop_ = false;  // guarded by watchdog_mutex_
};

}  // namespace aerial_phri
