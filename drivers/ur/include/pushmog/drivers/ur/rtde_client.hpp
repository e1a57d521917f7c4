// An RTDE client for one connection to a UR controller (port 30004). The constructor connects,
// negotiates protocol 2 (falling back to 1) and reads the controller version; then set up one
// output recipe and any number of input recipes, start(), and read the newest state.
//
// A reader thread owns the receiving side for the whole connection: it keeps only the newest
// output package (no queue to fall behind on), hands each setup reply to the one request
// waiting for it, and keeps the controller's text messages in a bounded inbox. When the
// connection ends it records why; every later call and every waiter gets that error
// (RtdeConnectionLost, or RtdeProtocolError when the controller sent something unreadable). A
// reply that does not come within the reply timeout ends the connection too, because a late
// reply would be taken for the next one's. Reconnecting is making a new client.
//
// Every method may be called from any thread; requests (setups, start, pause) are serialised.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "pushmog/drivers/ur/rtde_packages.hpp"
#include "pushmog/drivers/ur/rtde_recipe.hpp"
#include "pushmog/drivers/ur/rtde_state.hpp"

namespace pushmog::drivers::ur {

namespace detail {
class RtdeStream;
}

struct RtdeClientOptions {
  std::chrono::milliseconds connect_timeout{2000};
  // Per request, and per package sent; ur_rtde waits 5 s for START's reply.
  std::chrono::milliseconds reply_timeout{5000};
  // The oldest text message is dropped when the inbox is full.
  std::size_t text_message_capacity = 64;
};

class RtdeClient {
 public:
  using Clock = std::chrono::steady_clock;

  // RtdeConnectFailed, RtdeIncompatibleVersion, RtdeTimeout, RtdeConnectionLost.
  explicit RtdeClient(const std::string& host, std::uint16_t port = kRtdePort, RtdeClientOptions options = {});
  // Closes the connection and joins the reader; never throws, never waits on the controller.
  ~RtdeClient();
  RtdeClient(const RtdeClient&) = delete;
  RtdeClient& operator=(const RtdeClient&) = delete;

  RtdeProtocol protocol() const;
  const RtdeControllerVersion& controller_version() const { return version_; }
  // 500 Hz for e-Series (major 5 and later), 125 Hz for CB3.
  double max_frequency() const;

  // Replaces the output recipe (the controller keeps one); only while paused, since packages of
  // the old recipe could still be in flight. `frequency` defaults to max_frequency() and is not
  // sent under protocol 1. RtdeFieldNotFound lists the names the controller does not know;
  // std::invalid_argument for a frequency outside (0, max_frequency()]; std::logic_error when
  // started.
  std::shared_ptr<const RtdeRecipe> setup_outputs(const std::vector<std::string>& names,
                                                  std::optional<double> frequency = std::nullopt);

  // A new input recipe (the controller numbers them 1, 2, 3, ...). RtdeFieldInUse lists the
  // fields another client or a fieldbus owns, RtdeFieldNotFound the unknown names.
  RtdeRecipe setup_inputs(const std::vector<std::string>& names);

  // RtdeRequestRefused when the controller does not accept.
  void start();
  void pause();
  bool started() const;

  // The newest state, or nothing before the first package.
  std::optional<RtdeState> latest() const;

  // The newest state once its sequence is beyond `after_sequence` (0: any state); RtdeTimeout
  // when none arrives in time, which is how a caller sees a stalled stream.
  RtdeState wait_for_state(std::uint64_t after_sequence, std::chrono::milliseconds timeout) const;

  // Writes the values of an input recipe of this connection, in recipe order and of its types
  // (std::invalid_argument otherwise). The controller applies them in the cycle they arrive.
  void send_inputs(const RtdeRecipe& recipe, std::span<const RtdeValue> values);

  // Ends up in the controller's log (PolyScope); EXCEPTION means this client cannot go on.
  void send_text_message(const RtdeTextMessage& message);

  // The oldest unread message from the controller, or nothing after the timeout.
  std::optional<RtdeTextMessage> wait_for_text_message(std::chrono::milliseconds timeout);
  std::size_t dropped_text_messages() const;

  // False once the connection ended, for whatever reason.
  bool connected() const;
  void disconnect() noexcept;

 private:
  void negotiate_protocol();
  void read_loop() noexcept;
  void handle(const RtdeFrame& frame);
  void store_state(RtdeDataPackage data);
  RtdeControllerPackage request(const RtdeClientPackage& package, RtdePackageType reply, const char* name);
  void send_package(const RtdeClientPackage& package);
  // Records why the connection ended (the first reason wins) and wakes every waiter.
  void fail(std::exception_ptr reason) noexcept;
  void throw_if_failed() const;  // with mutex_ held

  RtdeClientOptions options_;
  std::unique_ptr<detail::RtdeStream> stream_;
  RtdeControllerVersion version_{};

  std::mutex request_mutex_;  // one request in flight
  std::mutex send_mutex_;     // one writer on the socket
  std::mutex disconnect_mutex_;

  mutable std::mutex mutex_;  // everything below
  mutable std::condition_variable changed_;
  std::exception_ptr failure_;
  RtdeProtocol protocol_ = RtdeProtocol::V1;  // the controller's until a version is accepted
  RtdeProtocol proposed_protocol_ = RtdeProtocol::V1;
  std::optional<RtdePackageType> awaited_reply_;
  std::optional<RtdeControllerPackage> reply_;
  std::shared_ptr<const RtdeRecipe> output_recipe_;
  bool started_ = false;
  std::uint64_t sequence_ = 0;
  std::optional<RtdeState> latest_;
  std::deque<RtdeTextMessage> inbox_;
  std::size_t dropped_text_messages_ = 0;

  std::thread reader_;  // last: it starts once everything above exists
};

}  // namespace pushmog::drivers::ur
