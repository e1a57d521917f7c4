#include "pushmog/drivers/ur/script_client.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <regex>
#include <sstream>
#include <utility>

namespace pushmog::drivers::ur {
namespace {

// URControl wants the sender to read before closing; its state stream starts at once, and a
// few packets' worth is enough.
constexpr std::size_t kBytesToRead = 79;
constexpr std::chrono::milliseconds kReadWindow{300};

bool at_least(ControllerVersion have, int major, int minor) {
  return have.major > major || (have.major == major && have.minor >= minor);
}

std::string errno_text() { return std::strerror(errno); }

// A socket that is closed whatever happens.
class Socket {
 public:
  explicit Socket(int fd) : fd_(fd) {}
  Socket(Socket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket() {
    if (fd_ >= 0) ::close(fd_);
  }
  int fd() const { return fd_; }

 private:
  int fd_;
};

int wait_for(int fd, short events, std::chrono::milliseconds timeout) {
  pollfd p{fd, events, 0};
  return ::poll(&p, 1, static_cast<int>(timeout.count()));
}

Socket connect_to(const ScriptPort& port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port.port);
  if (const int rc = ::getaddrinfo(port.host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    throw ScriptError("script port " + port.host + ":" + service + ": " + ::gai_strerror(rc));
  }
  std::string last_error = "no address";
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    Socket socket(::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol));
    if (socket.fd() < 0) {
      last_error = errno_text();
      continue;
    }
    if (::connect(socket.fd(), a->ai_addr, a->ai_addrlen) != 0 && errno != EINPROGRESS) {
      last_error = errno_text();
      continue;
    }
    if (wait_for(socket.fd(), POLLOUT, port.timeout) <= 0) {
      last_error = "no answer within " + std::to_string(port.timeout.count()) + " ms";
      continue;
    }
    int error = 0;
    socklen_t length = sizeof error;
    ::getsockopt(socket.fd(), SOL_SOCKET, SO_ERROR, &error, &length);
    if (error != 0) {
      last_error = std::strerror(error);
      continue;
    }
    ::freeaddrinfo(found);
    return socket;
  }
  ::freeaddrinfo(found);
  throw ScriptError("cannot connect to the script port " + port.host + ":" + service + ": " + last_error);
}

}  // namespace

std::string expand_version_gates(std::string_view program, ControllerVersion version) {
  static const std::regex gate(R"(^(\s*)\$(\d+)\.(\d+)(?:\|(\d+)\.(\d+))?\s?(.*)$)");
  std::istringstream lines{std::string(program)};
  std::string out, line;
  while (std::getline(lines, line)) {
    std::smatch m;
    if (std::regex_match(line, m, gate)) {
      const bool e_series = version.major >= 5;
      const bool has_cb3 = m[4].matched;
      if (!e_series && !has_cb3) continue;  // an e-Series-only gate on a CB3
      const int major = std::stoi((e_series || !has_cb3 ? m[2] : m[4]).str());
      const int minor = std::stoi((e_series || !has_cb3 ? m[3] : m[5]).str());
      if (!at_least(version, major, minor)) continue;
      line = m[1].str() + m[6].str();
    }
    out += line;
    out += '\n';
  }
  return out;
}

void check_program_framing(std::string_view program) {
  if (program.empty()) throw ScriptError("the program is empty");
  if (program.back() != '\n') throw ScriptError("the program must end with a newline");
  for (std::size_t i = 0; i < program.size(); ++i) {
    if (static_cast<unsigned char>(program[i]) > 0x7F) {
      throw ScriptError("the program has a non-ASCII byte at offset " + std::to_string(i));
    }
  }
  std::istringstream lines{std::string(program)};
  std::string line, last;
  std::size_t number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (number == 1) {
      if (line.rfind("def ", 0) != 0 && line.rfind("sec ", 0) != 0) {
        throw ScriptError("line 1 must start with 'def' or 'sec' in column 1");
      }
      continue;
    }
    if (line.empty()) continue;
    if (line != "end" && line.front() != ' ') {
      throw ScriptError("line " + std::to_string(number) +
                        " must be indented: only the first line and the final 'end' start in column 1");
    }
    last = line;
  }
  if (last != "end") throw ScriptError("the last line must be 'end' in column 1");
}

void send_program(const ScriptPort& port, std::string_view program) {
  check_program_framing(program);
  const Socket socket = connect_to(port);
  std::size_t sent = 0;
  while (sent < program.size()) {
    if (wait_for(socket.fd(), POLLOUT, port.timeout) <= 0) {
      throw ScriptError("the script port took no data for " + std::to_string(port.timeout.count()) + " ms");
    }
    const ssize_t n = ::send(socket.fd(), program.data() + sent, program.size() - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      throw ScriptError("sending the program: " + errno_text());
    }
    sent += static_cast<std::size_t>(n);
  }
  // What the controller sends is not needed, only read; a port that sends nothing is fine.
  std::size_t read = 0;
  const auto until = std::chrono::steady_clock::now() + kReadWindow;
  char buffer[256];
  while (read < kBytesToRead) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    if (left.count() <= 0 || wait_for(socket.fd(), POLLIN, left) <= 0) break;
    const ssize_t n = ::recv(socket.fd(), buffer, sizeof buffer, 0);
    if (n <= 0) break;
    read += static_cast<std::size_t>(n);
  }
}

}  // namespace pushmog::drivers::ur
