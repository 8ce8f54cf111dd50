#pragma once
/**
 * @file lockstep_topic.h
 * @brief Publishers and subscriptions of the lockstep topics (state, answers) that hand messages
 *        between the participants of one process directly while the inline executor runs
 *        (docs/executor.md, "Direct hand-over"), and are plain roscpp otherwise.
 *
 * Inline, the simulator's thread runs every participant of its manager; what is left of a period's
 * cost is roscpp's intra-process path (per message and subscriber: a deserializer, a subscription
 * queue, the callback queue's locks and condition variable, a message event with its connection
 * header; an answer the simulator reads only the stamp of is even serialized). While the
 * simulator holds the InlineExecutor, a LockstepPublisher instead queues its message, as the same
 * shared pointer, straight on the callback queue of every LockstepSubscriber of its topic in this
 * process (the queue of the participant that subscribed, so whoever services that participant runs
 * it, as before), and publishes through roscpp only if someone else subscribes: another process
 * (rostopic, rviz, a Python recorder, a participant run as a node) or more than one in-process
 * link. A participant still receives everything other processes publish on the topic through its
 * roscpp subscription (a foreign publisher is seen and rejected exactly as before); roscpp's
 * copy of a message already handed over directly is recognised and dropped: by its address, or,
 * for a subscriber that converts (stamp-only, ShapeShifter: roscpp serializes for it and delivers
 * from its poll thread, possibly a period late), as this process's message with that stamp.
 *
 * The callbacks see the same message and the same publisher name (this process's node name, as
 * roscpp's intra-process path gives) in either mode, so a run is identical with or without the
 * direct hand-over (test/ros/executor/executor_identical.test).
 *
 * Foreign in-process subscribers: roscpp counts every subscription of a topic in one process as
 * one link, so a plain ros::Subscriber in the simulator's manager (a nodelet of your own, not
 * through LockstepSubscriber) is invisible to the publisher's link count. Each hand-over compares
 * roscpp's callbacks on the topic with this process's LockstepSubscribers of it; while there are
 * more, the topic is not handed over at all (one named ROS_WARN; its messages go through roscpp as
 * without the hand-over, so that subscriber gets every one) until they match again.
 *
 * The ring of recently handed-over messages (how roscpp's copies are recognised) is cleared on
 * claim and release (InlineExecutor) and when a topic's stamps go back (a restarted clock). A typed
 * LockstepSubscriber must not queue more than the ring holds (kRing): subscribe() throws
 * std::invalid_argument naming the topic and both depths.
 */
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include <boost/function.hpp>
#include <boost/make_shared.hpp>
#include <ros/callback_queue_interface.h>
#include <ros/message_event.h>
#include <ros/node_handle.h>
#include <ros/publication.h>
#include <ros/publisher.h>
#include <ros/serialization.h>
#include <ros/subscriber.h>
#include <ros/this_node.h>
#include <ros/topic_manager.h>

