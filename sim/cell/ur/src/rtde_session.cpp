#include "rtde_session.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <string>
#include <type_traits>

#include "pushmog/drivers/ur/rtde_errors.hpp"
#include "pushmog/drivers/ur/rtde_fields.hpp"

namespace pushmog::sim::ur {
namespace {

using namespace drivers::ur;

constexpr std::size_t kMaxInputRecipes = 255;  // ids are uint8, 0 means refused
constexpr std::size_t kMaxTextLength = 255;
constexpr int kMaxReadsPerWakeup = 16;  // fairness between connections
const std::string kSource = "RTDE";

RtdeTextMessage text(RtdeTextLevel level, std::string message) { return {std::move(message), kSource, level}; }

}  // namespace

RtdeSession::RtdeSession(int fd, std::uint64_t id, RtdeServerShared& shared) : fd_(fd), id_(id), shared_(shared) {}

RtdeSession::~RtdeSession() {
  ::shutdown(fd_, SHUT_RDWR);
  ::close(fd_);
  shared_.ownership.release(id_);
}

void RtdeSession::on_readable(Clock::time_point now) {
  std::array<std::uint8_t, 65536> chunk{};
  for (int reads = 0; reads < kMaxReadsPerWakeup && status_ == Status::Open; ++reads) {
    const auto n = ::recv(fd_, chunk.data(), chunk.size(), MSG_DONTWAIT);
    if (n == 0) {
      status_ = Status::Closed;
      return;
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) status_ = Status::Closed;
      return;
    }
    reader_.feed(std::span<const std::uint8_t>(chunk.data(), static_cast<std::size_t>(n)));
    try {
      while (status_ == Status::Open) {
        const auto frame = reader_.next();
        if (!frame) break;
        handle(*frame, now);
      }
    } catch (const RtdeMalformedPackage& error) {
      abort(error.what());
    }
  }
}

void RtdeSession::handle(const RtdeFrame& frame, Clock::time_point now) {
  const auto package = decode_client_package(frame, protocol_);
  std::visit(
      [&](const auto& p) {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, RtdeRequestProtocolVersion>) {
          on_request_protocol_version(p.version, now);
        } else if constexpr (std::is_same_v<P, RtdeGetUrcontrolVersion>) {
          reply(shared_.options.version, now);
        } else if constexpr (std::is_same_v<P, RtdeTextMessage>) {
          shared_.log_text(p);
        } else if constexpr (std::is_same_v<P, RtdeSetupOutputs>) {
          on_setup_outputs(p, now);
        } else if constexpr (std::is_same_v<P, RtdeSetupInputs>) {
          on_setup_inputs(p, now);
        } else if constexpr (std::is_same_v<P, RtdeStart>) {
          on_start(now);
        } else if constexpr (std::is_same_v<P, RtdePause>) {
          started_ = false;
          reply(RtdePauseReply{true}, now);
        } else {
          static_assert(std::is_same_v<P, RtdeDataPackage>);
          on_inputs(p);
        }
      },
      package);
}

void RtdeSession::on_request_protocol_version(std::uint16_t version, Clock::time_point now) {
  const bool accepted = version == 1 || (version == 2 && shared_.options.protocol_2);
  // The reply's layout is the same in both protocols; what follows it is in the new one.
  reply(RtdeProtocolVersionReply{accepted}, now);
  if (accepted) protocol_ = static_cast<RtdeProtocol>(version);
}

void RtdeSession::on_setup_outputs(const RtdeSetupOutputs& setup, Clock::time_point now) {
  OutputRecipe recipe{0, {}, 1};
  std::vector<RtdeSetupAnswer> answers;
  bool all_found = !setup.names.empty();
  for (const auto& name : setup.names) {
    const auto* reader = rtde_output_reader(name);
    if (reader == nullptr) {
      answers.emplace_back(RtdeFieldRefusal::NotFound);
      all_found = false;
      continue;
    }
    answers.emplace_back(*rtde_output_field_type(name));
    recipe.readers.push_back(reader);
  }
  const bool v2 = protocol_ == RtdeProtocol::V2;
  bool frequency_ok = true;
  if (v2) {
    // The guide: the package goes out every floor(max / f) control cycles.
    frequency_ok = setup.frequency > 0.0 && setup.frequency <= shared_.max_frequency;
    if (frequency_ok)
      recipe.cycles_apart = std::max<std::uint64_t>(
          1, static_cast<std::uint64_t>(std::floor(shared_.max_frequency / setup.frequency)));
    else
      send_text(text(RtdeTextLevel::Error, "output frequency " + std::to_string(setup.frequency) +
                                               " Hz is outside (0, " + std::to_string(shared_.max_frequency) + "]"));
  }
  const bool accepted = all_found && frequency_ok;
  if (accepted) {
    output_setups_ = static_cast<std::uint8_t>(output_setups_ % 255 + 1);
    recipe.id = output_setups_;
    output_ = std::move(recipe);
  } else {
    // "If any entry is NOT_FOUND the recipe is invalid and the controller will not output it."
    output_.reset();
  }
  output_refused_ = !accepted;
  RtdeSetupOutputsReply answer{std::nullopt, std::move(answers)};
  if (v2) answer.recipe_id = accepted ? output_->id : std::uint8_t{0};
  reply(answer, now);
}

