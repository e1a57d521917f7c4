#include "rtde_stream.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <memory>

#include "pushmog/drivers/ur/rtde_errors.hpp"

namespace pushmog::drivers::ur::detail {
namespace {

int poll_timeout_ms(RtdeStream::Clock::time_point deadline) {
  if (deadline == RtdeStream::Clock::time_point::max()) return -1;
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - RtdeStream::Clock::now()).count();
  if (left <= 0) return 0;
  return left > 60'000 ? 60'000 : static_cast<int>(left);
}

// Waits for `events` on fd; false when the deadline passed first.
bool wait_for(int fd, short events, RtdeStream::Clock::time_point deadline) {
  while (true) {
    pollfd entry{fd, events, 0};
    const int timeout = poll_timeout_ms(deadline);
    const int ready = ::poll(&entry, 1, timeout);
    if (ready > 0) return true;
    if (ready < 0 && errno != EINTR)
      throw RtdeConnectionLost(std::string("RTDE: poll failed: ") + std::strerror(errno));
    if (ready == 0 && RtdeStream::Clock::now() >= deadline) return false;
  }
}

std::string endpoint(const std::string& host, std::uint16_t port) { return host + ":" + std::to_string(port); }

// One address: a non-blocking connect bounded by the deadline; the error text, or "" on success.
std::string try_connect(int fd, const addrinfo& address, RtdeStream::Clock::time_point deadline) {
  if (::connect(fd, address.ai_addr, address.ai_addrlen) == 0) return "";
  if (errno != EINPROGRESS) return std::strerror(errno);
  pollfd entry{fd, POLLOUT, 0};
  int ready = 0;
  do {
    ready = ::poll(&entry, 1, poll_timeout_ms(deadline));
  } while (ready < 0 && errno == EINTR);
  if (ready == 0) return "no answer within the connect timeout";
  if (ready < 0) return std::strerror(errno);
  int error = 0;
  socklen_t length = sizeof(error);
  if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length) != 0) return std::strerror(errno);
  return error == 0 ? "" : std::strerror(error);
}

}  // namespace

RtdeStream RtdeStream::connect(const std::string& host, std::uint16_t port, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int status = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); status != 0)
    throw RtdeConnectFailed("RTDE: cannot resolve " + host + ": " + ::gai_strerror(status));
  const std::unique_ptr<addrinfo, decltype(&::freeaddrinfo)> addresses(found, &::freeaddrinfo);

  std::string reason = "no address";
  for (const addrinfo* address = found; address != nullptr; address = address->ai_next) {
    const int fd = ::socket(address->ai_family, address->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC,
                            address->ai_protocol);
    if (fd < 0) {
      reason = std::strerror(errno);
      continue;
    }
    reason = try_connect(fd, *address, deadline);
    if (reason.empty()) {
      // Packages are small and latency matters more than segments: no Nagle.
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      return RtdeStream(fd);
    }
    ::close(fd);
  }
  throw RtdeConnectFailed("RTDE: cannot connect to " + endpoint(host, port) + ": " + reason);
}

RtdeStream::RtdeStream(int fd) : fd_(fd) {}

RtdeStream::RtdeStream(RtdeStream&& other) noexcept : fd_(other.fd_), reader_(std::move(other.reader_)) {
  other.fd_ = -1;
}

RtdeStream::~RtdeStream() {
  if (fd_ >= 0) ::close(fd_);
}

void RtdeStream::send(std::span<const std::uint8_t> package, Clock::time_point deadline) {
  std::size_t sent = 0;
  while (sent < package.size()) {
    const auto n = ::send(fd_, package.data() + sent, package.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!wait_for(fd_, POLLOUT, deadline))
        throw RtdeTimeout("RTDE: the controller did not take a package within the send timeout");
      continue;
    }
    throw RtdeConnectionLost(std::string("RTDE: send failed: ") + std::strerror(errno));
  }
}

std::optional<RtdeFrame> RtdeStream::receive(Clock::time_point deadline) {
  std::array<std::uint8_t, 16384> chunk{};
  while (true) {
    if (auto frame = reader_.next()) return frame;
    if (!wait_for(fd_, POLLIN, deadline)) return std::nullopt;
    const auto n = ::recv(fd_, chunk.data(), chunk.size(), 0);
    if (n > 0) {
      reader_.feed(std::span<const std::uint8_t>(chunk.data(), static_cast<std::size_t>(n)));
      continue;
    }
    if (n == 0) {
      if (reader_.buffered() > 0)
        throw RtdeConnectionLost("RTDE: the connection closed in the middle of a package");
      throw RtdeConnectionLost("RTDE: the controller closed the connection");
    }
    if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
    throw RtdeConnectionLost(std::string("RTDE: receive failed: ") + std::strerror(errno));
  }
}

void RtdeStream::shutdown() noexcept {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

}  // namespace pushmog::drivers::ur::detail