namespace aerial_phri {

/// A message as a publisher hands it over, type-erased; a subscriber of another type (the
/// simulator's stamp-only answers, a recorder's ShapeShifter) converts it (LockstepConvert).
struct LockstepMessage {
  boost::shared_ptr<void const> msg;
  const std::type_info* type = nullptr;
  ros::Time stamp;  // header.stamp
  uint32_t seq = 0;  // header.seq as roscpp writes it into a serialized copy (the publication's count)
  bool header_first = false;  // the message starts with its std_msgs/Header (roscpp patches seq only then)
  const char* datatype = "";
  const char* md5sum = "";
  const char* definition = "";
  uint32_t (*serialized_length)(const void* msg) = nullptr;
  void (*serialize)(const void* msg, uint8_t* buffer, uint32_t length) = nullptr;
};

/// How a subscriber of type M takes a message handed over directly: the same object if the types
/// match; specialised for AnyStamped (multirotor_sim_any_stamped.h) and ShapeShifter
/// (lockstep_topic_shape_shifter.h). Null: cannot take it (the sink warns once).
template <class M>
struct LockstepConvert {
  /// roscpp's copies reach this subscriber as the published object (recognised by address), so its
  /// roscpp queue must not outlast the ring (LockstepTopics::kRing). Converting specialisations: false.
  static constexpr bool kSameObject = true;
  static boost::shared_ptr<M const> from(const LockstepMessage& m) {
    if (!m.type || *m.type != typeid(M)) return {};
    return boost::static_pointer_cast<M const>(m.msg);
  }
  /// The header stamp of a message roscpp delivered, if this type is a converted one (roscpp's copy
  /// is then a new object, not recognisable by its address). The same type: false.
  static bool convertedStamp(const M&, ros::Time*) { return false; }
};

/// One in-process subscriber of a topic, as the topic's publishers see it.
class LockstepSink {
 public:
  virtual ~LockstepSink() = default;
  /// Queues the message on the subscriber's callback queue (never runs it here).
  virtual void deliver(const LockstepMessage& m) = 0;
};

/// The process-wide table of lockstep topics (lockstep_topic.cpp, in the inline executor's shared
/// library so every nodelet library of a manager sees the same one).
class LockstepTopics {
 public:
  class Channel;
  /// Messages per topic whose roscpp copies are recognised (and dropped) after a direct hand-over.
  static constexpr uint32_t kRing = 128;
  /// The channel of a resolved topic name (created on first use, never freed).
  static std::shared_ptr<Channel> channel(const std::string& resolved_topic);
  /// True while a simulator of this process runs its participants inline (InlineExecutor::claim).
  static bool active();
  static void setActive(bool on);
  /// Forgets every topic's recently handed-over messages (InlineExecutor claim and release: a run
  /// that follows may restart the clock, and a stale stamp would drop roscpp's copy of a new message).
  static void clearRecent();
  /// Subscribers of a topic in this process that are not LockstepSubscribers, as last counted by a
  /// hand-over on it (0 before the first); while > 0 the topic is not handed over.
  static size_t foreignSubscribers(const std::string& resolved_topic);

  // Channel operations (a Channel's layout stays in the .cpp).
  static void addSink(Channel& c, LockstepSink* s);
  static void removeSink(Channel& c, LockstepSink* s);
  /// Brackets a LockstepSubscriber's set-up or shut-down (its sink and its roscpp callback come and
  /// go one after the other): meanwhile the foreign count keeps its last value.
  static void beginChange(Channel& c);
  static void endChange(Channel& c);
  /// Hands m to every sink; returns how many there were (0: nobody in this process listens, or a
  /// foreign in-process subscriber is there: then the publisher goes through roscpp alone).
  static size_t deliver(Channel& c, const LockstepMessage& m);
  /// Whether msg was handed over directly lately (roscpp's copy of it is then dropped): the same
  /// object, or, for a converted copy (stamp given), a message of this process with that stamp.
  static bool handedOver(Channel& c, const void* msg, const ros::Time* stamp);
};

/// roscpp's publisher plus the direct hand-over (see the file comment).
template <class M>
class LockstepPublisher {
 public:
  LockstepPublisher() = default;
  LockstepPublisher(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size, bool latch = false)
      : pub_(nh.advertise<M>(topic, queue_size, latch)),
        channel_(latch ? nullptr : LockstepTopics::channel(nh.resolveName(topic))),
        publication_(ros::TopicManager::instance()->lookupPublication(pub_.getTopic())) {}

  void publish(const boost::shared_ptr<M const>& msg) const {
    size_t sinks = 0;
    if (channel_ && LockstepTopics::active()) {
      LockstepMessage m;
      m.msg = msg;
      m.type = &typeid(M);
      m.stamp = msg->header.stamp;
      m.datatype = ros::message_traits::datatype<M>();
      m.md5sum = ros::message_traits::md5sum<M>();
      m.definition = ros::message_traits::definition<M>();
      m.serialized_length = &serializedLength;
      m.serialize = &serializeInto;
      m.seq = publication_ ? publication_->getSequence() : 0;
      m.header_first = ros::message_traits::hasHeader<M>();
      sinks = LockstepTopics::deliver(*channel_, m);
    }
    // The in-process subscribers just got it (their roscpp subscriptions are one intra-process
    // link); anyone beyond that gets it from roscpp. Skipped, roscpp's sequence still counts the
    // message (as roscpp does for a message nobody receives), so header.seq is the same either way.
    if (sinks == 0 || subscriberLinks() > 1u)
      pub_.publish(msg);
    else if (publication_)
      publication_->incrementSequence();
  }
  void publish(const boost::shared_ptr<M>& msg) const { publish(boost::shared_ptr<M const>(msg)); }
  void publish(const M& msg) const { publish(boost::make_shared<M const>(msg)); }

