// The inline executor's registry (src/nodes/lockstep/inline_executor.h, docs/executor.md), without a
// master: a member that leaves while the claimer's thread runs one of its callbacks waits for that
// callback, and must not hold the registry's list lock while it waits (issue 20: the callback may
// need that lock itself, e.g. to ask the registry's size, and the two threads would wait for each
// other for ever).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <thread>

#include <boost/make_shared.hpp>
#include <gtest/gtest.h>
#include <ros/callback_queue.h>

#include "../../../src/nodes/lockstep/inline_executor.h"

namespace aerial_phri {
namespace {

/// A member callback that, run on the claimer's thread, waits until the member is leaving and then
/// asks the registry for its size (which takes the list lock).
class NeedsListLock : public ros::CallbackInterface {
 public:
  NeedsListLock(std::thread::id claimer, std::atomic<int>* state) : claimer_(claimer), state_(state) {}
  CallResult call() override {
    if (std::this_thread::get_id() != claimer_) {  // its fallback thread got it first: try again
      state_->store(-1);
      return Success;
    }
    state_->store(1);  // inside, on the claimer's thread
    while (state_->load() != 2) std::this_thread::yield();  // the leaver has called detach()
    // Give the leaver time to reach its wait for this callback (before the fix: under the list lock).
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    size_ = InlineExecutor::instance().size();
    state_->store(3);
    return Success;
  }
  size_t size_ = 0;

 private:
  std::thread::id claimer_;
  std::atomic<int>* state_;
};

TEST(InlineExecutor, LeaveDoesNotWaitUnderTheListLock) {
  InlineExecutor& ex = InlineExecutor::instance();
  auto membership = InlineExecutor::join("leaver", nullptr, nullptr);
  std::atomic<int> state{0};
  std::atomic<bool> claimer_done{false};
  // The claimer (the simulator's thread): claims, then runs the member's callback inline.
  std::packaged_task<bool()> claimer_task([&] {
    if (!ex.claim("inline_executor_test")) return false;
    auto cb = boost::make_shared<NeedsListLock>(std::this_thread::get_id(), &state);
    for (int tries = 0; tries < 100 && state.load() != 3; ++tries) {
      state.store(0);
      membership->queue()->addCallback(cb);
      // Until the callback ran somewhere (its fallback thread may still be leaving callAvailable).
      while (state.load() == 0) ex.serviceAvailable();
      while (state.load() == 1 || state.load() == 2) std::this_thread::yield();  // the other thread runs it
    }
    claimer_done = true;
    return state.load() == 3;
  });
  std::future<bool> claimer_result = claimer_task.get_future();
  std::thread claimer(std::move(claimer_task));
  // The leaver (a nodelet unloaded mid-run): once the callback runs inline, leave.
  while (state.load() != 1 && !claimer_done.load()) std::this_thread::yield();
  ASSERT_EQ(state.load(), 1) << "the callback never ran on the claimer's thread";
  std::packaged_task<void()> leaver_task([&] {
    state.store(2);
    membership->detach();
  });
  std::future<void> left = leaver_task.get_future();
  std::thread leaver(std::move(leaver_task));
  // Both must finish; before the fix they waited for each other for ever (the test's only wall-clock
  // figure: a deadlock detector far above the 0.2 s the callback sleeps).
  const bool finished = left.wait_for(std::chrono::seconds(30)) == std::future_status::ready &&
                        claimer_result.wait_for(std::chrono::seconds(30)) == std::future_status::ready;
  if (!finished) {
    std::fprintf(stderr, "[inline_executor] deadlock: leave() waits for the callback, the callback for the list "
                         "lock (state %d)\n", state.load());
    std::fflush(stderr);
    std::_Exit(1);  // the two threads cannot be joined
  }
  leaver.join();
  claimer.join();
  EXPECT_TRUE(claimer_result.get());
  EXPECT_EQ(ex.size(), 0u) << "the member is still in the registry";
  ex.release();
  std::printf("[inline_executor] a member left while its callback ran inline and asked the registry's size: "
              "no deadlock, registry empty after\n");
}

}  // namespace
}  // namespace aerial_phri
