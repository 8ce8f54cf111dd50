// ATTITUDE_QUATERNION + LOCAL_POSITION_NED paired by board time, in either arrival order.
#include <gtest/gtest.h>

#include "aerial_phri/bridge/attitude_position_pairer.h"

using namespace aerial_phri::bridge;

namespace {
LocalPositionNed pos(float x) { return {x, 0, 0, 0, 0, 0}; }
AttitudeNed att() { return AttitudeNed(); }
}  // namespace

TEST(BridgeAttitudePositionPairer, PositionFirstPairsAtOnce) {
  AttitudePositionPairer p({20});
  AttitudePositionPairer::Pair out;
  EXPECT_FALSE(p.addPosition(10, pos(1.0f), &out));
  ASSERT_TRUE(p.addAttitude(10, att(), &out));
  EXPECT_EQ(out.position_ms, 10u);
  EXPECT_EQ(out.position.x, 1.0f);
}

TEST(BridgeAttitudePositionPairer, AttitudeFirstWaitsForItsOwnPosition) {
  // Given a board that sends each cycle's attitude before its position (the held-out board's
  // order), when both arrive, then each attitude is paired with the position of its own board
  // time, not the previous cycle's (the old behaviour: one cycle old).
  AttitudePositionPairer p({20});
  AttitudePositionPairer::Pair out;
  for (uint32_t k = 1; k <= 50; ++k) {
    const uint32_t t = 4 * k;
    EXPECT_FALSE(p.addAttitude(t, att(), &out)) << "paired with the previous cycle's position at " << t;
    ASSERT_TRUE(p.addPosition(t, pos(float(k)), &out)) << t;
    EXPECT_EQ(out.attitude_ms, t);
    EXPECT_EQ(out.position_ms, t);
    EXPECT_EQ(out.position.x, float(k));
  }
  EXPECT_EQ(p.superseded(), 0u);
  EXPECT_EQ(p.skewDropped(), 0u);
}

TEST(BridgeAttitudePositionPairer, OwnSampleTimesPairWithTheClosestPosition) {
  // PX4 stamps the two with their own sample times: attitude 50 Hz, position 30 Hz.
  AttitudePositionPairer p({20});
  AttitudePositionPairer::Pair out;
  EXPECT_FALSE(p.addPosition(0, pos(0.0f), &out));
  EXPECT_FALSE(p.addAttitude(21, att(), &out));       // positions 0 and (next) 33: undecided
  ASSERT_TRUE(p.addPosition(33, pos(33.0f), &out));   // 33 is closer to 21 than 0
  EXPECT_EQ(out.position_ms, 33u);
  EXPECT_EQ(out.attitude_ms, 21u);
  ASSERT_TRUE(p.addAttitude(30, att(), &out));        // 33 is known and later: decided at once
  EXPECT_EQ(out.position_ms, 33u);
}

TEST(BridgeAttitudePositionPairer, TooFarApartIsDroppedAndANewerAttitudeSupersedes) {
  AttitudePositionPairer p({20});
  AttitudePositionPairer::Pair out;
  EXPECT_FALSE(p.addPosition(100, pos(1.0f), &out));
  EXPECT_FALSE(p.addAttitude(150, att(), &out));
  EXPECT_FALSE(p.addAttitude(160, att(), &out));  // the 150 one never got a position
  EXPECT_EQ(p.superseded(), 1u);
  EXPECT_FALSE(p.addPosition(200, pos(2.0f), &out));  // 40 ms from 160: beyond max_skew 20 ms
  EXPECT_EQ(p.skewDropped(), 1u);
  // An older position arriving late is kept in board-time order and still pairs.
  EXPECT_FALSE(p.addPosition(5, pos(3.0f), &out));
  ASSERT_TRUE(p.addAttitude(5, att(), &out));
  EXPECT_EQ(out.position.x, 3.0f);
  EXPECT_FALSE(AttitudePositionPairerParams{0}.validate("pairing").empty());
}
