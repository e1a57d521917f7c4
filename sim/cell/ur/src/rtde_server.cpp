#include "pushmog/sim/ur/rtde_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <deque>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>
#include <variant>

#include "rtde_input_ownership.hpp"
#include "rtde_session.hpp"

namespace pushmog::sim::ur {
namespace {

using Clock = std::chrono::steady_clock;
using drivers::ur::RtdeTextMessage;

constexpr std::uint32_t kFirstESeriesMajor = 5;
constexpr std::size_t kTextLogCapacity = 256;
// How long the loop sleeps when nothing is timed, so that unread clients are still noticed.
constexpr auto kIdleWakeup = std::chrono::milliseconds(100);

[[noreturn]] void fail(const std::string& what) { throw std::system_error(errno, std::generic_category(), what); }

struct DropConnections {};
using Command = std::variant<DropConnections, RtdeTextMessage>;

class Socket {
 public:
  explicit Socket(int fd) : fd_(fd) {}
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

int listen_on(const RtdeServerOptions& options) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(options.port);
  if (::inet_pton(AF_INET, options.address.c_str(), &address.sin_addr) != 1)
    throw std::system_error(std::make_error_code(std::errc::invalid_argument),
                            "RTDE server: not an IPv4 address: " + options.address);
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) fail("RTDE server: socket");
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 || ::listen(fd, 16) != 0) {
    const int error = errno;
    ::close(fd);
    throw std::system_error(error, std::generic_category(),
                            "RTDE server: cannot listen on " + options.address + ":" + std::to_string(options.port));
  }
  return fd;
}

std::uint16_t bound_port(int fd) {
  sockaddr_in address{};
  socklen_t length = sizeof(address);
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) fail("RTDE server: getsockname");
  return ntohs(address.sin_port);
}

timespec until(Clock::time_point now, Clock::time_point wake) {
  const auto left = std::max(Clock::duration::zero(), wake - now);
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(left);
  const auto nanoseconds = std::chrono::duration_cast<std::chrono::nanoseconds>(left - seconds);
  return timespec{static_cast<time_t>(seconds.count()), static_cast<long>(nanoseconds.count())};
}

}  // namespace

struct RtdeServer::Impl {
  Impl(std::shared_ptr<ControllerState> controller, RtdeServerOptions server_options)
      : state(std::move(controller)),
        options(std::move(server_options)),
        max_frequency(options.version.major >= kFirstESeriesMajor ? 500.0 : 125.0),
        cycle(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / max_frequency))),
        listener(listen_on(options)),
        wake(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
        port(bound_port(listener.get())),
        fieldbus_enabled(options.fieldbus_enabled),
        shared{options,          max_frequency,   *state,          ownership, fieldbus_enabled,
               stream_stalled,   response_delay_ms, [this](RtdeTextMessage message) { log(std::move(message)); }} {
    if (wake.get() < 0) fail("RTDE server: eventfd");
    loop = std::thread([this] { run(); });
  }

  void run();
  void accept_clients();
  void execute_commands();
  void stream_cycle(Clock::time_point now);
  Clock::time_point next_wakeup(Clock::time_point now) const;

  void notify() const {
    const std::uint64_t one = 1;
    // A full counter already means "wake up"; nothing else can fail on an eventfd.
    [[maybe_unused]] const auto written = ::write(wake.get(), &one, sizeof(one));
  }

  void command(Command c) {
    {
      std::lock_guard lock(commands_mutex);
      commands.push_back(std::move(c));
    }
    notify();
  }

  void log(RtdeTextMessage message) {
    std::lock_guard lock(log_mutex);
    text_log.push_back(std::move(message));
    if (text_log.size() > kTextLogCapacity) text_log.pop_front();
  }

  std::shared_ptr<ControllerState> state;
  const RtdeServerOptions options;
  const double max_frequency;
  const Clock::duration cycle;
  Socket listener;
  Socket wake;
  const std::uint16_t port;

  std::atomic<bool> stopping{false};
  std::atomic<bool> fieldbus_enabled;
  std::atomic<bool> stream_stalled{false};
  std::atomic<std::int64_t> response_delay_ms{0};
  std::atomic<std::size_t> connections{0};

  std::mutex commands_mutex;
  std::vector<Command> commands;
  mutable std::mutex log_mutex;
  std::deque<RtdeTextMessage> text_log;

  // The loop thread's own.
  RtdeInputOwnership ownership;
  RtdeServerShared shared;
  std::vector<std::unique_ptr<RtdeSession>> sessions;
  std::uint64_t next_session_id = 1;
  Clock::time_point epoch = Clock::now();
  std::uint64_t last_cycle = 0;

  std::thread loop;  // last: it starts once everything above exists
};

