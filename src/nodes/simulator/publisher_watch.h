#pragma once
/**
 * @file publisher_watch.h
 * @brief Tells when a node that published on a topic is gone: how the simulator learns that the
 *        hand behind a held push left (docs/conventions.md, "A push is a hand").
 *
 * A node is gone from a topic when the ROS master no longer lists it among the topic's publishers
 * (it exited, was stopped with Ctrl-C, or unadvertised the topic), or when the master still lists
 * it but its process no longer answers the ROS slave API (it was killed without unregistering,
 * e.g. `kill -9` or a crash: what `rosnode cleanup` looks for). roscpp keeps a link to such a
 * publisher and retries it for ever, so the subscription alone cannot tell.
 *
 * Polls on its own thread, only while something is watched: one master call per poll
 * (getSystemState) and one slave-API call (getPid) per watched node the master still lists. A
 * master that does not answer is not taken as anyone being gone.
 */
#include <functional>
#include <memory>
#include <string>

namespace aerial_phri {

class PublisherWatch {
 public:
  /// Called on the watch's thread, once per (topic, node) found gone (then no longer watched);
  /// `why` says how it was found ("no longer publishes", "does not answer ..."). Never called once
  /// the destructor has returned.
  using GoneCallback = std::function<void(const std::string& topic, const std::string& node, const std::string& why)>;

  /// `poll_period_s` (s, wall time, > 0): how often the watched nodes are looked at.
  explicit PublisherWatch(GoneCallback on_gone, double poll_period_s = 0.2);
  /// Stops the polling; does not wait for a slave-API call to an unreachable host to time out.
  ~PublisherWatch();
  PublisherWatch(const PublisherWatch&) = delete;
  PublisherWatch& operator=(const PublisherWatch&) = delete;

  /// Watches `node` (a node name, as MessageEvent::getPublisherName()) on `topic` (resolved name)
  /// until it is gone. Thread-safe; watching a pair already watched does nothing.
  void watch(const std::string& topic, const std::string& node);

  struct Shared;  // state shared with the polling thread (publisher_watch.cpp)

 private:
  std::shared_ptr<Shared> shared_;
};

}  // namespace aerial_phri
