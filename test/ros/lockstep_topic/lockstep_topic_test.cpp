// The direct hand-over of lockstep topics (src/nodes/lockstep/lockstep_topic.h, docs/executor.md): while a
// simulator runs inline, a message reaches this process's LockstepSubscribers as the same object,
// once, with this process as its publisher, and roscpp's header.seq count goes on; roscpp still
// carries it to other processes (a relay here) and carries other processes' messages in; a plain
// in-process ros::Subscriber takes the topic off the hand-over and gets every message; typed queues
// deeper than the ring are refused; the ring is cleared on release and on a time jump.
// Run by lockstep_topic.test, which starts two topic_tools relays: /lt/watched -> /lt/watched_out
// (an outside subscriber) and /lt/foreign_src -> /lt/foreign (an outside publisher).
#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "../../../src/nodes/lockstep/inline_executor.h"
#include "../../../src/nodes/lockstep/lockstep_topic.h"
#include "../../../src/nodes/lockstep/lockstep_topic_shape_shifter.h"
#include "../../../src/nodes/simulator/multirotor_sim_any_stamped.h"

namespace aerial_phri {
namespace {

using Msg = geometry_msgs::PointStamped;

boost::shared_ptr<Msg const> makeMsg(int k) {
  auto m = boost::make_shared<Msg>();
  m->header.stamp = ros::Time(0, 2000000u * static_cast<uint32_t>(k + 1));
  m->point.x = k;
  return m;
}

/// Services q until pred() holds or 5 s of wall time pass.
template <class Pred>
bool spinUntil(ros::CallbackQueue& q, Pred pred) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(5.0);
  while (!pred() && ros::WallTime::now() < until && ros::ok()) q.callAvailable(ros::WallDuration(0.01));
  return pred();
}

/// Services q for a further 0.3 s (anything still in flight arrives).
void settle(ros::CallbackQueue& q) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(0.3);
  while (ros::WallTime::now() < until) q.callAvailable(ros::WallDuration(0.01));
}

struct Received {
  std::vector<boost::shared_ptr<Msg const>> msgs;
  std::vector<std::string> publishers;
  void operator()(const ros::MessageEvent<Msg const>& e) {
    msgs.push_back(e.getConstMessage());
    publishers.push_back(e.getPublisherName());
  }
};

class LockstepTopicTest : public ::testing::Test {
 protected:
  void SetUp() override { nh_.setCallbackQueue(&q_); }
  void TearDown() override { LockstepTopics::setActive(false); }
  ros::CallbackQueue q_;
  ros::NodeHandle nh_;
};

