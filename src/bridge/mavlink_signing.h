#pragma once
/**
 * @file mavlink_signing.h
 * @brief MAVLink 2 message signing helpers for the bridge (mavlink.io/en/guide/message_signing.html):
 *        the secret key file and the signing clock. The signature itself (SHA-256 over
 *        key + header + payload + CRC + link id + timestamp, first 48 bits) and the replay check
 *        are the MAVLink C library's (mavlink_helpers.h: mavlink_sign_packet,
 *        mavlink_signature_check, with its mavlink_sha256.h), the reference implementation.
 */
#include <array>
#include <cstdint>
#include <string>

namespace aerial_phri {

/// Reads a 32-byte secret key: the file holds 32 raw bytes, or 64 hex digits (whitespace around
/// them ignored; MAVProxy's `signing setup` key is SHA-256 of its passphrase, give it as hex).
/// Throws std::runtime_error naming `param` (the full parameter name) if the file is missing, not
/// a regular file, has any permission for group or others (a shared secret must be private:
/// chmod 600), or holds anything else.
std::array<uint8_t, 32> loadSigningKey(const std::string& path, const std::string& param);

/// The signing timestamp now: units of 10 us since 2015-01-01 00:00:00 UTC (the specification's
/// epoch), from the system clock.
uint64_t signingTimestampNow();

}  // namespace aerial_phri
