#include "dashboard_socket.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace pushmog::drivers::ur::detail {

namespace {

using Clock = std::chrono::steady_clock;
using Kind = SocketFailure::Kind;

// No Dashboard reply comes near this; a peer sending more without a line end is not one.
constexpr std::size_t kMaxLine = 64 * 1024;

int remaining_ms(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left <= 0 ? 0 : static_cast<int>(left);
}

// Waits for `events` on `fd` until `deadline`; false on timeout.
bool wait_for(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int ready = ::poll(&p, 1, remaining_ms(deadline));
    if (ready > 0) return true;
    if (ready == 0) return false;
    if (errno != EINTR) throw SocketFailure(Kind::connection, std::string("poll: ") + std::strerror(errno));
  }
}

std::string errno_text(int error) { return std::strerror(error); }

}  // namespace

LineSocket::~LineSocket() { close(); }

LineSocket::LineSocket(LineSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), pending_(std::move(other.pending_)) {}

LineSocket& LineSocket::operator=(LineSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    pending_ = std::move(other.pending_);
  }
  return *this;
}

void LineSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  pending_.clear();
}

LineSocket LineSocket::connect(const std::string& host, std::uint16_t port, std::chrono::milliseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string where = host + ":" + std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found); rc != 0) {
    throw SocketFailure(Kind::connection, where + ": " + ::gai_strerror(rc));
  }
  std::string last_error = "no address";
  bool timed_out = false;
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    LineSocket socket(::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol));
    if (!socket.is_open()) {
      last_error = errno_text(errno);
      continue;
    }
    if (::connect(socket.fd_, a->ai_addr, a->ai_addrlen) < 0 && errno != EINPROGRESS) {
      last_error = errno_text(errno);
      continue;
    }
    if (!wait_for(socket.fd_, POLLOUT, deadline)) {
      timed_out = true;
      break;
    }
    int error = 0;
    socklen_t length = sizeof error;
    ::getsockopt(socket.fd_, SOL_SOCKET, SO_ERROR, &error, &length);
    if (error != 0) {
      last_error = errno_text(error);
      continue;
    }
    // One short command and one short reply at a time: without this each waits for Nagle.
    const int on = 1;
    ::setsockopt(socket.fd_, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    ::freeaddrinfo(found);
    return socket;
  }
  ::freeaddrinfo(found);
  if (timed_out) {
    throw SocketFailure(Kind::timeout, where + ": no connection within " + std::to_string(timeout.count()) + " ms");
  }
  throw SocketFailure(Kind::connection, where + ": " + last_error);
}

void LineSocket::write_line(std::string_view line, std::chrono::milliseconds timeout) {
  if (!is_open()) throw SocketFailure(Kind::connection, "not connected");
  const Clock::time_point deadline = Clock::now() + timeout;
  std::string text(line);
  text.push_back('\n');
  std::string_view rest = text;
  while (!rest.empty()) {
    const ssize_t sent = ::send(fd_, rest.data(), rest.size(), MSG_NOSIGNAL);
    if (sent > 0) {
      rest.remove_prefix(static_cast<std::size_t>(sent));
    } else if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!wait_for(fd_, POLLOUT, deadline)) {
        throw SocketFailure(Kind::timeout, "could not send within " + std::to_string(timeout.count()) + " ms");
      }
    } else if (sent < 0 && errno != EINTR) {
      throw SocketFailure(Kind::connection, "send: " + errno_text(errno));
    }
  }
}

std::string LineSocket::read_line(std::chrono::milliseconds timeout) {
  if (!is_open()) throw SocketFailure(Kind::connection, "not connected");
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    if (const std::size_t end = pending_.find('\n'); end != std::string::npos) {
      std::string line = pending_.substr(0, end);
      pending_.erase(0, end + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    if (pending_.size() > kMaxLine) {
      throw SocketFailure(Kind::connection, "no line end in " + std::to_string(pending_.size()) + " bytes");
    }
    if (!wait_for(fd_, POLLIN, deadline)) {
      throw SocketFailure(Kind::timeout, "no reply within " + std::to_string(timeout.count()) + " ms");
    }
    char buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n > 0) {
      pending_.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      throw SocketFailure(Kind::connection, "the controller closed the connection");
    } else if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      throw SocketFailure(Kind::connection, "recv: " + errno_text(errno));
    }
  }
}

}  // namespace pushmog::drivers::ur::detail
