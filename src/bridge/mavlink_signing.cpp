// MAVLink 2 signing: key file and clock (see mavlink_signing.h).
#include "mavlink_signing.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

namespace aerial_phri {

std::array<uint8_t, 32> loadSigningKey(const std::string& path, const std::string& param) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(param + " = '" + path + "' " + what);
  };
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) fail(std::string("cannot be read: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail("is not a regular file");
  if (st.st_mode & 077) {
    char mode[8];
    std::snprintf(mode, sizeof(mode), "%04o", static_cast<unsigned>(st.st_mode & 07777));
    fail(std::string("is accessible by group or others (mode ") + mode +
         "): a signing key must be private, chmod 600 it");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(std::string("cannot be opened: ") + std::strerror(errno));
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::array<uint8_t, 32> key{};
  if (bytes.size() == 32) {  // raw
    std::copy(bytes.begin(), bytes.end(), key.begin());
    return key;
  }
  std::string hex;
  for (uint8_t c : bytes)
    if (!std::isspace(c)) hex.push_back(static_cast<char>(c));
  const bool all_hex = !hex.empty() && hex.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos;
  if (!all_hex || hex.size() != 64)
    fail("must hold the 32-byte key as 32 raw bytes or 64 hex digits; it holds " +
         std::to_string(bytes.size()) + " bytes" + (all_hex ? " (" + std::to_string(hex.size()) + " hex digits)" : ""));
  for (size_t i = 0; i < 32; ++i) key[i] = static_cast<uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
  return key;
}

uint64_t signingTimestampNow() {
  const int64_t us = std::chrono::duration_cast<std::chrono::microseconds>(
                         std::chrono::system_clock::now().time_since_epoch()).count();
  constexpr int64_t kEpoch2015Us = 1420070400LL * 1000000LL;  // 2015-01-01T00:00:00Z
  return us > kEpoch2015Us ? static_cast<uint64_t>((us - kEpoch2015Us) / 10) : 0u;
}

}  // namespace aerial_phri
