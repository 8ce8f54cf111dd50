// The process-wide table of lockstep topics (lockstep_topic.h, docs/executor.md).
#include "lockstep_topic.h"

#include <algorithm>
#include <atomic>
#include <unordered_map>

#include <boost/thread/mutex.hpp>
#include <ros/console.h>
#include <ros/subscription.h>

namespace aerial_phri {

namespace {

// roscpp keeps one Subscription per topic and process with one callback per ros::Subscriber, and
// counts all of them as a single intra-process link of the publication; the count of callbacks
// (Subscription::getNumCallbacks, public) is reachable only through the TopicManager's private
// list, and reading it safely needs the Subscription's private callback lock. Both are named here
// by the explicit-instantiation rule (C++17 [temp.explicit]/14: access is not checked for names in
// an explicit instantiation), against the installed roscpp headers: a roscpp without these members
// fails to compile here rather than miscount.
template <class Tag, typename Tag::type Member>
struct RoscppMember {
  friend typename Tag::type member(Tag) { return Member; }
};
struct SubsMutexTag {
  using type = boost::mutex ros::TopicManager::*;
  friend type member(SubsMutexTag);
};
struct SubscriptionsTag {
  using type = ros::L_Subscription ros::TopicManager::*;
  friend type member(SubscriptionsTag);
};
struct CallbacksMutexTag {
  using type = boost::mutex ros::Subscription::*;
  friend type member(CallbacksMutexTag);
};
template struct RoscppMember<SubsMutexTag, &ros::TopicManager::subs_mutex_>;
template struct RoscppMember<SubscriptionsTag, &ros::TopicManager::subscriptions_>;
template struct RoscppMember<CallbacksMutexTag, &ros::Subscription::callbacks_mutex_>;

/// roscpp's subscription of a topic in this process (null: none).
ros::SubscriptionPtr findSubscription(const std::string& topic) {
  ros::TopicManager& tm = *ros::TopicManager::instance();
  boost::mutex::scoped_lock l(tm.*member(SubsMutexTag()));
  for (const ros::SubscriptionPtr& s : tm.*member(SubscriptionsTag()))
    if (!s->isDropped() && s->getName() == topic) return s;
  return {};
}

/// Its callbacks: one per ros::Subscriber of the process, LockstepSubscribers' included.
size_t callbacksOf(ros::Subscription& s) {
  boost::mutex::scoped_lock l(s.*member(CallbacksMutexTag()));
  return s.getNumCallbacks();
}

std::atomic<bool> g_active{false};

}  // namespace

class LockstepTopics::Channel {
 public:
  explicit Channel(std::string t) : topic(std::move(t)) {}
  const std::string topic;
  std::mutex mutex;
  std::vector<LockstepSink*> sinks;  // guarded by mutex
  // Messages handed over directly that roscpp may still deliver a copy of (the same pointer). A
  // typed LockstepSubscriber's roscpp queue holds at most kRing of them (subscribe() refuses
  // deeper), so a copy older than this many messages has already been dropped by roscpp.
  std::array<boost::shared_ptr<void const>, kRing> recent;  // guarded by mutex; kept alive so no address is reused
  std::array<ros::Time, kRing> recent_stamps;                // guarded by mutex: their header stamps
  size_t next = 0;                                           // guarded by mutex
  ros::Time newest;  // guarded by mutex: the newest stamp handed over (an older one: the clock restarted)
  // Set once anything was handed over: until then (threads executor, no inline simulator in this
  // process) roscpp's messages pass without a look at the ring.
  std::atomic<bool> used{false};
  // Foreign subscribers (lockstep_topic.h): guarded by mutex.
  ros::SubscriptionPtr subscription;  // roscpp's, looked up once per Subscription it creates
  int changing = 0;                   // LockstepSubscribers of this topic being set up or taken down
  size_t foreign = 0;                 // last count

