// RtdeClient under the simulated controller's faults: a dropped connection, a stalled stream,
// slow replies, a server that goes away. Each fault must end in a typed error within a bounded
// time, reconnecting must work once it clears, and nothing may hang.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <atomic>
#include <exception>
#include <future>
#include <memory>
#include <string>
#include <thread>

#include "pushmog/drivers/ur/rtde_client.hpp"
#include "pushmog/drivers/ur/rtde_errors.hpp"
#include "pushmog/drivers/ur/rtde_packages.hpp"
#include "rtde_test_cell.hpp"

namespace pushmog::drivers::ur {
namespace {

using namespace std::chrono_literals;
using sim::ur::test::eventually;
using sim::ur::test::SimulatedController;
using Clock = std::chrono::steady_clock;

constexpr const char* kLocalhost = "127.0.0.1";

// A controller that answers the n-th package it receives with the n-th scripted byte string,
// whatever was asked: for what the simulated server never does, a broken controller.
class ScriptedController {
 public:
  explicit ScriptedController(std::vector<std::vector<std::uint8_t>> answers)
      : listener_(::socket(AF_INET, SOCK_STREAM, 0)), answers_(std::move(answers)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(listener_, reinterpret_cast<const sockaddr*>(&address), sizeof(address));
    ::listen(listener_, 1);
    socklen_t length = sizeof(address);
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ScriptedController(const ScriptedController&) = delete;
  ScriptedController& operator=(const ScriptedController&) = delete;
  ~ScriptedController() {
    done_ = true;
    thread_.join();
    ::close(listener_);
  }
  std::uint16_t port() const { return port_; }

 private:
  // Polls in short steps so that the destructor's flag ends it.
  bool readable(int fd) const {
    while (!done_) {
      pollfd entry{fd, POLLIN, 0};
      if (::poll(&entry, 1, 10) > 0) return true;
    }
    return false;
  }

  void serve() {
    if (!readable(listener_)) return;
    const int fd = ::accept(listener_, nullptr, nullptr);
    RtdeFrameReader reader;
    std::size_t answered = 0;
    std::array<std::uint8_t, 4096> chunk{};
    while (answered < answers_.size() && readable(fd)) {
      const auto n = ::recv(fd, chunk.data(), chunk.size(), 0);
      if (n <= 0) break;
      reader.feed(std::span<const std::uint8_t>(chunk.data(), static_cast<std::size_t>(n)));
      while (answered < answers_.size() && reader.next()) {
        const auto& bytes = answers_[answered++];
        ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
      }
    }
    // Keep the connection open: the client must find the fault in what it got, not in a close.
    while (readable(fd)) {
      if (::recv(fd, chunk.data(), chunk.size(), 0) <= 0) break;
    }
    ::close(fd);
  }

  int listener_;
  std::uint16_t port_ = 0;
  std::vector<std::vector<std::uint8_t>> answers_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

const std::vector<std::uint8_t> kAccepted{0x00, 0x04, 0x56, 0x01};
const std::vector<std::uint8_t> kVersion{0x00, 0x13, 0x76, 0, 0, 0, 5, 0, 0, 0, 12, 0, 0, 0, 2, 0, 0, 0, 0};

std::unique_ptr<RtdeClient> streaming_client(const SimulatedController& cell, RtdeClientOptions options = {}) {
  auto client = std::make_unique<RtdeClient>(kLocalhost, cell.server.port(), options);
  client->setup_outputs({"timestamp", "robot_mode", "actual_TCP_pose"});
  client->setup_inputs({input_int_register(24)});
  client->start();
  client->wait_for_state(0, 2s);
  return client;
}

TEST(RtdeFaults, DroppedConnectionReachesEveryWaiterAndAReconnectWorks) {
  SimulatedController cell;
  auto client = streaming_client(cell);
  cell.server.stall_stream(true);  // so that the waiters below are waiting when the drop comes
  const auto newest = client->latest()->sequence();

  auto waiter = [&] {
    const auto begin = Clock::now();
    try {
      client->wait_for_state(newest + 1000, 10s);
    } catch (const RtdeConnectionLost&) {
      return Clock::now() - begin;
    }
    throw std::runtime_error("wait_for_state ended without RtdeConnectionLost");
  };
  auto first = std::async(std::launch::async, waiter);
  auto second = std::async(std::launch::async, waiter);
  std::this_thread::sleep_for(100ms);
  cell.server.drop_connections();

  ASSERT_EQ(first.wait_for(5s), std::future_status::ready);
  ASSERT_EQ(second.wait_for(5s), std::future_status::ready);
  EXPECT_LT(first.get(), 3s);
  EXPECT_LT(second.get(), 3s);
  EXPECT_FALSE(client->connected());
  EXPECT_THROW(client->latest(), RtdeConnectionLost);
  const std::vector<RtdeValue> values{std::int32_t{1}};
  EXPECT_THROW(client->send_inputs(RtdeRecipe(1, {{input_int_register(24), RtdeType::Int32}}), values),
               RtdeConnectionLost);

  // The fault clears; a new client takes the same inputs again (the old owner is gone).
  cell.server.stall_stream(false);
  auto again = streaming_client(cell);
  EXPECT_GT(again->wait_for_state(0, 2s).sequence(), 0u);
}

TEST(RtdeFaults, AStalledStreamIsSeenAsATimeoutWhileTheConnectionStays) {
  SimulatedController cell;
  auto client = streaming_client(cell);
  cell.server.stall_stream(true);
  // Packages already sent may still arrive; after that the state must stop changing.
  std::this_thread::sleep_for(50ms);
  const auto newest = client->latest()->sequence();
  const auto begin = Clock::now();
  EXPECT_THROW(client->wait_for_state(newest, 200ms), RtdeTimeout);
  const auto waited = Clock::now() - begin;
  EXPECT_GE(waited, 190ms);
  EXPECT_LT(waited, 2s);
  EXPECT_TRUE(client->connected());
  // The state says how old it is.
  EXPECT_GE(Clock::now() - client->latest()->received_at(), 200ms);

  cell.server.stall_stream(false);
  EXPECT_GT(client->wait_for_state(newest, 2s).sequence(), newest);
}

TEST(RtdeFaults, SlowRepliesWithinTheTimeoutSucceed) {
  SimulatedController cell;
  cell.server.set_response_delay(100ms);
  RtdeClientOptions options;
  options.reply_timeout = 2s;
  const auto begin = Clock::now();
  RtdeClient client(kLocalhost, cell.server.port(), options);
  client.setup_outputs({"timestamp"});
  // Negotiation, version and setup: three replies at least 100 ms late each.
  EXPECT_GE(Clock::now() - begin, 300ms);
  client.start();
  EXPECT_GT(client.wait_for_state(0, 2s).sequence(), 0u);
}

TEST(RtdeFaults, RepliesBeyondTheTimeoutFailTypedAndEndTheConnection) {
  SimulatedController cell;
  RtdeClientOptions options;
  options.reply_timeout = 300ms;
  RtdeClient client(kLocalhost, cell.server.port(), options);
  cell.server.set_response_delay(2s);
  const auto begin = Clock::now();
  EXPECT_THROW(client.setup_outputs({"timestamp"}), RtdeTimeout);
  EXPECT_LT(Clock::now() - begin, 2s);
  // The late reply would be read as the next one's, so the client closed the connection.
  EXPECT_FALSE(client.connected());
  EXPECT_THROW(client.start(), RtdeConnectionLost);
}

TEST(RtdeFaults, ANegotiationThatNeverAnswersIsBounded) {
  SimulatedController cell;
  cell.server.set_response_delay(5s);
  RtdeClientOptions options;
  options.reply_timeout = 200ms;
  const auto begin = Clock::now();
  EXPECT_THROW(RtdeClient(kLocalhost, cell.server.port(), options), RtdeTimeout);
  EXPECT_LT(Clock::now() - begin, 2s);
}

TEST(RtdeFaults, AServerThatStopsEndsTheSessionTyped) {
  auto cell = std::make_unique<SimulatedController>();
  auto client = streaming_client(*cell);
  const auto newest = client->latest()->sequence();
  cell->server.stop();
  // Packages sent before the stop may still be read; the end must follow, not a timeout.
  auto after = newest;
  EXPECT_THROW(
      while (true) after = client->wait_for_state(after, 3s).sequence(), RtdeConnectionLost);
  EXPECT_FALSE(client->connected());
}

TEST(RtdeFaults, DestructionNeverWaitsOnTheController) {
  SimulatedController cell;
  auto client = streaming_client(cell);
  cell.server.stall_stream(true);
  cell.server.set_response_delay(10s);
  const auto begin = Clock::now();
  client.reset();
  EXPECT_LT(Clock::now() - begin, 1s);
  EXPECT_TRUE(eventually([&] { return cell.server.connection_count() == 0; }));
}

TEST(RtdeFaults, TheServerStopsPromptlyWithClientsConnected) {
  auto cell = std::make_unique<SimulatedController>();
  auto client = streaming_client(*cell);
  const auto begin = Clock::now();
  cell.reset();
  EXPECT_LT(Clock::now() - begin, 1s);
  EXPECT_TRUE(eventually([&] { return !client->connected(); }, 3s));
}

TEST(RtdeFaults, AControllerSendingGarbageFailsWithAProtocolError) {
  ScriptedController controller({{0x00, 0x02, 0x56}});
  RtdeClientOptions options;
  options.reply_timeout = 2s;
  EXPECT_THROW(RtdeClient(kLocalhost, controller.port(), options), RtdeMalformedPackage);
}

TEST(RtdeFaults, AReplyOfTheWrongKindIsAProtocolError) {
  ScriptedController controller({{0x00, 0x04, 0x53, 0x01}});
  EXPECT_THROW(RtdeClient(kLocalhost, controller.port()), RtdeProtocolError);
}

TEST(RtdeFaults, ADataPackageBeforeAnyOutputRecipeEndsTheSession) {
  auto unsolicited = kVersion;
  unsolicited.insert(unsolicited.end(), {0x00, 0x0C, 0x55, 0x01, 0, 0, 0, 0, 0, 0, 0, 0});
  ScriptedController controller({kAccepted, unsolicited});
  RtdeClient client(kLocalhost, controller.port());
  EXPECT_THROW(client.wait_for_state(0, 2s), RtdeProtocolError);
  EXPECT_FALSE(client.connected());
}

TEST(RtdeFaults, ASetupReplyWithTheWrongTypeCountIsAProtocolError) {
  const std::vector<std::uint8_t> one_type{0x00, 0x0A, 0x4F, 0x01, 'D', 'O', 'U', 'B', 'L', 'E'};
  ScriptedController controller({kAccepted, kVersion, one_type});
  RtdeClient client(kLocalhost, controller.port());
  EXPECT_THROW(client.setup_outputs({"timestamp", "actual_q"}), RtdeProtocolError);
}

TEST(RtdeFaults, ConnectionsBeyondTheServersLimitAreClosed) {
  sim::ur::RtdeServerOptions options;
  options.max_connections = 1;
  SimulatedController cell(options);
  RtdeClient first(kLocalhost, cell.server.port());
  EXPECT_THROW(RtdeClient(kLocalhost, cell.server.port()), RtdeConnectionLost);
  EXPECT_TRUE(first.connected());
}

}  // namespace
}  // namespace pushmog::drivers::ur
