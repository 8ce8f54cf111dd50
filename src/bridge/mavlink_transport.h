#pragma once
/**
 * @file mavlink_transport.h
 * @brief Byte transports for the MAVLink bridge: UDP (PX4 SITL, a companion-computer link over
 *        Ethernet/WiFi) and serial (TELEM port, USB). POSIX, blocking with a poll timeout.
 */
#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace aerial_phri {

class MavlinkTransport {
 public:
  virtual ~MavlinkTransport() = default;
  /// Waits up to timeout_ms for bytes; returns the count read (0: none), -1 on a hard error.
  virtual long read(uint8_t* buf, size_t len, int timeout_ms) = 0;
  /// Sends one whole frame; false if it could not (no peer yet, device error).
  virtual bool write(const uint8_t* buf, size_t len) = 0;
  virtual std::string describe() const = 0;
  /// True if each read() returns one whole datagram (UDP): a frame never spans two reads, so the
  /// parser restarts at each (junk in one datagram cannot swallow the next). Serial: a byte stream.
  virtual bool datagrams() const { return false; }
};

struct UdpEndpoints {
  std::string bind_address = "127.0.0.1";
  int bind_port = 14540;
  std::string remote_address = "127.0.0.1";
  int remote_port = 14580;  ///< 0: answer the address the first board datagram came from
};

/// Throws std::runtime_error naming the parameter (`udp/bind_address`, ...).
std::unique_ptr<MavlinkTransport> openUdpTransport(const UdpEndpoints& endpoints);
/// Throws std::runtime_error naming the parameter (`serial/device`, `serial/baud`).
std::unique_ptr<MavlinkTransport> openSerialTransport(const std::string& device, int baud);

}  // namespace aerial_phri
