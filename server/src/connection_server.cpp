#include "connection_server.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <optional>
#include <string>

namespace pushmog::server {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// How often a connection waiting for its next request looks whether the server is stopping:
// cpp-httplib's own loop looks only between requests, so stop() waited out every idle
// keep-alive connection.
constexpr milliseconds kStopCheck{100};

// How long a connection closed with the client's request unread is drained after the answer.
constexpr milliseconds kLinger{2000};

thread_local bool t_request_time_limit_passed = false;
thread_local bool t_close_after_answer = false;

milliseconds wait_of(time_t sec, time_t usec) {
  return std::chrono::duration_cast<milliseconds>(std::chrono::seconds(sec) + std::chrono::microseconds(usec));
}

// The events that came, 0 after `timeout`, -1 on an error.
int poll_for(socket_t sock, short events, milliseconds timeout) {
  const Clock::time_point until = Clock::now() + timeout;
  while (true) {
    pollfd fd{sock, events, 0};
    const auto left = std::chrono::duration_cast<milliseconds>(until - Clock::now()).count();
    const int ready = ::poll(&fd, 1, static_cast<int>(std::max<decltype(left)>(left, 0)));
    if (ready >= 0) return ready == 0 ? 0 : fd.revents;
    if (errno != EINTR) return -1;
  }
}

void numeric_address(const sockaddr_storage& address, socklen_t length, std::string& ip, int& port) {
  std::array<char, NI_MAXHOST> host{};
  std::array<char, NI_MAXSERV> service{};
  if (::getnameinfo(reinterpret_cast<const sockaddr*>(&address), length, host.data(), host.size(), service.data(),
                    service.size(), NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
    ip = host.data();
    port = std::atoi(service.data());
  }
}

// Closing a socket with unread input resets the connection, and a client still sending its body
// then loses the answer before it reads it. So the answer is followed by the end of writing,
// and what the client still sends is read and dropped until it closes too, for a bounded time.
void drain_then_close(socket_t sock) {
  ::shutdown(sock, SHUT_WR);
  const Clock::time_point until = Clock::now() + kLinger;
  std::array<char, 16384> scratch{};
  while (true) {
    const auto left = std::chrono::duration_cast<milliseconds>(until - Clock::now());
    if (left <= milliseconds::zero() || poll_for(sock, POLLIN, left) <= 0) break;
    if (::recv(sock, scratch.data(), scratch.size(), 0) <= 0) break;
  }
  ::close(sock);
}

// A socket stream like cpp-httplib's (reads buffered, since its header parser reads a byte at a
// time), whose waits end at the request's time limit as well as at the per-wait timeouts.
class LimitedSocketStream final : public httplib::Stream {
 public:
  LimitedSocketStream(socket_t sock, milliseconds read_wait, milliseconds write_wait, milliseconds request_timeout)
      : sock_(sock), read_wait_(read_wait), write_wait_(write_wait), request_timeout_(request_timeout) {}

  // Whether a request starts within `idle`, given up early once `serving` turns false.
  template <typename Serving>
  bool await_request(milliseconds idle, const Serving& serving) {
    if (buffered() > 0) return true;  // pipelined after the last one
    const Clock::time_point until = Clock::now() + idle;
    while (serving()) {
      const auto left = std::chrono::duration_cast<milliseconds>(until - Clock::now());
      if (left <= milliseconds::zero()) return false;
      const int events = poll_for(sock_, POLLIN, std::min(left, kStopCheck));
      if (events != 0) return events > 0;  // data, or a close that the first read will see
    }
    return false;
  }

  // The request's time starts now: its first byte is here.
  void begin_request() {
    read_deadline_ = Clock::now() + request_timeout_;
    write_deadline_.reset();
    t_request_time_limit_passed = false;
    t_close_after_answer = false;
  }

  bool is_readable() const override { return buffered() > 0 || ready(POLLIN, read_wait_, read_deadline_); }

  bool is_writable() const override {
    return ready(POLLOUT, write_wait_, write_deadline_.value_or(Clock::now() + request_timeout_));
  }

  ssize_t read(char* ptr, std::size_t size) override {
    if (buffered() == 0) {
      if (!ready(POLLIN, read_wait_, read_deadline_)) return -1;
      if (size >= buffer_.size()) return receive(ptr, size);
      const ssize_t got = receive(buffer_.data(), buffer_.size());
      if (got <= 0) return got;
      begin_ = 0;
      end_ = static_cast<std::size_t>(got);
    }
    const std::size_t n = std::min(size, buffered());
    std::memcpy(ptr, buffer_.data() + begin_, n);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, std::size_t size) override {
    if (!write_deadline_) write_deadline_ = Clock::now() + request_timeout_;
    if (!is_writable()) return -1;
    while (true) {
      const ssize_t sent = ::send(sock_, ptr, size, MSG_NOSIGNAL);
      if (sent >= 0 || errno != EINTR) return sent;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage address{};
    socklen_t length = sizeof address;
    if (::getpeername(sock_, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
      numeric_address(address, length, ip, port);
    }
  }

  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage address{};
    socklen_t length = sizeof address;
    if (::getsockname(sock_, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
      numeric_address(address, length, ip, port);
    }
  }

  socket_t socket() const override { return sock_; }

 private:
  std::size_t buffered() const { return end_ - begin_; }

  // Waits for `events` up to `wait`, and no later than `deadline`; a wait cut short by the
  // deadline marks the request as out of time.
  bool ready(short events, milliseconds wait, Clock::time_point deadline) const {
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now());
    const bool limited = left < wait;
    const int got = left > milliseconds::zero() ? poll_for(sock_, events, std::min(left, wait)) : 0;
    if (got == 0 && limited) t_request_time_limit_passed = true;
    return got > 0 && (got & (POLLERR | POLLNVAL)) == 0 && (events != POLLOUT || (got & POLLHUP) == 0);
  }

  ssize_t receive(char* ptr, std::size_t size) {
    while (true) {
      const ssize_t got = ::recv(sock_, ptr, size, 0);
      if (got >= 0 || errno != EINTR) return got;
    }
  }

  socket_t sock_;
  milliseconds read_wait_;
  milliseconds write_wait_;
  milliseconds request_timeout_;
  Clock::time_point read_deadline_ = Clock::now();
  std::optional<Clock::time_point> write_deadline_;  // set by the answer's first write
  std::array<char, 4096> buffer_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

}  // namespace

ConnectionServer::ConnectionServer(milliseconds request_timeout) : request_timeout_(request_timeout) {
  set_socket_options([](socket_t sock) {
    // Restarting on the port of connections still in TIME_WAIT needs it.
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
}

void ConnectionServer::widen_backlog() {
  // listen() again on a listening socket only changes its backlog.
  if (svr_sock_ != INVALID_SOCKET) ::listen(svr_sock_, SOMAXCONN);
}

bool ConnectionServer::process_and_close_socket(socket_t sock) {
  LimitedSocketStream stream(sock, wait_of(read_timeout_sec_, read_timeout_usec_),
                             wait_of(write_timeout_sec_, write_timeout_usec_), request_timeout_);
  const auto serving = [this] { return svr_sock_ != INVALID_SOCKET; };
  const milliseconds idle = std::chrono::seconds(keep_alive_timeout_sec_);
  bool ok = false;
  for (std::size_t left = keep_alive_max_count_; left > 0 && stream.await_request(idle, serving); --left) {
    stream.begin_request();
    bool closed = false;
    ok = process_request(stream, left == 1, closed, nullptr);
    if (!ok || closed || t_close_after_answer) break;
  }
  const bool input_left = t_close_after_answer;
  t_request_time_limit_passed = false;
  t_close_after_answer = false;
  if (input_left && ok) {
    drain_then_close(sock);
  } else {
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
  }
  return ok;
}

void close_connection_after_answer() { t_close_after_answer = true; }

bool request_time_limit_passed() { return t_request_time_limit_passed; }

}  // namespace pushmog::server