  uint32_t getNumSubscribers() const { return subscriberLinks(); }
  std::string getTopic() const { return pub_.getTopic(); }
  explicit operator bool() const { return static_cast<bool>(pub_); }

 private:
  /// roscpp's count (every in-process subscription of the topic together is one link), from our
  /// publication directly: ros::Publisher's looks the topic up by name each time.
  uint32_t subscriberLinks() const {
    return publication_ ? publication_->getNumSubscribers() : pub_.getNumSubscribers();
  }
  static uint32_t serializedLength(const void* msg) {
    return ros::serialization::serializationLength(*static_cast<const M*>(msg));
  }
  static void serializeInto(const void* msg, uint8_t* buffer, uint32_t length) {
    ros::serialization::OStream s(buffer, length);
    ros::serialization::serialize(s, *static_cast<const M*>(msg));
  }

  ros::Publisher pub_;
  std::shared_ptr<LockstepTopics::Channel> channel_;  // null: latched (roscpp only)
  ros::PublicationPtr publication_;  // roscpp's (pub_ keeps it alive): its links and header.seq count
};

/// roscpp's subscription plus the direct hand-over (see the file comment). Copies share one
/// subscription, like ros::Subscriber; the last one unsubscribes.
class LockstepSubscriber {
 public:
  LockstepSubscriber() = default;

  template <class M>
  static LockstepSubscriber subscribe(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                                      const boost::function<void(const ros::MessageEvent<M const>&)>& callback,
                                      const ros::TransportHints& hints = ros::TransportHints()) {
    const std::string resolved = nh.resolveName(topic);
    // roscpp keeps up to queue_size copies (0: unbounded); older than the ring, a copy of a message
    // handed over directly would no longer be recognised and would run a second time.
    if (LockstepConvert<M>::kSameObject && (queue_size == 0 || queue_size > LockstepTopics::kRing))
      throw std::invalid_argument("lockstep topic " + resolved + ": subscriber queue_size " +
                                  (queue_size == 0 ? std::string("0 (unbounded)") : std::to_string(queue_size)) +
                                  " is deeper than the direct hand-over's ring of " +
                                  std::to_string(LockstepTopics::kRing) +
                                  " messages (roscpp's older copies would be delivered twice): use 1.." +
                                  std::to_string(LockstepTopics::kRing));
    LockstepSubscriber s;
    auto channel = LockstepTopics::channel(resolved);
    LockstepTopics::beginChange(*channel);
    struct EndChange {
      LockstepTopics::Channel& c;
      ~EndChange() { LockstepTopics::endChange(c); }
    } end_change{*channel};
    auto sink = std::make_shared<Sink<M>>(channel, nh.getCallbackQueue(), callback);
    // roscpp's copy of a message handed over directly: already delivered.
    boost::function<void(const ros::MessageEvent<M const>&)> from_ros =
        [channel, callback](const ros::MessageEvent<M const>& e) {
          // A converted copy comes from roscpp's poll thread, possibly a period late.
          ros::Time stamp;
          const bool converted = e.getPublisherName() == ros::this_node::getName() &&
                                 LockstepConvert<M>::convertedStamp(*e.getConstMessage(), &stamp);
          if (LockstepTopics::handedOver(*channel, e.getConstMessage().get(), converted ? &stamp : nullptr)) return;
          callback(e);
        };
    s.impl_ = std::make_shared<Impl>(channel);
    s.impl_->sink = sink;
    s.impl_->sub = nh.subscribe<M>(topic, queue_size, from_ros, ros::VoidConstPtr(), hints);
    return s;
  }
  /// Member-function callbacks taking the message or its event.
  template <class M, class T>
  static LockstepSubscriber subscribe(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                                      void (T::*fp)(const boost::shared_ptr<M const>&), T* obj,
                                      const ros::TransportHints& hints = ros::TransportHints()) {
    return subscribe<M>(nh, topic, queue_size,
                        boost::function<void(const ros::MessageEvent<M const>&)>(
                            [fp, obj](const ros::MessageEvent<M const>& e) { (obj->*fp)(e.getConstMessage()); }),
                        hints);
  }
  template <class M, class T>
  static LockstepSubscriber subscribe(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                                      void (T::*fp)(const ros::MessageEvent<M const>&), T* obj,
                                      const ros::TransportHints& hints = ros::TransportHints()) {
    return subscribe<M>(nh, topic, queue_size,
                        boost::function<void(const ros::MessageEvent<M const>&)>(
                            [fp, obj](const ros::MessageEvent<M const>& e) { (obj->*fp)(e); }),
                        hints);
  }

