// Board time -> host time: one stamp per board sample, latency jitter removed, resync on a jump,
// never ahead of the host clock (integer nanoseconds), absurd board times refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "aerial_phri/bridge/board_clock.h"

using namespace aerial_phri::bridge;

namespace {
int64_t ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
int64_t stamp(BoardClock& c, uint64_t board_usec, int64_t host_ns) {
  int64_t out = -1;
  EXPECT_TRUE(c.toHostNs(board_usec, host_ns, &out));
  return out;
}
}  // namespace

TEST(BridgeBoardClock, TracksTheLeastDelayedMessage) {
  BoardClock c({0.1});
  // Board clock = host clock - 100 s; link latency 3, 1, 2, 1.5, 4 ms.
  const double lat[] = {0.003, 0.001, 0.002, 0.0015, 0.004};
  for (int k = 0; k < 5; ++k) stamp(c, uint64_t(1e6 * (0.002 * k)), ns(100.0 + 0.002 * k + lat[k]));
  EXPECT_NEAR(c.offset(), 100.001, 1e-9);
  // Slower messages do not move it: their stamps are the sample time, not the arrival time.
  EXPECT_EQ(stamp(c, 20000, ns(100.0 + 0.020 + 0.004)), ns(100.021));
  // Two messages of one board sample get one stamp whatever their arrival.
  EXPECT_EQ(stamp(c, 30000, ns(100.033)), stamp(c, 30000, ns(100.037)));
  // A faster one lowers it: a stamp is never ahead of the host clock at arrival.
  EXPECT_LE(stamp(c, 40000, ns(100.0 + 0.040 + 0.0002)), ns(100.0 + 0.040 + 0.0002));
  EXPECT_NEAR(c.offset(), 100.0002, 1e-9);
  EXPECT_EQ(c.resyncs(), 0u);
}

TEST(BridgeBoardClock, ResynchronisesOnABoardReboot) {
  BoardClock c({0.1});
  stamp(c, 5000000, ns(50.0));  // board 5 s
  stamp(c, 5002000, ns(50.002));
  EXPECT_EQ(stamp(c, 1000, ns(50.004)), ns(50.004));  // board restarted at 0
  EXPECT_EQ(c.resyncs(), 1u);
}

TEST(BridgeBoardClock, NeverAheadOfTheHostClockAtAnyBoardTime) {
  // Given board times anywhere in the accepted range (boot time, UNIX time, up to kMaxBoardUsec)
  // and a host clock at 2026 UNIX time, when messages arrive with random latency, then no stamp is
  // ever ahead of the host clock at its arrival (the issue: 2^63 us gave stamps 1.4 ms ahead in
  // double seconds), and one board sample keeps one stamp.
  std::mt19937_64 rng(5);
  const uint64_t bases[] = {0ull, 1ull << 40, 1767000000000000ull /* UNIX us */, (1ull << 52) + 1,
                            BoardClock::kMaxBoardUsec - 10000000ull};
  int64_t worst_ahead = INT64_MIN;
  for (uint64_t base : bases) {
    BoardClock c({0.1});
    const int64_t host0 = ns(1.767e9);
    for (int k = 0; k < 2000; ++k) {
      const uint64_t board = base + 2000ull * k + (rng() % 7);  // odd microseconds too
      const int64_t host = host0 + 2000000ll * k + static_cast<int64_t>(rng() % 3000000);  // 0..3 ms late
      const int64_t s = stamp(c, board, host);
      worst_ahead = std::max(worst_ahead, s - host);
      EXPECT_LE(s, host) << "board " << board;
    }
  }
  std::printf("worst stamp - host clock at arrival: %lld ns (bound: <= 0)\n", static_cast<long long>(worst_ahead));
}

TEST(BridgeBoardClock, RefusesBoardTimesBeyondTheRange) {
  BoardClock c({0.1});
  int64_t out = 42;
  EXPECT_FALSE(c.toHostNs(1ull << 63, ns(100.0), &out));  // the held-out board's 2^63 us
  EXPECT_FALSE(c.toHostNs(BoardClock::kMaxBoardUsec + 1, ns(100.0), &out));
  EXPECT_FALSE(c.toHostNs(1000, -1, &out));
  EXPECT_EQ(out, 42);
  EXPECT_FALSE(c.synced());  // a refused time leaves the clock as it was
  EXPECT_TRUE(c.toHostNs(BoardClock::kMaxBoardUsec, ns(100.0), &out));
  EXPECT_EQ(out, ns(100.0));
}
