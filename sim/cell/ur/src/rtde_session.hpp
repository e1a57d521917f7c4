// One client connection of the simulated RTDE server: its protocol, recipes, stream and
// outgoing bytes. Runs on the server's thread only; a session never blocks: it reads what the
// socket has, queues replies, and sends what the socket takes.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "pushmog/drivers/ur/rtde_packages.hpp"
#include "pushmog/sim/ur/controller_state.hpp"
#include "pushmog/sim/ur/rtde_server.hpp"
#include "rtde_field_map.hpp"
#include "rtde_input_ownership.hpp"

namespace pushmog::sim::ur {

// What the sessions of one server share. The atomics are the fault hooks other threads set.
struct RtdeServerShared {
  const RtdeServerOptions& options;
  double max_frequency;
  ControllerState& state;
  RtdeInputOwnership& ownership;
  const std::atomic<bool>& fieldbus_enabled;
  const std::atomic<bool>& stream_stalled;
  const std::atomic<std::int64_t>& response_delay_ms;
  std::function<void(drivers::ur::RtdeTextMessage)> log_text;
};

class RtdeSession {
 public:
  using Clock = std::chrono::steady_clock;

  // Adopts the accepted, non-blocking socket.
  RtdeSession(int fd, std::uint64_t id, RtdeServerShared& shared);
  // Closes the socket and frees the inputs the session owned.
  ~RtdeSession();
  RtdeSession(const RtdeSession&) = delete;
  RtdeSession& operator=(const RtdeSession&) = delete;

  int fd() const { return fd_; }
  bool open() const { return status_ != Status::Closed; }
  bool wants_to_write() const { return pending() > 0; }

  void on_readable(Clock::time_point now);
  void flush(Clock::time_point now);
  void release_due_replies(Clock::time_point now);
  std::optional<Clock::time_point> next_reply_due() const;

  bool streaming() const;
  bool stream_due(std::uint64_t cycle) const;
  void stream(std::uint64_t cycle, const ControllerSnapshot& state);

  void send_text(drivers::ur::RtdeTextMessage message);

 private:
  enum class Status { Open, ClosingAfterFlush, Closed };

  struct OutputRecipe {
    std::uint8_t id;
    std::vector<const OutputReader*> readers;
    std::uint64_t cycles_apart;
  };
  struct InputRecipe {
    std::vector<drivers::ur::RtdeType> types;
    std::vector<const InputWriter*> writers;
  };

  void handle(const drivers::ur::RtdeFrame& frame, Clock::time_point now);
  void on_request_protocol_version(std::uint16_t version, Clock::time_point now);
  void on_setup_outputs(const drivers::ur::RtdeSetupOutputs& setup, Clock::time_point now);
  void on_setup_inputs(const drivers::ur::RtdeSetupInputs& setup, Clock::time_point now);
  void on_start(Clock::time_point now);
  void on_inputs(const drivers::ur::RtdeDataPackage& data);
  void reply(const drivers::ur::RtdeControllerPackage& package, Clock::time_point now);
  void enqueue(const std::vector<std::uint8_t>& bytes);
  // Tells the client why in an EXCEPTION message, then closes once that is sent.
  void abort(const std::string& reason);
  std::size_t pending() const { return out_.size() - out_sent_; }

  int fd_;
  std::uint64_t id_;
  RtdeServerShared& shared_;
  Status status_ = Status::Open;
  drivers::ur::RtdeFrameReader reader_;
  // The controller's protocol until the client asks for another.
  drivers::ur::RtdeProtocol protocol_ = drivers::ur::RtdeProtocol::V1;

  std::optional<OutputRecipe> output_;
  bool output_refused_ = false;
  std::uint8_t output_setups_ = 0;
  std::vector<InputRecipe> inputs_;  // recipe id = index + 1
  bool started_ = false;
  std::uint64_t next_stream_cycle_ = 0;

  std::deque<std::pair<Clock::time_point, std::vector<std::uint8_t>>> delayed_replies_;
  std::vector<std::uint8_t> out_;
  std::size_t out_sent_ = 0;
  std::optional<Clock::time_point> blocked_since_;
};

}  // namespace pushmog::sim::ur
