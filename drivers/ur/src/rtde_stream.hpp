// The client's TCP connection to the controller, carrying whole RTDE packages, with a deadline
// on every wait. One thread may send while another receives (the client's reader thread); two
// threads must not send, or receive, at once.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "pushmog/drivers/ur/rtde_packages.hpp"

namespace pushmog::drivers::ur::detail {

class RtdeStream {
 public:
  using Clock = std::chrono::steady_clock;

  // Throws RtdeConnectFailed (refused, unreachable, or no answer within the timeout).
  static RtdeStream connect(const std::string& host, std::uint16_t port, std::chrono::milliseconds timeout);

  RtdeStream(RtdeStream&& other) noexcept;
  RtdeStream& operator=(RtdeStream&&) = delete;
  RtdeStream(const RtdeStream&) = delete;
  ~RtdeStream();

  // RtdeTimeout when the peer does not take the bytes by the deadline (the package may then be
  // half sent: the connection is unusable), RtdeConnectionLost when the connection is gone.
  void send(std::span<const std::uint8_t> package, Clock::time_point deadline);

  // The next whole package, or nothing if none is complete by the deadline (Clock::time_point::max()
  // waits without limit). RtdeConnectionLost at end of stream, RtdeMalformedPackage on bytes
  // that cannot be framed.
  std::optional<RtdeFrame> receive(Clock::time_point deadline);

  // Wakes a receive() blocked in another thread (it then reports the end of the stream) and
  // tells the peer we are gone; the descriptor stays open until destruction.
  void shutdown() noexcept;

 private:
  explicit RtdeStream(int fd);

  int fd_;
  RtdeFrameReader reader_;
};

}  // namespace pushmog::drivers::ur::detail
