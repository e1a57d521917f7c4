// A raw RTDE peer for the tests: a blocking loopback socket that sends exact bytes and reads
// whole packages, so that the simulated server is checked byte for byte, not through the
// client under test.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushmog/drivers/ur/rtde_packages.hpp"

namespace pushmog::drivers::ur::test {

class RtdeTestPeer {
 public:
  explicit RtdeTestPeer(std::uint16_t port, int receive_buffer = 0) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    if (fd_ < 0) throw std::runtime_error("socket failed");
    if (receive_buffer > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof(receive_buffer));
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
      ::close(fd_);
      throw std::runtime_error("connect failed");
    }
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  }
  RtdeTestPeer(const RtdeTestPeer&) = delete;
  RtdeTestPeer& operator=(const RtdeTestPeer&) = delete;
  ~RtdeTestPeer() { ::close(fd_); }

  void send(const std::vector<std::uint8_t>& bytes) const {
    if (::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(bytes.size()))
      throw std::runtime_error("send failed");
  }

  // The next whole package; std::runtime_error on timeout or end of stream.
  RtdeFrame receive(std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (auto frame = reader_.next()) return *frame;
      if (!read_some(deadline)) throw std::runtime_error("no package within the timeout, or end of stream");
    }
  }

  // The next package that is not an output data package (replies and text messages).
  RtdeFrame receive_reply(std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
    while (true) {
      auto frame = receive(timeout);
      if (frame.type != RtdePackageType::DataPackage) return frame;
    }
  }

  // True when the server closes the connection within the timeout (packages before that are read
  // and dropped).
  bool closed_within(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!read_some(deadline)) return eof_;
    }
    return eof_;
  }

 private:
  bool read_some(std::chrono::steady_clock::time_point deadline) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd entry{fd_, POLLIN, 0};
    if (::poll(&entry, 1, static_cast<int>(left.count())) <= 0) return false;
    std::array<std::uint8_t, 65536> chunk{};
    const auto n = ::recv(fd_, chunk.data(), chunk.size(), 0);
    if (n <= 0) {
      eof_ = true;
      return false;
    }
    reader_.feed(std::span<const std::uint8_t>(chunk.data(), static_cast<std::size_t>(n)));
    return true;
  }

  int fd_;
  bool eof_ = false;
  RtdeFrameReader reader_;
};

}  // namespace pushmog::drivers::ur::test
