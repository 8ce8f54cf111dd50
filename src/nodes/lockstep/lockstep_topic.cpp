// The process-wide table of lockstep topics (lockstep_topic.h, docs/executor.md).
#include "lockstep_topic.h"

#include <algorithm>
#include <atomic>
#include <unordered_map>

namespace aerial_phri {

namespace {
// Messages handed over directly that roscpp may still deliver a copy of (the same pointer). A
// roscpp subscription queue holds at most its queue size of them; typed lockstep subscriptions
// use at most 100, so a copy older than this many messages has already been dropped by roscpp.
constexpr size_t kRecent = 128;
std::atomic<bool> g_active{false};
}  // namespace

class LockstepTopics::Channel {
 public:
  std::mutex mutex;
  std::vector<LockstepSink*> sinks;  // guarded by mutex
  std::array<boost::shared_ptr<void const>, kRecent> recent;  // guarded by mutex; kept alive so no address is reused
  std::array<ros::Time, kRecent> recent_stamps;                // guarded by mutex: their header stamps
  size_t next = 0;
  // Set once anything was handed over: until then (threads executor, no inline simulator in this
  // process) roscpp's messages pass without a look at the ring.
  std::atomic<bool> used{false};
};

std::shared_ptr<LockstepTopics::Channel> LockstepTopics::channel(const std::string& resolved_topic) {
  static std::mutex mutex;
  // Leaked on purpose, like the inline executor: nodelets' unload order at exit is not defined.
  static auto* table = new std::unordered_map<std::string, std::shared_ptr<Channel>>;
  std::lock_guard<std::mutex> l(mutex);
  auto& c = (*table)[resolved_topic];
  if (!c) c = std::make_shared<Channel>();
  return c;
}

bool LockstepTopics::active() { return g_active.load(std::memory_order_acquire); }

void LockstepTopics::setActive(bool on) { g_active.store(on, std::memory_order_release); }

void LockstepTopics::addSink(Channel& c, LockstepSink* s) {
  std::lock_guard<std::mutex> l(c.mutex);
  c.sinks.push_back(s);
}

void LockstepTopics::removeSink(Channel& c, LockstepSink* s) {
  std::lock_guard<std::mutex> l(c.mutex);
  c.sinks.erase(std::remove(c.sinks.begin(), c.sinks.end(), s), c.sinks.end());
}

size_t LockstepTopics::deliver(Channel& c, const LockstepMessage& m) {
  std::lock_guard<std::mutex> l(c.mutex);
  if (c.sinks.empty()) return 0;
  c.recent[c.next] = m.msg;
  c.recent_stamps[c.next] = m.stamp;
  c.next = (c.next + 1) % kRecent;
  c.used.store(true, std::memory_order_release);
  for (LockstepSink* s : c.sinks) s->deliver(m);
  return c.sinks.size();
}

bool LockstepTopics::handedOver(Channel& c, const void* msg, const ros::Time* stamp) {
  if (!c.used.load(std::memory_order_acquire)) return false;
  std::lock_guard<std::mutex> l(c.mutex);
  for (size_t i = 0; i < kRecent; ++i) {
    if (!c.recent[i]) continue;
    if (c.recent[i].get() == msg || (stamp && c.recent_stamps[i] == *stamp)) return true;
  }
  return false;
}

}  // namespace aerial_phri
