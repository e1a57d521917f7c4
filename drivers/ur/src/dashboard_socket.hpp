// A TCP connection for a line-based protocol with every wait bounded: connecting, writing a
// line, reading a line. The Dashboard client turns its failures into DashboardErrors.
#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace pushmog::drivers::ur::detail {

class SocketFailure : public std::runtime_error {
 public:
  enum class Kind { connection, timeout };
  SocketFailure(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

class LineSocket {
 public:
  LineSocket() = default;
  ~LineSocket();
  LineSocket(LineSocket&& other) noexcept;
  LineSocket& operator=(LineSocket&& other) noexcept;

  // Tries every address `host` resolves to. Throws SocketFailure: timeout when no address
  // connected within `timeout`, connection otherwise (refused, unreachable, unknown host).
  static LineSocket connect(const std::string& host, std::uint16_t port, std::chrono::milliseconds timeout);

  // Sends `line` and a line end. Throws SocketFailure (connection, timeout).
  void write_line(std::string_view line, std::chrono::milliseconds timeout);
  // The next line, without its line end (LF, or CR LF). Throws SocketFailure: connection when
  // the peer closed or the line is unreasonably long, timeout when no whole line arrived.
  std::string read_line(std::chrono::milliseconds timeout);

  bool is_open() const { return fd_ >= 0; }
  void close();

 private:
  explicit LineSocket(int fd) : fd_(fd) {}

  int fd_ = -1;
  std::string pending_;  // bytes read past the last line returned
};

}  // namespace pushmog::drivers::ur::detail
