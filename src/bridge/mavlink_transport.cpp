// UDP and serial byte transports (see mavlink_transport.h).
#include "mavlink_transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace aerial_phri {
namespace {

sockaddr_in parseAddress(const std::string& name, const std::string& address, int port) {
  if (port < 0 || port > 65535)
    throw std::runtime_error(name + "_port = " + std::to_string(port) + " must be in [0, 65535]");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1)
    throw std::runtime_error(name + "_address = '" + address + "' is not an IPv4 address (dotted quad)");
  return a;
}

long pollRead(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (r == 0) return 0;
  if (p.revents & (POLLERR | POLLNVAL)) return -1;
  return 1;
}

class UdpTransport : public MavlinkTransport {
 public:
  explicit UdpTransport(const UdpEndpoints& e) : e_(e) {
    const sockaddr_in local = parseAddress("udp/bind", e.bind_address, e.bind_port);
    if (e.bind_port == 0) throw std::runtime_error("udp/bind_port must be in [1, 65535]");
    remote_ = parseAddress("udp/remote", e.remote_address, e.remote_port);
    have_remote_ = e.remote_port != 0;
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(std::string("udp socket: ") + std::strerror(errno));
    // A board streams bursts (several messages per control period); the default buffer holds
    // only ~200 small datagrams.
    const int rcvbuf = 4 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
      const std::string err = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error("udp/bind_address:udp/bind_port = " + e.bind_address + ":" +
                               std::to_string(e.bind_port) + " cannot be bound: " + err);
    }
  }
  ~UdpTransport() override { ::close(fd_); }

  long read(uint8_t* buf, size_t len, int timeout_ms) override {
    const long ready = pollRead(fd_, timeout_ms);
    if (ready <= 0) return ready;
    sockaddr_in from{};
    socklen_t from_len = sizeof(from);
    const ssize_t n = ::recvfrom(fd_, buf, len, 0, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) return (errno == EAGAIN || errno == EINTR || errno == ECONNREFUSED) ? 0 : -1;
    if (e_.remote_port == 0) {  // learn the peer (PX4 answers from its own port)
      std::lock_guard<std::mutex> lock(mutex_);
      if (!have_remote_) {
        remote_ = from;
        have_remote_ = true;
      }
    }
    return n;
  }

  bool write(const uint8_t* buf, size_t len) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_remote_) return false;
    const ssize_t n = ::sendto(fd_, buf, len, 0, reinterpret_cast<const sockaddr*>(&remote_), sizeof(remote_));
    return n == static_cast<ssize_t>(len);
  }

  bool datagrams() const override { return true; }

  std::string describe() const override {
    return "udp " + e_.bind_address + ":" + std::to_string(e_.bind_port) + " -> " +
           e_.remote_address + ":" + std::to_string(e_.remote_port);
  }

 private:
  UdpEndpoints e_;
  int fd_ = -1;
  std::mutex mutex_;
  sockaddr_in remote_{};
  bool have_remote_ = false;
};

speed_t baudConstant(int baud) {
  switch (baud) {
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    default: return 0;
  }
}

class SerialTransport : public MavlinkTransport {
 public:
  SerialTransport(const std::string& device, int baud) : device_(device), baud_(baud) {
    const speed_t speed = baudConstant(baud);
    if (speed == 0)
      throw std::runtime_error("serial/baud = " + std::to_string(baud) +
                               " is not one of 57600, 115200, 230400, 460800, 500000, 921600, "
                               "1000000, 1500000, 2000000, 3000000");
    if (device.rfind("/dev/", 0) != 0)
      throw std::runtime_error("serial/device = '" + device + "' must be a device under /dev/");
    struct stat st{};
    if (::stat(device.c_str(), &st) != 0 || !S_ISCHR(st.st_mode))
      throw std::runtime_error("serial/device = '" + device + "' is not a character device");
    fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0)
      throw std::runtime_error("serial/device = '" + device + "' cannot be opened: " + std::strerror(errno));
    termios tio{};
    if (::tcgetattr(fd_, &tio) != 0) {
      const std::string err = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error("serial/device = '" + device + "' is not a tty: " + err);
    }
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~CRTSCTS;
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    ::cfsetispeed(&tio, speed);
    ::cfsetospeed(&tio, speed);
    if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
      const std::string err = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error("serial/baud = " + std::to_string(baud) + " rejected by " + device + ": " + err);
    }
  }
  ~SerialTransport() override { ::close(fd_); }

  long read(uint8_t* buf, size_t len, int timeout_ms) override {
    const long ready = pollRead(fd_, timeout_ms);
    if (ready <= 0) return ready;
    const ssize_t n = ::read(fd_, buf, len);
    if (n < 0) return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
    return n;
  }

  bool write(const uint8_t* buf, size_t len) override {
    std::lock_guard<std::mutex> lock(mutex_);
    size_t done = 0;
    for (int tries = 0; done < len && tries < 100; ++tries) {
      const ssize_t n = ::write(fd_, buf + done, len - done);
      if (n > 0) {
        done += static_cast<size_t>(n);
      } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
        return false;
      } else {
        pollfd p{fd_, POLLOUT, 0};
        ::poll(&p, 1, 1);
      }
    }
    return done == len;
  }

  std::string describe() const override { return "serial " + device_ + " @ " + std::to_string(baud_); }

 private:
  std::string device_;
  int baud_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace

std::unique_ptr<MavlinkTransport> openUdpTransport(const UdpEndpoints& endpoints) {
  return std::make_unique<UdpTransport>(endpoints);
}

std::unique_ptr<MavlinkTransport> openSerialTransport(const std::string& device, int baud) {
  return std::make_unique<SerialTransport>(device, baud);
}

}  // namespace aerial_phri