TEST_F(LockstepTopicTest, HandsOverTheSameObjectOnceWhileActive) {
  LockstepPublisher<Msg> pub(nh_, "/lt/solo", 10);
  Received got;
  auto sub = LockstepSubscriber::subscribe<Msg>(nh_, "/lt/solo", 10,
                                                boost::function<void(const ros::MessageEvent<Msg const>&)>(boost::ref(got)));
  ASSERT_TRUE(spinUntil(q_, [&] { return pub.getNumSubscribers() == 1; })) << "no intra-process link";
  ros::PublicationPtr publication = ros::TopicManager::instance()->lookupPublication("/lt/solo");
  ASSERT_TRUE(publication);
  const uint32_t seq0 = publication->getSequence();

  LockstepTopics::setActive(true);
  std::vector<boost::shared_ptr<Msg const>> sent;
  for (int k = 0; k < 50; ++k) {
    sent.push_back(makeMsg(k));
    pub.publish(sent.back());
    q_.callAvailable();  // as the inline simulator does between states
  }
  settle(q_);
  ASSERT_EQ(got.msgs.size(), 50u) << "every message handed over exactly once";
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(got.msgs[k].get(), sent[k].get()) << "message " << k << " is not the published object";
    EXPECT_EQ(got.publishers[k], ros::this_node::getName());
  }
  // Nobody outside this process listens: roscpp did not carry it, but counted it, so header.seq
  // goes on as before.
  EXPECT_EQ(publication->getSequence() - seq0, 50u);
  EXPECT_EQ(LockstepTopics::foreignSubscribers("/lt/solo"), 0u);
  std::printf("[lockstep_topic] active, in-process only: %zu of 50 handed over (same object), seq +%u\n",
              got.msgs.size(), publication->getSequence() - seq0);

  // A plain ros::Subscriber in this process (a user's nodelet in the simulator's manager): the
  // topic goes through roscpp while it is there, so it gets every message, and the
  // LockstepSubscriber still gets each once (roscpp's own copy, the same object).
  Received plain_got;
  ros::Subscriber plain = nh_.subscribe<Msg>(
      "/lt/solo", 10, boost::function<void(const ros::MessageEvent<Msg const>&)>(boost::ref(plain_got)));
  got = Received();
  sent.clear();
  for (int k = 0; k < 50; ++k) {
    sent.push_back(makeMsg(100 + k));
    pub.publish(sent.back());
    q_.callAvailable();
  }
  settle(q_);
  EXPECT_EQ(LockstepTopics::foreignSubscribers("/lt/solo"), 1u) << "the plain subscriber was not counted";
  ASSERT_EQ(plain_got.msgs.size(), 50u) << "the plain in-process subscriber must get every message";
  ASSERT_EQ(got.msgs.size(), 50u) << "the LockstepSubscriber: each once";
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(plain_got.msgs[k].get(), sent[k].get());
    EXPECT_EQ(got.msgs[k].get(), sent[k].get());
  }
  // (header.seq is roscpp's own business here: it counts only what it serializes, and both
  // subscribers take the object.)
  std::printf("[lockstep_topic] active, a plain in-process subscriber: it got %zu of 50, the LockstepSubscriber "
              "%zu of 50 (hand-over off for the topic)\n", plain_got.msgs.size(), got.msgs.size());

  // It goes: the hand-over is back on at the next message.
  plain.shutdown();
  got = Received();
  pub.publish(makeMsg(200));
  settle(q_);
  EXPECT_EQ(LockstepTopics::foreignSubscribers("/lt/solo"), 0u);
  ASSERT_EQ(got.msgs.size(), 1u);
  EXPECT_EQ(got.msgs[0]->point.x, 200);

  // Inactive (threads executor, or no simulator): plain roscpp for everyone.
  LockstepTopics::setActive(false);
  plain_got = Received();
  plain = nh_.subscribe<Msg>("/lt/solo", 10, boost::function<void(const ros::MessageEvent<Msg const>&)>(boost::ref(plain_got)));
  got = Received();
  for (int k = 0; k < 20; ++k) {
    pub.publish(makeMsg(k));
    q_.callAvailable();  // within the subscriptions' queue size of 10
  }
  ASSERT_TRUE(spinUntil(q_, [&] { return got.msgs.size() >= 20 && plain_got.msgs.size() >= 20; }))
      << got.msgs.size() << " and " << plain_got.msgs.size() << " of 20";
  settle(q_);
  EXPECT_EQ(got.msgs.size(), 20u);
  EXPECT_EQ(plain_got.msgs.size(), 20u);
}

TEST_F(LockstepTopicTest, RefusesTypedQueuesDeeperThanTheRing) {
  auto cb = boost::function<void(const ros::MessageEvent<Msg const>&)>([](const ros::MessageEvent<Msg const>&) {});
  for (uint32_t depth : {LockstepTopics::kRing + 1, 0u}) {
    try {
      LockstepSubscriber::subscribe<Msg>(nh_, "/lt/deep", depth, cb);
      ADD_FAILURE() << "queue_size " << depth << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      std::printf("[lockstep_topic] queue_size %u refused: %s\n", depth, e.what());
      EXPECT_NE(what.find("/lt/deep"), std::string::npos) << what;
      EXPECT_NE(what.find("queue_size " + std::to_string(depth)), std::string::npos) << what;
      EXPECT_NE(what.find(std::to_string(LockstepTopics::kRing)), std::string::npos) << what;
    }
  }
  // The ring's depth itself is fine, and so is any depth for a converting subscriber (a new
  // object per message, roscpp's copy recognised by its stamp): the recorder queues 10000.
  EXPECT_TRUE(LockstepSubscriber::subscribe<Msg>(nh_, "/lt/deep", LockstepTopics::kRing, cb));
  EXPECT_TRUE(LockstepSubscriber::subscribe<AnyStamped>(
      nh_, "/lt/deep", 10000, boost::function<void(const ros::MessageEvent<AnyStamped const>&)>(
                                  [](const ros::MessageEvent<AnyStamped const>&) {})));
}