void RtdeSession::on_setup_inputs(const RtdeSetupInputs& setup, Clock::time_point now) {
  const auto in_use = shared_.ownership.in_use(setup.names, id_, shared_.fieldbus_enabled.load());
  InputRecipe recipe;
  std::vector<RtdeSetupAnswer> answers;
  bool accepted = !setup.names.empty();
  for (std::size_t i = 0; i < setup.names.size(); ++i) {
    const auto type = rtde_input_field_type(setup.names[i]);
    if (!type) {
      answers.emplace_back(RtdeFieldRefusal::NotFound);
      accepted = false;
    } else if (in_use[i]) {
      answers.emplace_back(RtdeFieldRefusal::InUse);
      accepted = false;
    } else {
      answers.emplace_back(*type);
      recipe.types.push_back(*type);
      recipe.writers.push_back(rtde_input_writer(setup.names[i]));
    }
  }
  if (accepted && inputs_.size() == kMaxInputRecipes) {
    send_text(text(RtdeTextLevel::Error, "no more than 255 input recipes on one connection"));
    accepted = false;
  }
  std::uint8_t id = 0;
  if (accepted) {
    shared_.ownership.claim(setup.names, id_);
    inputs_.push_back(std::move(recipe));
    id = static_cast<std::uint8_t>(inputs_.size());
  }
  reply(RtdeSetupInputsReply{id, std::move(answers)}, now);
}

void RtdeSession::on_start(Clock::time_point now) {
  // With no output recipe at all a client may still start, to write inputs (ur_rtde's IO
  // interface does); a refused recipe is not output.
  const bool accepted = !output_refused_;
  if (accepted) {
    started_ = true;
    next_stream_cycle_ = 0;
  }
  reply(RtdeStartReply{accepted}, now);
}

void RtdeSession::on_inputs(const RtdeDataPackage& data) {
  const std::size_t id = data.recipe_id.value_or(0);
  if (id == 0 || id > inputs_.size()) {
    send_text(text(RtdeTextLevel::Error, "input data package for unknown recipe " + std::to_string(id)));
    return;
  }
  const auto& recipe = inputs_[id - 1];
  std::vector<RtdeValue> values;
  try {
    values = unpack_rtde_values(data.values, recipe.types);
  } catch (const RtdeMalformedPackage& error) {
    // The framing is intact, so the connection goes on without this package, and the client is
    // told why, as a controller reports protocol failures.
    send_text(text(RtdeTextLevel::Error, error.what()));
    return;
  }
  shared_.state.update([&](ControllerSnapshot& state) {
    for (std::size_t i = 0; i < values.size(); ++i) (*recipe.writers[i])(state, values[i]);
    apply_standard_inputs(state);
    ++state.input_packages;
  });
}

bool RtdeSession::streaming() const { return status_ == Status::Open && started_ && output_.has_value(); }

bool RtdeSession::stream_due(std::uint64_t cycle) const {
  // A package the socket cannot take now is skipped, not queued: the controller always sends
  // the newest data. Nor may it overtake a delayed reply.
  return streaming() && cycle >= next_stream_cycle_ && !shared_.stream_stalled.load() && pending() == 0 &&
         delayed_replies_.empty();
}

void RtdeSession::stream(std::uint64_t cycle, const ControllerSnapshot& state) {
  std::vector<RtdeValue> values;
  values.reserve(output_->readers.size());
  for (const auto* reader : output_->readers) values.push_back((*reader)(state));
  RtdeDataPackage package{std::nullopt, pack_rtde_values(values)};
  if (protocol_ == RtdeProtocol::V2) package.recipe_id = output_->id;
  enqueue(encode_controller_package(package, protocol_));
  next_stream_cycle_ = (cycle / output_->cycles_apart + 1) * output_->cycles_apart;
}

void RtdeSession::send_text(RtdeTextMessage message) {
  if (status_ != Status::Open) return;
  if (message.message.size() > kMaxTextLength) message.message.resize(kMaxTextLength);
  if (message.source.size() > kMaxTextLength) message.source.resize(kMaxTextLength);
  enqueue(encode_controller_package(message, protocol_));
}

void RtdeSession::reply(const RtdeControllerPackage& package, Clock::time_point now) {
  auto bytes = encode_controller_package(package, protocol_);
  const auto delay = std::chrono::milliseconds(shared_.response_delay_ms.load());
  if (delay.count() <= 0 && delayed_replies_.empty()) {
    enqueue(bytes);
    return;
  }
  auto due = now + delay;
  if (!delayed_replies_.empty()) due = std::max(due, delayed_replies_.back().first);
  delayed_replies_.emplace_back(due, std::move(bytes));
}

void RtdeSession::release_due_replies(Clock::time_point now) {
  while (!delayed_replies_.empty() && delayed_replies_.front().first <= now) {
    enqueue(delayed_replies_.front().second);
    delayed_replies_.pop_front();
  }
}

std::optional<RtdeSession::Clock::time_point> RtdeSession::next_reply_due() const {
  if (delayed_replies_.empty()) return std::nullopt;
  return delayed_replies_.front().first;
}

void RtdeSession::enqueue(const std::vector<std::uint8_t>& bytes) {
  if (status_ == Status::Closed) return;
  if (out_sent_ == out_.size()) {
    out_.clear();
    out_sent_ = 0;
  }
  out_.insert(out_.end(), bytes.begin(), bytes.end());
}

void RtdeSession::flush(Clock::time_point now) {
  while (status_ != Status::Closed && pending() > 0) {
    const auto n = ::send(fd_, out_.data() + out_sent_, pending(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      out_sent_ += static_cast<std::size_t>(n);
      blocked_since_.reset();
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!blocked_since_) blocked_since_ = now;
      if (now - *blocked_since_ > shared_.options.unread_client_timeout) status_ = Status::Closed;
      return;
    }
    status_ = Status::Closed;
  }
  if (status_ == Status::ClosingAfterFlush && pending() == 0) status_ = Status::Closed;
}

void RtdeSession::abort(const std::string& reason) {
  send_text(text(RtdeTextLevel::Exception, reason));
  status_ = Status::ClosingAfterFlush;
}

}  // namespace pushmog::sim::ur