  void clearRing() {  // mutex held
    for (auto& r : recent) r.reset();
    for (auto& t : recent_stamps) t = ros::Time();
    next = 0;
    newest = ros::Time();
  }
  /// roscpp's callbacks on the topic beyond our sinks (mutex held). While a LockstepSubscriber of it
  /// is half set up or half gone, the two counts do not match: the last count stands.
  size_t countForeign() {
    if (changing > 0) return foreign;
    // Found while a sink (so its roscpp callback) exists, it stays roscpp's live subscription of the
    // topic until the last sink goes (removeSink forgets it then).
    if (!subscription) subscription = findSubscription(topic);
    const size_t callbacks = subscription ? callbacksOf(*subscription) : 0;
    return callbacks > sinks.size() ? callbacks - sinks.size() : 0;
  }
};

namespace {
using Table = std::unordered_map<std::string, std::shared_ptr<LockstepTopics::Channel>>;
std::mutex& tableMutex() {
  static std::mutex* m = new std::mutex;
  return *m;
}
Table& table() {
  // Leaked on purpose, like the inline executor: nodelets' unload order at exit is not defined.
  static Table* t = new Table;
  return *t;
}
}  // namespace

std::shared_ptr<LockstepTopics::Channel> LockstepTopics::channel(const std::string& resolved_topic) {
  std::lock_guard<std::mutex> l(tableMutex());
  auto& c = table()[resolved_topic];
  if (!c) c = std::make_shared<Channel>(resolved_topic);
  return c;
}

bool LockstepTopics::active() { return g_active.load(std::memory_order_acquire); }

void LockstepTopics::setActive(bool on) { g_active.store(on, std::memory_order_release); }

void LockstepTopics::clearRecent() {
  std::lock_guard<std::mutex> l(tableMutex());
  for (auto& entry : table()) {
    Channel& c = *entry.second;
    std::lock_guard<std::mutex> cl(c.mutex);
    c.clearRing();
    c.used.store(false, std::memory_order_release);
  }
}

size_t LockstepTopics::foreignSubscribers(const std::string& resolved_topic) {
  std::shared_ptr<Channel> c;
  {
    std::lock_guard<std::mutex> l(tableMutex());
    auto it = table().find(resolved_topic);
    if (it == table().end()) return 0;
    c = it->second;
  }
  std::lock_guard<std::mutex> l(c->mutex);
  return c->foreign;
}

void LockstepTopics::addSink(Channel& c, LockstepSink* s) {
  std::lock_guard<std::mutex> l(c.mutex);
  c.sinks.push_back(s);
}

void LockstepTopics::removeSink(Channel& c, LockstepSink* s) {
  std::lock_guard<std::mutex> l(c.mutex);
  c.sinks.erase(std::remove(c.sinks.begin(), c.sinks.end(), s), c.sinks.end());
  if (c.sinks.empty()) {  // roscpp may drop its subscription now and make a new one later
    c.subscription.reset();
    c.foreign = 0;
  }
}

void LockstepTopics::beginChange(Channel& c) {
  std::lock_guard<std::mutex> l(c.mutex);
  ++c.changing;
}

void LockstepTopics::endChange(Channel& c) {
  std::lock_guard<std::mutex> l(c.mutex);
  --c.changing;
}

size_t LockstepTopics::deliver(Channel& c, const LockstepMessage& m) {
  size_t was = 0, now = 0;
  size_t handed = 0;
  bool restarted = false;
  {
    std::lock_guard<std::mutex> l(c.mutex);
    if (c.sinks.empty()) return 0;
    // A stamp older than one handed over before: the clock restarted (a new run in this process).
    // The old stamps would make roscpp's copy of a new message with such a stamp look handed over.
    if (m.stamp < c.newest) {
      c.clearRing();
      restarted = true;
    }
    was = c.foreign;
    now = c.foreign = c.countForeign();
    if (now == 0) {
      if (m.stamp > c.newest) c.newest = m.stamp;
      c.recent[c.next] = m.msg;
      c.recent_stamps[c.next] = m.stamp;
      c.next = (c.next + 1) % kRing;
      c.used.store(true, std::memory_order_release);
      for (LockstepSink* s : c.sinks) s->deliver(m);
      handed = c.sinks.size();
    }
  }
  if (restarted)
    ROS_DEBUG("lockstep topic %s: stamp %.3f s is older than one handed over before (clock restarted): ring cleared",
              c.topic.c_str(), m.stamp.toSec());
  if (now > 0 && was == 0)
    ROS_WARN("lockstep topic %s: %zu subscriber(s) in this process not through LockstepSubscriber (a plain "
             "ros::Subscriber, e.g. a nodelet of this manager): direct hand-over off for this topic, its messages go "
             "through roscpp so that subscriber gets every one (docs/executor.md)", c.topic.c_str(), now);
  else if (now == 0 && was > 0)
    ROS_INFO("lockstep topic %s: no plain in-process subscriber any more: direct hand-over on again", c.topic.c_str());
  return handed;
}

bool LockstepTopics::handedOver(Channel& c, const void* msg, const ros::Time* stamp) {
  if (!c.used.load(std::memory_order_acquire)) return false;
  std::lock_guard<std::mutex> l(c.mutex);
  for (size_t i = 0; i < kRing; ++i) {
    if (!c.recent[i]) continue;
    if (c.recent[i].get() == msg || (stamp && c.recent_stamps[i] == *stamp)) return true;
  }
  return false;
}

}  // namespace aerial_phri