void RtdeServer::Impl::run() {
  std::vector<pollfd> polled;
  while (!stopping.load()) {
    const auto before = Clock::now();
    polled.clear();
    polled.push_back({wake.get(), POLLIN, 0});
    polled.push_back({listener.get(), POLLIN, 0});
    for (const auto& session : sessions)
      polled.push_back({session->fd(), static_cast<short>(POLLIN | (session->wants_to_write() ? POLLOUT : 0)), 0});
    const auto timeout = until(before, next_wakeup(before));
    // ppoll fails only on bad arguments or exhausted memory; the connections then close as on stop().
    if (::ppoll(polled.data(), polled.size(), &timeout, nullptr) < 0 && errno != EINTR) break;

    const auto now = Clock::now();
    // Sessions are read before the commands run and new ones are accepted, so that the polled
    // prefix of `sessions` is still the one `polled` describes.
    for (std::size_t i = 0; i + 2 < polled.size(); ++i) {
      if ((polled[i + 2].revents & (POLLIN | POLLHUP | POLLERR)) != 0) sessions[i]->on_readable(now);
    }
    if ((polled[1].revents & POLLIN) != 0) accept_clients();
    if ((polled[0].revents & POLLIN) != 0) {
      std::uint64_t count = 0;
      [[maybe_unused]] const auto drained = ::read(wake.get(), &count, sizeof(count));
      execute_commands();
    }
    for (const auto& session : sessions) session->release_due_replies(now);
    stream_cycle(now);
    for (const auto& session : sessions) session->flush(now);
    std::erase_if(sessions, [](const auto& session) { return !session->open(); });
    connections.store(sessions.size());
  }
  sessions.clear();
  connections.store(0);
}

Clock::time_point RtdeServer::Impl::next_wakeup(Clock::time_point now) const {
  auto wakeup = now + kIdleWakeup;
  for (const auto& session : sessions) {
    if (session->streaming()) wakeup = std::min(wakeup, epoch + cycle * static_cast<Clock::rep>(last_cycle + 1));
    if (const auto due = session->next_reply_due()) wakeup = std::min(wakeup, *due);
  }
  return wakeup;
}

void RtdeServer::Impl::stream_cycle(Clock::time_point now) {
  // Cycles missed while the machine was busy are skipped, not caught up: the controller
  // always sends the newest data and never the packages it could not send in time.
  const auto current = static_cast<std::uint64_t>((now - epoch) / cycle);
  if (current <= last_cycle) return;
  last_cycle = current;
  std::optional<ControllerSnapshot> snapshot;
  for (const auto& session : sessions) {
    if (!session->stream_due(current)) continue;
    if (!snapshot) snapshot = state->snapshot();
    session->stream(current, *snapshot);
  }
}

void RtdeServer::Impl::accept_clients() {
  while (true) {
    const int fd = ::accept4(listener.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN: none left; anything else concerns that one client only
    if (sessions.size() >= options.max_connections) {
      ::close(fd);
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    sessions.push_back(std::make_unique<RtdeSession>(fd, next_session_id++, shared));
  }
}

void RtdeServer::Impl::execute_commands() {
  std::vector<Command> todo;
  {
    std::lock_guard lock(commands_mutex);
    todo.swap(commands);
  }
  for (auto& c : todo) {
    if (std::holds_alternative<DropConnections>(c)) {
      sessions.clear();
    } else {
      for (const auto& session : sessions) session->send_text(std::get<RtdeTextMessage>(c));
    }
  }
}

RtdeServer::RtdeServer(std::shared_ptr<ControllerState> state, RtdeServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(state), std::move(options))) {}

RtdeServer::~RtdeServer() { stop(); }

std::uint16_t RtdeServer::port() const { return impl_->port; }

double RtdeServer::max_frequency() const { return impl_->max_frequency; }

void RtdeServer::stop() noexcept {
  impl_->stopping.store(true);
  impl_->notify();
  if (impl_->loop.joinable()) impl_->loop.join();
}

void RtdeServer::drop_connections() { impl_->command(DropConnections{}); }

void RtdeServer::stall_stream(bool stalled) { impl_->stream_stalled.store(stalled); }

void RtdeServer::set_response_delay(std::chrono::milliseconds delay) { impl_->response_delay_ms.store(delay.count()); }

void RtdeServer::set_fieldbus_enabled(bool enabled) { impl_->fieldbus_enabled.store(enabled); }

void RtdeServer::send_text_message(const RtdeTextMessage& message) { impl_->command(message); }

std::vector<RtdeTextMessage> RtdeServer::received_text_messages() const {
  std::lock_guard lock(impl_->log_mutex);
  return {impl_->text_log.begin(), impl_->text_log.end()};
}

std::size_t RtdeServer::connection_count() const { return impl_->connections.load(); }

}  // namespace pushmog::sim::ur
