#include "tcp_transport.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>

#include <array>
#include <cerrno>
#include <system_error>

namespace pushmog::sim::robotiq {

namespace {

// How often the thread looks at the stop flag.
constexpr int kPollMs = 50;
constexpr std::uint32_t kPollUs = 50'000;

[[noreturn]] void throw_errno(const char* what) { throw std::system_error(errno, std::generic_category(), what); }

UniqueFd listen_on_loopback(std::uint16_t port) {
  UniqueFd fd(socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd.valid()) throw_errno("socket");
  const int on = 1;
  if (setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) == -1) throw_errno("SO_REUSEADDR");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (bind(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) == -1) throw_errno("bind");
  if (listen(fd.get(), 4) == -1) throw_errno("listen");
  return fd;
}

std::uint16_t bound_port(int fd) {
  sockaddr_in address{};
  socklen_t size = sizeof address;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) == -1) throw_errno("getsockname");
  return ntohs(address.sin_port);
}

}  // namespace

TcpTransport::TcpTransport(GripperModel& model, std::function<SimTime()> clock, LinkControl& control, int slave_id,
                           std::uint16_t port)
    : control_(control),
      listener_(listen_on_loopback(port)),
      port_(bound_port(listener_.get())),
      responder_(model, std::move(clock), control, slave_id) {
  // Used for framing only: the sockets are the transport's own.
  ctx_ = modbus_new_tcp("127.0.0.1", port_);
  if (ctx_ == nullptr) throw_errno("modbus_new_tcp");
  if (modbus_set_indication_timeout(ctx_, 0, kPollUs) == -1 || modbus_set_byte_timeout(ctx_, 0, kPollUs) == -1) {
    const int error = errno;
    modbus_free(ctx_);
    throw std::system_error(error, std::generic_category(), "configure the TCP context");
  }
  thread_.start([this] { run(); });
}

TcpTransport::~TcpTransport() {
  thread_.join();
  modbus_free(ctx_);
}

void TcpTransport::run() {
  while (!control_.stopping()) {
    pollfd waiting{listener_.get(), POLLIN, 0};
    const int ready = poll(&waiting, 1, kPollMs);
    if (ready == 0 || (ready == -1 && errno == EINTR)) continue;
    if (ready == -1) throw_errno("poll on the Modbus TCP listener");
    UniqueFd connection(accept4(listener_.get(), nullptr, nullptr, SOCK_CLOEXEC));
    if (!connection.valid()) {
      // The master gave up before the accept: nothing to serve.
      if (errno == ECONNABORTED || errno == EINTR) continue;
      throw_errno("accept on the Modbus TCP listener");
    }
    const int on = 1;
    if (setsockopt(connection.get(), IPPROTO_TCP, TCP_NODELAY, &on, sizeof on) == -1) throw_errno("TCP_NODELAY");
    modbus_set_socket(ctx_, connection.get());
    serve_connection();
    modbus_set_socket(ctx_, -1);
  }
}

void TcpTransport::serve_connection() {
  std::array<std::uint8_t, MODBUS_TCP_MAX_ADU_LENGTH> request{};
  while (!control_.stopping()) {
    const int length = modbus_receive(ctx_, request.data());
    if (length > 0) {
      // A failed reply means the master went away.
      if (responder_.serve(ctx_, request.data(), length) == -1) return;
      continue;
    }
    if (length == 0 || errno == ETIMEDOUT) continue;
    // The master closed the connection, or sent something that is not Modbus TCP, after which
    // the stream cannot be resynchronised: drop the connection, as a gateway does.
    return;
  }
}

}  // namespace pushmog::sim::robotiq
