// The inline lockstep executor's registry (inline_executor.h, docs/executor.md).
#include "inline_executor.h"

#include <chrono>

#include <boost/make_shared.hpp>
#include <ros/console.h>

#include "lockstep_topic.h"

namespace aerial_phri {

namespace {

// Queued to make a thread blocked in CallbackQueue::callAvailable(timeout) return now.
class NoopCallback : public ros::CallbackInterface {
 public:
  CallResult call() override { return Success; }
};

// How often the watchdog looks at the claimer's progress; a member callback that keeps the
// claimer's thread for two looks in a row (2-4 ms) counts as blocked.
constexpr std::chrono::milliseconds kWatchdogPeriod(2);
// A fallback thread re-checks whether it should park at least this often (wake-ups make it sooner).
constexpr double kFallbackWaitS = 0.05;

}  // namespace

class InlineExecutor::Member {
 public:
  std::string name;
  ros::CallbackQueue queue;
  std::mutex service;  // held by whoever runs the queue's callbacks: one thread at a time
  bool gone = false;   // guarded by service: the participant is being destroyed, never run it again
  std::atomic<bool> left{false};
  std::mutex wait_mutex;
  std::condition_variable wait_cv;
  std::atomic<bool> running{true};
  std::thread fallback;

  void wake() { queue.addCallback(boost::make_shared<NoopCallback>(), reinterpret_cast<uint64_t>(this)); }
  void notify() {
    std::lock_guard<std::mutex> l(wait_mutex);
    wait_cv.notify_all();
  }
};

InlineExecutor::Membership::~Membership() { InlineExecutor::instance().leave(member_); }

void InlineExecutor::Membership::detach() { InlineExecutor::instance().leave(member_); }

ros::CallbackQueue* InlineExecutor::Membership::queue() { return &member_->queue; }

InlineExecutor& InlineExecutor::instance() {
  // Leaked on purpose: it must outlive every nodelet, whose unload order at exit is not defined.
  static InlineExecutor* executor = new InlineExecutor;
  return *executor;
}

InlineExecutor::~InlineExecutor() = default;

std::unique_ptr<InlineExecutor::Membership> InlineExecutor::join(const std::string& name, ros::NodeHandle* nh,
                                                                 ros::NodeHandle* pnh) {
  InlineExecutor& ex = instance();
  auto m = std::make_shared<Member>();
  m->name = name;
  if (nh) nh->setCallbackQueue(&m->queue);
  if (pnh) pnh->setCallbackQueue(&m->queue);
  m->fallback = std::thread([&ex, p = m.get()] { ex.fallbackLoop(p); });
  {
    std::lock_guard<std::mutex> l(ex.list_mutex_);
    ex.members_.push_back(m);
    ex.generation_.fetch_add(1, std::memory_order_release);
  }
  return std::unique_ptr<Membership>(new Membership(m));
}

void InlineExecutor::leave(const std::shared_ptr<Member>& m) {
  if (m->left.exchange(true)) return;  // detach() already did
  m->running.store(false);
  m->notify();
  m->wake();
  if (m->fallback.joinable()) m->fallback.join();
  {
    std::lock_guard<std::mutex> l(list_mutex_);
    for (auto it = members_.begin(); it != members_.end(); ++it) {
      if (*it == m) {
        members_.erase(it);
        break;
      }
    }
    generation_.fetch_add(1, std::memory_order_release);
  }
  // The claimer's thread may hold an older snapshot with this member, and may be inside one of its
  // callbacks right now (a nodelet unloaded mid-run): wait for that callback to return, and mark
  // the member so that nobody runs its queue again before the participant is destroyed. Not under
  // list_mutex_: that callback may itself need it (join, size, a stall's wakeAll), and would never
  // return.
  std::lock_guard<std::mutex> g(m->service);
  m->gone = true;
}

void InlineExecutor::fallbackLoop(Member* m) {
  while (m->running.load()) {
    if (inlineWanted()) {  // parked: the claimer's thread services this queue
      std::unique_lock<std::mutex> l(m->wait_mutex);
      m->wait_cv.wait_for(l, std::chrono::milliseconds(100), [&] { return !m->running.load() || !inlineWanted(); });
      continue;
    }
    std::lock_guard<std::mutex> g(m->service);
    m->queue.callAvailable(ros::WallDuration(kFallbackWaitS));
  }
}

void InlineExecutor::wakeAll() {
  std::lock_guard<std::mutex> l(list_mutex_);
  for (const auto& m : members_) {
    m->notify();
    m->wake();
  }
}

bool InlineExecutor::claim(const std::string& by) {
  {
    std::lock_guard<std::mutex> l(list_mutex_);
    if (claimed_.load()) {
      ROS_ERROR("inline executor: %s cannot run participants inline: %s already does in this process", by.c_str(),
                claimer_.c_str());
      return false;
    }
    claimer_ = by;
    stalled_.store(false);
    progress_.store(0);
    claimed_.store(true, std::memory_order_release);
    // A previous run's hand-overs (its stamps) say nothing about this one's messages.
    LockstepTopics::clearRecent();
    LockstepTopics::setActive(true);  // lockstep topics hand messages over directly from now on
    for (const auto& m : members_) m->wake();  // out of callAvailable(timeout): park now
  }
  snapshot_generation_ = ~0ull;
  {
    std::lock_guard<std::mutex> l(watchdog_mutex_);
    watchdog_stop_ = false;
  }
  watchdog_ = std::thread([this] { watchdogLoop(); });
  return true;
}

void InlineExecutor::release() {
  if (!claimed_.load()) return;
  {
    std::lock_guard<std::mutex> l(watchdog_mutex_);
    watchdog_stop_ = true;
  }
  watchdog_cv_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
  LockstepTopics::setActive(false);
  // roscpp alone from now on: a later run in this process (threads, or a restarted clock) must not
  // find this run's stamps in the ring.
  LockstepTopics::clearRecent();
  claimed_.store(false, std::memory_order_release);
  stalled_.store(false);
  wakeAll();
  snapshot_.clear();
  snapshot_generation_ = ~0ull;
  std::lock_guard<std::mutex> l(list_mutex_);
  claimer_.clear();
}

size_t InlineExecutor::size() const {
  std::lock_guard<std::mutex> l(list_mutex_);
  return members_.size();
}

int InlineExecutor::serviceAvailable() {
  const uint64_t g = generation_.load(std::memory_order_acquire);
  if (g != snapshot_generation_) {
    std::lock_guard<std::mutex> l(list_mutex_);
    snapshot_ = members_;
    snapshot_generation_ = generation_.load();
  }
  int serviced = 0;
  for (const auto& m : snapshot_) {
    if (m->queue.isEmpty()) continue;
    // Held by its fallback thread (during or just after a stall): that thread runs it.
    if (!m->service.try_lock()) continue;
    if (m->gone) {
      m->service.unlock();
      continue;
    }
    progress_.fetch_add(1, std::memory_order_release);  // odd: inside this member's callbacks
    m->queue.callAvailable();
    progress_.fetch_add(1, std::memory_order_release);
    m->service.unlock();
    ++serviced;
    if (stalled_.load(std::memory_order_acquire)) {
      // The blocking callback returned: take the others back. Their fallback threads leave
      // callAvailable at the queued no-op and park; until then try_lock skips them.
      stalled_.store(false, std::memory_order_release);
      for (const auto& o : snapshot_) o->wake();
    }
  }
  return serviced;
}

void InlineExecutor::watchdogLoop() {
  uint64_t last = progress_.load();
  std::unique_lock<std::mutex> l(watchdog_mutex_);
  while (!watchdog_stop_) {
    watchdog_cv_.wait_for(l, kWatchdogPeriod);
    if (watchdog_stop_) break;
    const uint64_t p = progress_.load(std::memory_order_acquire);
    if ((p & 1u) && p == last && !stalled_.load()) {
      // The claimer's thread is blocked in one member's callback (e.g. a service call to another
      // member): the other members go back to their fallback threads until it returns.
      stalled_.store(true, std::memory_order_release);
      stalls_.fetch_add(1);
      l.unlock();
      wakeAll();
      l.lock();
    }
    last = p;
  }
}

}  // namespace aerial_phri
