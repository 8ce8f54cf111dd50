// The generated dialect is the upstream wire format: ids, CRC extras (upstream common.xml/minimal.xml
// numbers, written here by hand as the reference) and lengths; a pack/parse round trip, including
// the thrust_body extension of SET_ATTITUDE_TARGET.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <aerial_phri/mavlink.h>

TEST(BridgeMavlinkDialect, CrcExtrasMatchUpstream) {
  EXPECT_EQ(MAVLINK_MSG_ID_HEARTBEAT_CRC, 50);
  EXPECT_EQ(MAVLINK_MSG_ID_ATTITUDE_QUATERNION, 31);
  EXPECT_EQ(MAVLINK_MSG_ID_ATTITUDE_QUATERNION_CRC, 246);
  EXPECT_EQ(MAVLINK_MSG_ID_LOCAL_POSITION_NED, 32);
  EXPECT_EQ(MAVLINK_MSG_ID_LOCAL_POSITION_NED_CRC, 185);
  EXPECT_EQ(MAVLINK_MSG_ID_SET_ATTITUDE_TARGET, 82);
  EXPECT_EQ(MAVLINK_MSG_ID_SET_ATTITUDE_TARGET_CRC, 49);
  EXPECT_EQ(MAVLINK_MSG_ID_HIGHRES_IMU, 105);
  EXPECT_EQ(MAVLINK_MSG_ID_HIGHRES_IMU_CRC, 93);
  EXPECT_EQ(MAVLINK_MSG_ID_SET_ACTUATOR_CONTROL_TARGET, 139);
  EXPECT_EQ(MAVLINK_MSG_ID_SET_ACTUATOR_CONTROL_TARGET_CRC, 168);
  EXPECT_EQ(MAVLINK_MSG_ID_ESC_STATUS, 291);
  EXPECT_EQ(MAVLINK_MSG_ID_ESC_STATUS_CRC, 10);
  EXPECT_EQ(MAVLINK_MSG_ID_ODOMETRY, 331);
  EXPECT_EQ(MAVLINK_MSG_ID_ODOMETRY_CRC, 91);
  EXPECT_EQ(MAVLINK_MSG_ID_COMMAND_LONG, 76);
  EXPECT_EQ(MAVLINK_MSG_ID_COMMAND_LONG_CRC, 152);
  EXPECT_EQ(MAVLINK_MSG_ID_COMMAND_ACK, 77);
  EXPECT_EQ(MAVLINK_MSG_ID_COMMAND_ACK_CRC, 143);
  EXPECT_EQ(MAV_CMD_SET_MESSAGE_INTERVAL, 511);
  // Base lengths (without extensions) and with them: upstream's 39 / 51 for SET_ATTITUDE_TARGET.
  EXPECT_EQ(MAVLINK_MSG_ID_SET_ATTITUDE_TARGET_MIN_LEN, 39);
  EXPECT_EQ(MAVLINK_MSG_ID_SET_ATTITUDE_TARGET_LEN, 51);
  EXPECT_EQ(MAVLINK_MSG_ID_ESC_STATUS_LEN, 57);
}

TEST(BridgeMavlinkDialect, ThrustBodyRoundTrip) {
  mavlink_status_t tx{}, rx{};
  mavlink_message_t msg, buffer{}, out;
  const float q[4] = {0.5f, 0.5f, -0.5f, 0.5f};
  const float thrust_body[3] = {0.1f, -0.2f, -0.6f};
  mavlink_msg_set_attitude_target_pack_status(245, 191, &tx, &msg, 1234, 1, 1, 32, q, 0.1f, 0.2f,
                                              0.3f, 0.6f, thrust_body);
  uint8_t bytes[MAVLINK_MAX_PACKET_LEN];
  const uint16_t len = mavlink_msg_to_send_buffer(bytes, &msg);
  EXPECT_EQ(bytes[0], MAVLINK_STX);  // MAVLink 2
  mavlink_status_t st;
  int got = 0;
  for (uint16_t i = 0; i < len; ++i)
    if (mavlink_frame_char_buffer(&buffer, &rx, bytes[i], &out, &st) == MAVLINK_FRAMING_OK) ++got;
  ASSERT_EQ(got, 1);
  mavlink_set_attitude_target_t t;
  mavlink_msg_set_attitude_target_decode(&out, &t);
  EXPECT_EQ(t.type_mask, 32);
  EXPECT_FLOAT_EQ(t.thrust_body[0], 0.1f);
  EXPECT_FLOAT_EQ(t.thrust_body[1], -0.2f);
  EXPECT_FLOAT_EQ(t.thrust_body[2], -0.6f);
  EXPECT_FLOAT_EQ(t.q[3], 0.5f);
  // A flipped payload byte fails the CRC.
  bytes[12] ^= 0x40;
  mavlink_status_t rx2{};
  mavlink_message_t buffer2{};
  int bad = 0;
  for (uint16_t i = 0; i < len; ++i)
    if (mavlink_frame_char_buffer(&buffer2, &rx2, bytes[i], &out, &st) == MAVLINK_FRAMING_BAD_CRC) ++bad;
  EXPECT_EQ(bad, 1);
}

// The signing hash is the MAVLink C library's SHA-256 (mavlink_sha256.h, first 48 bits): FIPS
// 180-2 test vectors (appendix B.1 "abc", B.2 the two-block message), and a 1000000-byte message.
TEST(BridgeMavlinkDialect, SigningSha256MatchesFipsVectors) {
  auto sha48 = [](const std::string& msg, int repeat) {
    mavlink_sha256_ctx ctx;
    mavlink_sha256_init(&ctx);
    for (int i = 0; i < repeat; ++i) mavlink_sha256_update(&ctx, msg.data(), static_cast<uint32_t>(msg.size()));
    uint8_t out[6];
    mavlink_sha256_final_48(&ctx, out);
    char hex[13];
    for (int i = 0; i < 6; ++i) std::snprintf(hex + 2 * i, 3, "%02x", out[i]);
    return std::string(hex);
  };
  EXPECT_EQ(sha48("abc", 1), "ba7816bf8f01");  // ba7816bf 8f01cfea ...
  EXPECT_EQ(sha48("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 1), "248d6a61d206");
  EXPECT_EQ(sha48(std::string(1000, 'a'), 1000), "cdc76e5c9914");  // one million 'a'
}