TEST_F(LockstepTopicTest, RingClearedOnReleaseAndOnATimeJump) {
  // A stamp-only subscriber (the simulator's answers) recognises roscpp's copy of a message handed
  // over directly by its stamp. A stale ring would swallow new messages that carry an old stamp.
  LockstepPublisher<Msg> pub(nh_, "/lt/ring", 10);
  std::vector<ros::Time> stamps;
  auto any = LockstepSubscriber::subscribe<AnyStamped>(
      nh_, "/lt/ring", 100, boost::function<void(const ros::MessageEvent<AnyStamped const>&)>(
                                [&](const ros::MessageEvent<AnyStamped const>& e) { stamps.push_back(e.getConstMessage()->stamp); }));
  ASSERT_TRUE(spinUntil(q_, [&] { return pub.getNumSubscribers() == 1; }));
  InlineExecutor& ex = InlineExecutor::instance();
  ASSERT_TRUE(ex.claim("lockstep_topic_test"));
  for (int k = 0; k < 5; ++k) pub.publish(makeMsg(k));
  settle(q_);
  ASSERT_EQ(stamps.size(), 5u) << "handed over";
  // The run ends; the next one (threads: roscpp alone) restarts the clock.
  ex.release();
  stamps.clear();
  for (int k = 0; k < 5; ++k) pub.publish(makeMsg(k));
  ASSERT_TRUE(spinUntil(q_, [&] { return stamps.size() >= 5; })) << "after release: " << stamps.size() << " of 5";
  settle(q_);
  EXPECT_EQ(stamps.size(), 5u);

  // Inline again: hand over t_0..t_4, then a plain subscriber appears (roscpp alone for the topic)
  // and the clock restarts: roscpp's copies of the new t_0..t_4 must reach the subscriber.
  ASSERT_TRUE(ex.claim("lockstep_topic_test"));
  stamps.clear();
  for (int k = 0; k < 5; ++k) pub.publish(makeMsg(k));
  settle(q_);
  ASSERT_EQ(stamps.size(), 5u);
  size_t plain_count = 0;
  ros::Subscriber plain = nh_.subscribe<Msg>("/lt/ring", 10, boost::function<void(const boost::shared_ptr<Msg const>&)>(
                                                                 [&](const boost::shared_ptr<Msg const>&) { ++plain_count; }));
  stamps.clear();
  for (int k = 0; k < 5; ++k) pub.publish(makeMsg(k));
  ASSERT_TRUE(spinUntil(q_, [&] { return stamps.size() >= 5 && plain_count >= 5; }))
      << "after a time jump: " << stamps.size() << " of 5 (plain subscriber " << plain_count << ")";
  settle(q_);
  EXPECT_EQ(stamps.size(), 5u);
  EXPECT_EQ(plain_count, 5u);
  ex.release();
  std::printf("[lockstep_topic] ring cleared: after release 5 of 5 old stamps delivered through roscpp, after a "
              "time jump 5 of 5\n");
}

TEST_F(LockstepTopicTest, OutsideSubscriberGetsEveryMessageOnce) {
  LockstepPublisher<Msg> pub(nh_, "/lt/watched", 100);
  Received got, outside;
  auto sub = LockstepSubscriber::subscribe<Msg>(nh_, "/lt/watched", 100,
                                                boost::function<void(const ros::MessageEvent<Msg const>&)>(boost::ref(got)));
  ros::Subscriber out = nh_.subscribe<Msg>(
      "/lt/watched_out", 100, boost::function<void(const ros::MessageEvent<Msg const>&)>(boost::ref(outside)));
  // The in-process link and the relay's; the relay advertises its output once it saw a message.
  ASSERT_TRUE(spinUntil(q_, [&] { return pub.getNumSubscribers() >= 2; })) << "the relay did not subscribe";
  ASSERT_TRUE(spinUntil(q_, [&] {
    if (outside.msgs.empty()) pub.publish(makeMsg(-1));
    return !outside.msgs.empty();
  })) << "nothing came back through the relay";
  settle(q_);
  got = Received();
  outside = Received();
  // A slow relay (a loaded machine, a sanitizer build) may still deliver warm-up probes (x = -1)
  // after this reset: they are not the test's messages, so they are counted out.
  auto real = [](const Received& r) {
    std::vector<boost::shared_ptr<Msg const>> v;
    for (const auto& m : r.msgs)
      if (m->point.x >= 0) v.push_back(m);
    return v;
  };
  LockstepTopics::setActive(true);
  std::vector<boost::shared_ptr<Msg const>> sent;
  // One message in flight at a time: the relay (topic_tools, queues of 10) drops what it cannot
  // keep up with, and under load a fixed pause was not enough (15 of 50 lost once). What is tested
  // is that the hand-over still serves the outside subscriber, not the relay's throughput.
  for (int k = 0; k < 50; ++k) {
    sent.push_back(makeMsg(k));
    pub.publish(sent.back());
    ASSERT_TRUE(spinUntil(q_, [&] { return real(outside).size() >= static_cast<size_t>(k + 1); }))
        << "message " << k << " did not come back through the relay (outside got " << real(outside).size() << ")";
  }
  settle(q_);
  std::printf("[lockstep_topic] late warm-up probes counted out: %zu outside, %zu in-process\n",
              outside.msgs.size() - real(outside).size(), got.msgs.size() - real(got).size());
  got.msgs = real(got);
  outside.msgs = real(outside);
  // In this process: once each (roscpp's copy of a handed-over message is dropped).
  ASSERT_EQ(got.msgs.size(), 50u);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(got.msgs[k].get(), sent[k].get());
  // Outside: all of them, in order (the relay numbers header.seq itself: that roscpp's count of
  // ours goes on is checked in the other tests).
  ASSERT_EQ(outside.msgs.size(), 50u);
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(outside.msgs[k]->header.stamp, sent[k]->header.stamp);
    EXPECT_EQ(outside.msgs[k]->point.x, k);
  }
  std::printf("[lockstep_topic] active, relay outside: in-process %zu of 50 (no duplicate), outside %zu of 50\n",
              got.msgs.size(), outside.msgs.size());
}

