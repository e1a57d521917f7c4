// Test support: raw byte I/O with timeouts on ptys and loopback sockets, and a clock the test
// advances by hand. Every read is bounded so that a test fails instead of hanging.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "frames.hpp"

namespace pushmog::test::robotiq {

using namespace std::chrono_literals;

[[noreturn]] inline void throw_errno(const char* what) {
  throw std::system_error(errno, std::generic_category(), what);
}

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {
    if (fd_ < 0) throw_errno("open");
  }
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(Fd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Fd& operator=(Fd&& other) noexcept {
    std::swap(fd_, other.fd_);
    return *this;
  }
  int get() const { return fd_; }

 private:
  int fd_ = -1;
};

inline void make_raw(int fd) {
  termios settings{};
  if (tcgetattr(fd, &settings) == -1) throw_errno("tcgetattr");
  cfmakeraw(&settings);
  if (tcsetattr(fd, TCSANOW, &settings) == -1) throw_errno("tcsetattr");
}

inline Fd open_raw_tty(const std::string& path) {
  Fd fd(::open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC));
  make_raw(fd.get());
  tcflush(fd.get(), TCIOFLUSH);
  return fd;
}

// A pseudo-terminal the test plays the device on: master() is the device's end, path() the
// serial device the client under test opens. The slave stays open so that the master never
// reads EIO between clients.
class TestPty {
 public:
  TestPty() : master_(posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC)) {
    if (grantpt(master_.get()) == -1 || unlockpt(master_.get()) == -1) throw_errno("grantpt/unlockpt");
    std::array<char, 128> name{};
    if (ptsname_r(master_.get(), name.data(), name.size()) != 0) throw_errno("ptsname_r");
    path_ = name.data();
    held_slave_ = open_raw_tty(path_);
  }
  int master() const { return master_.get(); }
  const std::string& path() const { return path_; }

 private:
  Fd master_;
  Fd held_slave_;
  std::string path_;
};

// Reads exactly n bytes unless the timeout runs out first; returns what arrived.
inline Bytes read_bytes(int fd, std::size_t n, std::chrono::milliseconds timeout) {
  Bytes out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out.size() < n) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left <= 0ms) break;
    pollfd p{fd, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(left.count()));
    if (ready == -1 && errno == EINTR) continue;
    if (ready == -1) throw_errno("poll");
    if (ready == 0) break;
    std::array<std::uint8_t, 512> buffer{};
    const ssize_t got = ::read(fd, buffer.data(), std::min(buffer.size(), n - out.size()));
    if (got == -1 && (errno == EAGAIN || errno == EINTR)) continue;
    if (got <= 0) break;
    out.insert(out.end(), buffer.begin(), buffer.begin() + got);
  }
  return out;
}

// True when nothing at all arrives within the window (a device that stays silent).
inline bool silent_for(int fd, std::chrono::milliseconds window) { return read_bytes(fd, 1, window).empty(); }

inline void write_all(int fd, std::span<const std::uint8_t> bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + sent, bytes.size() - sent);
    if (n == -1 && errno == EINTR) continue;
    if (n == -1) throw_errno("write");
    sent += static_cast<std::size_t>(n);
  }
}

inline Fd listen_loopback(std::uint16_t& port) {
  Fd fd(socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (bind(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) == -1) throw_errno("bind");
  if (listen(fd.get(), 1) == -1) throw_errno("listen");
  socklen_t size = sizeof address;
  if (getsockname(fd.get(), reinterpret_cast<sockaddr*>(&address), &size) == -1) throw_errno("getsockname");
  port = ntohs(address.sin_port);
  return fd;
}

inline Fd accept_within(int listener, std::chrono::milliseconds timeout) {
  pollfd p{listener, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(timeout.count())) != 1) throw std::runtime_error("no connection to accept");
  return Fd(accept4(listener, nullptr, nullptr, SOCK_CLOEXEC));
}

inline Fd connect_loopback(std::uint16_t port) {
  Fd fd(socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) == -1) throw_errno("connect");
  const int on = 1;
  setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
  return fd;
}

// A Modbus TCP frame: MBAP header (transaction id, protocol 0, length, unit id) and the PDU.
inline Bytes mbap_frame(std::uint16_t transaction, const Bytes& unit_and_pdu) {
  const auto length = static_cast<std::uint16_t>(unit_and_pdu.size());
  Bytes frame{static_cast<std::uint8_t>(transaction >> 8), static_cast<std::uint8_t>(transaction & 0xFF), 0, 0,
              static_cast<std::uint8_t>(length >> 8), static_cast<std::uint8_t>(length & 0xFF)};
  frame.insert(frame.end(), unit_and_pdu.begin(), unit_and_pdu.end());
  return frame;
}

struct TcpFrame {
  std::uint16_t transaction = 0;
  std::uint16_t protocol = 0;
  Bytes unit_and_pdu;  // empty when the frame did not arrive whole
};

inline TcpFrame read_tcp_frame(int fd, std::chrono::milliseconds timeout) {
  const Bytes header = read_bytes(fd, 6, timeout);
  if (header.size() != 6) return {};
  TcpFrame frame;
  frame.transaction = static_cast<std::uint16_t>((header[0] << 8) | header[1]);
  frame.protocol = static_cast<std::uint16_t>((header[2] << 8) | header[3]);
  const std::size_t length = static_cast<std::size_t>((header[4] << 8) | header[5]);
  frame.unit_and_pdu = read_bytes(fd, length, timeout);
  if (frame.unit_and_pdu.size() != length) frame.unit_and_pdu.clear();
  return frame;
}

// The device's clock, advanced only by the test.
class ManualClock {
 public:
  std::chrono::steady_clock::time_point now() const {
    return base_ + std::chrono::nanoseconds(offset_ns_.load());
  }
  void advance(std::chrono::nanoseconds by) { offset_ns_ += by.count(); }

 private:
  std::chrono::steady_clock::time_point base_ = std::chrono::steady_clock::now();
  std::atomic<std::int64_t> offset_ns_{0};
};

}  // namespace pushmog::test::robotiq
