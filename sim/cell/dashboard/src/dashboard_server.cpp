#include "pushmog/sim/cell/dashboard_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <list>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "dashboard_commands.hpp"

namespace pushmog::sim::cell {

namespace {

constexpr std::string_view kGreeting = "Connected: Universal Robots Dashboard Server\n";
// No command is this long; a client sending more without a line end is not speaking the
// protocol, and its buffer must not grow without bound.
constexpr std::size_t kMaxLine = 4096;
// A client that does not read its replies for this long is dropped, so that it cannot stall
// the others (they share the serving thread).
constexpr int kSendTimeoutMs = 1000;

std::system_error os_error(const std::string& what) { return {errno, std::generic_category(), what}; }

class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

// Writes all of `text` to a non-blocking socket; false when the peer is gone or does not read.
bool send_all(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t sent = ::send(fd, text.data(), text.size(), MSG_NOSIGNAL);
    if (sent > 0) {
      text.remove_prefix(static_cast<std::size_t>(sent));
      continue;
    }
    if (sent < 0 && errno == EINTR) continue;
    if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, kSendTimeoutMs) <= 0) return false;
      continue;
    }
    return false;
  }
  return true;
}

struct Connection {
  Fd fd;
  std::string input;
};

}  // namespace

struct DashboardServer::Impl {
  Impl(std::shared_ptr<ControllerModes> m, DashboardServerConfig c) : modes(std::move(m)), config(std::move(c)) {}

  void wake() const {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wakeup.get(), &one, sizeof one);
  }

  void accept_one() {
    Fd client(::accept4(listener.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
    if (client.get() < 0) return;  // the peer gave up between poll and accept
    if (connections.size() >= config.max_connections) return;
    const int on = 1;
    ::setsockopt(client.get(), IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    if (!send_all(client.get(), kGreeting)) return;
    connections.push_back(Connection{std::move(client), {}});
  }

  // Reads what arrived and answers every complete line; false when the connection is to close.
  bool serve(Connection& connection) {
    char buffer[1024];
    const ssize_t n = ::recv(connection.fd.get(), buffer, sizeof buffer, 0);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return true;
    if (n <= 0) return false;
    connection.input.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t end; (end = connection.input.find('\n')) != std::string::npos;) {
      std::string_view command(connection.input.data(), end);
      while (!command.empty() && (command.back() == '\r' || command.back() == ' ')) command.remove_suffix(1);
      const DashboardFault now = fault.load();
      if (now == DashboardFault::close_on_command) return false;
      if (now != DashboardFault::stall) {
        detail::DashboardReply reply = detail::answer_command(command, *modes, config.identity);
        reply.line.push_back('\n');
        if (!send_all(connection.fd.get(), reply.line) || reply.close) return false;
      }
      connection.input.erase(0, end + 1);
    }
    return connection.input.size() <= kMaxLine;
  }

  void run() {
    std::vector<pollfd> polled;
    while (!stopping) {
      polled.assign({{wakeup.get(), POLLIN, 0}, {listener.get(), POLLIN, 0}});
      for (const Connection& c : connections) polled.push_back({c.fd.get(), POLLIN, 0});
      if (::poll(polled.data(), polled.size(), -1) < 0 && errno != EINTR) break;
      if (polled[0].revents & POLLIN) {
        std::uint64_t count = 0;
        [[maybe_unused]] const ssize_t n = ::read(wakeup.get(), &count, sizeof count);
        if (drop_requested.exchange(false)) connections.clear();
        continue;  // the connection list may have changed under the polled entries
      }
      std::size_t index = 2;
      for (auto it = connections.begin(); it != connections.end(); ++index) {
        const bool closing = (polled[index].revents & (POLLIN | POLLHUP | POLLERR)) != 0 && !serve(*it);
        it = closing ? connections.erase(it) : std::next(it);
      }
      if (polled[1].revents & POLLIN) accept_one();
    }
    connections.clear();
  }

  std::shared_ptr<ControllerModes> modes;
  DashboardServerConfig config;
  Fd listener;
  Fd wakeup;
  std::uint16_t port = 0;
  std::list<Connection> connections;  // touched by the serving thread only
  std::atomic<DashboardFault> fault{DashboardFault::none};
  std::atomic<bool> drop_requested{false};
  std::atomic<bool> stopping{false};
  std::thread serving;
};

DashboardServer::DashboardServer(std::shared_ptr<ControllerModes> modes, DashboardServerConfig config)
    : impl_(std::make_unique<Impl>(std::move(modes), std::move(config))) {
  Impl& impl = *impl_;
  impl.wakeup = Fd(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK));
  if (impl.wakeup.get() < 0) throw os_error("dashboard server: eventfd");
  impl.listener = Fd(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (impl.listener.get() < 0) throw os_error("dashboard server: socket");
  const int on = 1;
  ::setsockopt(impl.listener.get(), SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(impl.config.port);
  const std::string where = "dashboard server: " + impl.config.host + ":" + std::to_string(impl.config.port);
  if (::inet_pton(AF_INET, impl.config.host.c_str(), &address.sin_addr) != 1) {
    throw std::system_error(std::make_error_code(std::errc::invalid_argument), where + " is not an IPv4 address");
  }
  if (::bind(impl.listener.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    throw os_error(where);
  }
  if (::listen(impl.listener.get(), 16) < 0) throw os_error(where);
  socklen_t length = sizeof address;
  ::getsockname(impl.listener.get(), reinterpret_cast<sockaddr*>(&address), &length);
  impl.port = ntohs(address.sin_port);
  impl.serving = std::thread([&impl] { impl.run(); });
}

DashboardServer::~DashboardServer() { stop(); }

std::uint16_t DashboardServer::port() const { return impl_->port; }

const std::shared_ptr<ControllerModes>& DashboardServer::modes() const { return impl_->modes; }

void DashboardServer::set_fault(DashboardFault fault) { impl_->fault = fault; }

void DashboardServer::drop_connections() {
  impl_->drop_requested = true;
  impl_->wake();
}

void DashboardServer::stop() {
  impl_->stopping = true;
  impl_->wake();
  if (impl_->serving.joinable()) impl_->serving.join();
  impl_->listener.reset();
}

}  // namespace pushmog::sim::cell
