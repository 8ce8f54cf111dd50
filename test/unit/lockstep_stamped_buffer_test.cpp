// StampedBuffer (include/aerial_phri/lockstep/stamped_buffer.h): the input rules of every
// lockstep participant: depth, same-stamp replace, out-of-order drop, restart on a confirmed time
// jump, newest strictly before t_k.
#include <gtest/gtest.h>

#include "aerial_phri/lockstep/stamped_buffer.h"

using aerial_phri::lockstep::StampedBuffer;
using Insertion = StampedBuffer<int>::Insertion;

namespace {
constexpr int64_t kPeriod = 2000000;  // 2 ms in ns: the simulator's period
}

TEST(StampedBuffer, NewestStrictlyBeforeTheState) {
  StampedBuffer<int> b(8);
  EXPECT_EQ(b.newestBefore(5 * kPeriod), nullptr);  // nothing yet
  for (int k = 0; k < 4; ++k) EXPECT_EQ(b.insert(k * kPeriod, k), Insertion::kAppended);
  // State t_3: the answer to t_2 (the one stamped t_3 is already there and must not be used).
  ASSERT_NE(b.newestBefore(3 * kPeriod), nullptr);
  EXPECT_EQ(b.newestBefore(3 * kPeriod)->value, 2);
  EXPECT_EQ(b.newestBefore(100 * kPeriod)->value, 3);
  EXPECT_EQ(b.newestBefore(0), nullptr);  // nothing before the first
  EXPECT_EQ(b.newest()->stamp_ns, 3 * kPeriod);
}

TEST(StampedBuffer, DepthDropsTheOldest) {
  StampedBuffer<int> b(3);
  for (int k = 0; k < 10; ++k) b.insert(k * kPeriod, k);
  EXPECT_EQ(b.size(), 3u);
  EXPECT_EQ(b.newestBefore(8 * kPeriod)->value, 7);
  EXPECT_EQ(b.newestBefore(7 * kPeriod), nullptr);  // t_6 fell out
}

TEST(StampedBuffer, SameStampReplaces) {
  StampedBuffer<int> b(8);
  b.insert(kPeriod, 1);
  EXPECT_EQ(b.insert(kPeriod, 42), Insertion::kReplaced);
  EXPECT_EQ(b.size(), 1u);
  EXPECT_EQ(b.newest()->value, 42);
}

TEST(StampedBuffer, OutOfOrderIsDroppedUnlessTheClockWentBack) {
  const int64_t tolerance = 500000000;  // 0.5 s
  StampedBuffer<int> b(8, tolerance);
  for (int k = 0; k < 5; ++k) b.insert(1000 * kPeriod + k * kPeriod, k);
  int asked = 0;
  auto went_back = [&](int64_t newest) {
    ++asked;
    EXPECT_EQ(newest, 1004 * kPeriod);
    return true;
  };
  // One period late: out of order, whatever the clock says (never asked).
  EXPECT_EQ(b.insert(1003 * kPeriod - 1, -1, went_back), Insertion::kDroppedOutOfOrder);
  EXPECT_EQ(asked, 0);
  // Older than the tolerance but the clock did not go back: a foreign or stale message.
  EXPECT_EQ(b.insert(0, -2, [](int64_t) { return false; }), Insertion::kDroppedOutOfOrder);
  EXPECT_EQ(b.insert(0, -2), Insertion::kDroppedOutOfOrder);  // no predicate: never a jump
  EXPECT_EQ(b.size(), 5u);
  // The clock went back (the simulator restarted): the buffer restarts from this entry.
  EXPECT_EQ(b.insert(0, 7, went_back), Insertion::kRestarted);
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(b.size(), 1u);
  EXPECT_EQ(b.newestBefore(kPeriod)->value, 7);
  EXPECT_EQ(b.newestBefore(0), nullptr);
}

TEST(StampedBuffer, ResetAndBadSettings) {
  StampedBuffer<int> b(2);
  b.insert(1, 1);
  b.reset();
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.insert(0, 0), Insertion::kAppended);  // after a reset any stamp is new
  EXPECT_THROW(StampedBuffer<int>(0), std::invalid_argument);
  EXPECT_THROW(StampedBuffer<int>(4, -1), std::invalid_argument);
}