  uint32_t getNumPublishers() const { return impl_ ? impl_->sub.getNumPublishers() : 0; }
  std::string getTopic() const { return impl_ ? impl_->sub.getTopic() : std::string(); }
  /// Ends the subscription for every copy (as ros::Subscriber::shutdown does).
  void shutdown() {
    if (impl_) impl_->close();
    impl_.reset();
  }
  explicit operator bool() const { return impl_ && static_cast<bool>(impl_->sub); }

 private:
  /// The sink and the roscpp subscription, shared by copies; the last copy takes both down.
  struct Impl {
    explicit Impl(std::shared_ptr<LockstepTopics::Channel> c) : channel(std::move(c)) {}
    ~Impl() { close(); }
    void close() {
      LockstepTopics::beginChange(*channel);
      sink.reset();  // first: no more direct deliveries, pending ones removed from the queue
      sub.shutdown();
      LockstepTopics::endChange(*channel);
    }
    std::shared_ptr<LockstepTopics::Channel> channel;
    std::shared_ptr<LockstepSink> sink;
    ros::Subscriber sub;
  };

  /// A direct delivery waiting on the subscriber's queue.
  template <class M>
  class Call : public ros::CallbackInterface {
   public:
    Call(boost::shared_ptr<M const> msg, const boost::function<void(const ros::MessageEvent<M const>&)>* callback,
         const boost::shared_ptr<ros::M_string>* header)
        : msg_(std::move(msg)), callback_(callback), header_(header) {}
    CallResult call() override {
      // The sink outlives this call: it removes its pending calls (removeByID) before it goes.
      (*callback_)(ros::MessageEvent<M const>(msg_, *header_, ros::Time::now(), false,
                                              typename ros::MessageEvent<M const>::CreateFunction()));
      return Success;
    }

   private:
    boost::shared_ptr<M const> msg_;
    const boost::function<void(const ros::MessageEvent<M const>&)>* callback_;
    const boost::shared_ptr<ros::M_string>* header_;
  };

  template <class M>
  class Sink : public LockstepSink {
   public:
    Sink(std::shared_ptr<LockstepTopics::Channel> channel, ros::CallbackQueueInterface* queue,
         boost::function<void(const ros::MessageEvent<M const>&)> callback)
        : channel_(std::move(channel)), queue_(queue), callback_(std::move(callback)),
          header_(boost::make_shared<ros::M_string>()) {
      // What roscpp's intra-process path gives a callback: this process is the publisher.
      (*header_)["callerid"] = ros::this_node::getName();
      (*header_)["type"] = ros::message_traits::datatype<M>();
      (*header_)["md5sum"] = ros::message_traits::md5sum<M>();
      LockstepTopics::addSink(*channel_, this);
    }
    ~Sink() override {
      LockstepTopics::removeSink(*channel_, this);
      queue_->removeByID(reinterpret_cast<uint64_t>(this));
    }
    void deliver(const LockstepMessage& m) override {
      boost::shared_ptr<M const> msg = LockstepConvert<M>::from(m);
      if (!msg) {
        warnType(m);
        return;
      }
      queue_->addCallback(boost::make_shared<Call<M>>(std::move(msg), &callback_, &header_),
                          reinterpret_cast<uint64_t>(this));
    }

   private:
    void warnType(const LockstepMessage& m) {
      if (warned_) return;
      warned_ = true;
      ROS_ERROR("lockstep topic: a publisher of this process hands over %s, a subscriber expects %s: not delivered",
                m.datatype, ros::message_traits::datatype<M>());
    }
    std::shared_ptr<LockstepTopics::Channel> channel_;
    ros::CallbackQueueInterface* queue_;
    boost::function<void(const ros::MessageEvent<M const>&)> callback_;
    boost::shared_ptr<ros::M_string> header_;
    bool warned_ = false;
  };

  std::shared_ptr<Impl> impl_;
};

}  // namespace aerial_phri