TEST_F(LockstepTopicTest, OutsidePublisherStillReachesASubscriber) {
  LockstepPublisher<Msg> own(nh_, "/lt/foreign", 10);  // an in-process publisher too: the channel is live
  Received got;
  auto sub = LockstepSubscriber::subscribe<Msg>(nh_, "/lt/foreign", 10,
                                                boost::function<void(const ros::MessageEvent<Msg const>&)>(boost::ref(got)));
  ros::Publisher src = nh_.advertise<Msg>("/lt/foreign_src", 10);
  ASSERT_TRUE(spinUntil(q_, [&] { return src.getNumSubscribers() >= 1; })) << "the relay did not subscribe";
  // The relay advertises its output once it saw a message.
  ASSERT_TRUE(spinUntil(q_, [&] {
    if (got.msgs.empty()) src.publish(makeMsg(-1));
    return !got.msgs.empty();
  })) << "nothing came in through the relay";
  settle(q_);
  got = Received();
  LockstepTopics::setActive(true);
  for (int k = 0; k < 5; ++k) src.publish(makeMsg(100 + k));
  own.publish(makeMsg(7));
  ASSERT_TRUE(spinUntil(q_, [&] { return got.msgs.size() >= 6; }));
  settle(q_);
  ASSERT_EQ(got.msgs.size(), 6u);
  int foreign = 0;
  for (size_t i = 0; i < got.msgs.size(); ++i) {
    if (got.publishers[i] != ros::this_node::getName()) {
      ++foreign;
      EXPECT_EQ(got.publishers[i], "/relay_in") << "a foreign message must name its publisher";
    }
  }
  EXPECT_EQ(foreign, 5);
}

TEST_F(LockstepTopicTest, StampOnlyAndSerializedSubscribersConvert) {
  LockstepPublisher<Msg> pub(nh_, "/lt/convert", 10);
  std::vector<ros::Time> stamps;
  std::vector<boost::shared_ptr<topic_tools::ShapeShifter const>> shapes;
  auto any = LockstepSubscriber::subscribe<AnyStamped>(
      nh_, "/lt/convert", 10, boost::function<void(const ros::MessageEvent<AnyStamped const>&)>(
                                  [&](const ros::MessageEvent<AnyStamped const>& e) { stamps.push_back(e.getConstMessage()->stamp); }));
  auto ss = LockstepSubscriber::subscribe<topic_tools::ShapeShifter>(
      nh_, "/lt/convert", 10,
      boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)>(
          [&](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) { shapes.push_back(e.getConstMessage()); }));
  ASSERT_TRUE(spinUntil(q_, [&] { return pub.getNumSubscribers() == 1; }));
  ros::PublicationPtr publication = ros::TopicManager::instance()->lookupPublication("/lt/convert");
  LockstepTopics::setActive(true);
  const uint32_t seq = publication->getSequence();
  auto m = makeMsg(3);
  pub.publish(m);
  settle(q_);
  ASSERT_EQ(stamps.size(), 1u);
  EXPECT_EQ(stamps[0], m->header.stamp);
  ASSERT_EQ(shapes.size(), 1u);
  EXPECT_EQ(shapes[0]->getDataType(), "geometry_msgs/PointStamped");
  EXPECT_EQ(shapes[0]->getMD5Sum(), ros::message_traits::md5sum<Msg>());
  // The bytes roscpp would give a serializing subscriber: the message with the publication's seq.
  Msg expected = *m;
  expected.header.seq = seq;
  std::vector<uint8_t> want(ros::serialization::serializationLength(expected)), have(shapes[0]->size());
  ros::serialization::OStream os(want.data(), static_cast<uint32_t>(want.size()));
  ros::serialization::serialize(os, expected);
  ros::serialization::OStream hs(have.data(), static_cast<uint32_t>(have.size()));
  shapes[0]->write(hs);
  EXPECT_EQ(have, want);
  const auto back = shapes[0]->instantiate<Msg>();
  ASSERT_TRUE(back);
  EXPECT_EQ(back->point.x, 3.0);
}

}  // namespace
}  // namespace aerial_phri

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "lockstep_topic_test");
  ros::NodeHandle keep_alive;
  return RUN_ALL_TESTS();
}
