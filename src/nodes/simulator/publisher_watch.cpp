// PublisherWatch: publisher_watch.h.
#include "publisher_watch.h"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include <ros/master.h>
#include <ros/network.h>
#include <ros/this_node.h>
#include <xmlrpcpp/XmlRpc.h>

namespace aerial_phri {

struct PublisherWatch::Shared {
  GoneCallback on_gone;
  std::chrono::duration<double> period;
  std::mutex mutex;  // guards watched and stopped; held while on_gone runs
  std::condition_variable wake;
  std::set<std::pair<std::string, std::string>> watched;  // (topic, node)
  bool stopped = false;
};

namespace {

using Watched = std::set<std::pair<std::string, std::string>>;

/// The master's publishers of each watched topic: false if the master did not answer.
bool masterPublishers(const Watched& watched, std::set<std::pair<std::string, std::string>>* listed) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeArray || payload.size() < 1) return false;
  XmlRpc::XmlRpcValue& pubs = payload[0];  // [[topic, [node, ...]], ...]
  if (pubs.getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
  std::set<std::string> topics;
  for (const auto& w : watched) topics.insert(w.first);
  for (int i = 0; i < pubs.size(); ++i) {
    XmlRpc::XmlRpcValue& entry = pubs[i];
    if (entry.getType() != XmlRpc::XmlRpcValue::TypeArray || entry.size() < 2) continue;
    if (entry[0].getType() != XmlRpc::XmlRpcValue::TypeString || entry[1].getType() != XmlRpc::XmlRpcValue::TypeArray)
      continue;
    const std::string topic = entry[0];
    if (topics.count(topic) == 0) continue;
    for (int j = 0; j < entry[1].size(); ++j)
      if (entry[1][j].getType() == XmlRpc::XmlRpcValue::TypeString)
        listed->emplace(topic, static_cast<std::string>(entry[1][j]));
  }
  return true;
}

/// Whether `node`'s process answers the slave API (getPid), as `rosnode ping` asks. A node the
/// master cannot look up counts as answering (it is then gone from the master's list next poll).
bool answers(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return true;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeString) return true;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return true;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue ping_args, ping_result;
  ping_args[0] = ros::this_node::getName();
  const bool ok = client.execute("getPid", ping_args, ping_result) && !client.isFault();
  client.close();
  return ok;
}

void poll(const std::shared_ptr<PublisherWatch::Shared>& s) {
  std::unique_lock<std::mutex> lock(s->mutex);
  while (!s->stopped) {
    s->wake.wait_for(lock, s->period, [&] { return s->stopped; });
    if (s->stopped || s->watched.empty()) {
      if (!s->stopped) s->wake.wait(lock, [&] { return s->stopped || !s->watched.empty(); });
      continue;
    }
    const Watched watched = s->watched;
    lock.unlock();  // the calls below may take a while; watch() and the destructor must not wait
    std::set<std::pair<std::string, std::string>> listed;
    std::vector<std::pair<std::pair<std::string, std::string>, std::string>> gone;
    if (masterPublishers(watched, &listed)) {
      std::set<std::string> dead, alive;
      for (const auto& w : watched) {
        if (listed.count(w) == 0) {
          gone.push_back({w, "no longer publishes on " + w.first + " (it exited, was stopped or unadvertised)"});
          continue;
        }
        if (alive.count(w.second) != 0) continue;
        if (dead.count(w.second) == 0) (answers(w.second) ? alive : dead).insert(w.second);
        if (dead.count(w.second) != 0)
          gone.push_back({w, "does not answer the ROS slave API any more (killed without unregistering?)"});
      }
    }
    lock.lock();
    for (const auto& g : gone) {
      if (s->stopped) break;
      if (s->watched.erase(g.first) == 0) continue;
      s->on_gone(g.first.first, g.first.second, g.second);
    }
  }
}

}  // namespace

PublisherWatch::PublisherWatch(GoneCallback on_gone, double poll_period_s) : shared_(std::make_shared<Shared>()) {
  shared_->on_gone = std::move(on_gone);
  shared_->period = std::chrono::duration<double>(poll_period_s > 0.0 ? poll_period_s : 0.2);
  // Detached, holding the shared state: a slave-API call to a host that went away can block for
  // the TCP time-out, and stopping the simulator must not wait for it.
  std::thread([s = shared_] { poll(s); }).detach();
}

PublisherWatch::~PublisherWatch() {
  std::lock_guard<std::mutex> lock(shared_->mutex);  // on_gone runs under it: none after this
  shared_->stopped = true;
  shared_->wake.notify_all();
}

void PublisherWatch::watch(const std::string& topic, const std::string& node) {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  if (shared_->watched.emplace(topic, node).second) shared_->wake.notify_all();
}

}  // namespace aerial_phri
