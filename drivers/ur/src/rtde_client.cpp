#include "pushmog/drivers/ur/rtde_client.hpp"

#include <stdexcept>
#include <utility>
#include <variant>

#include "pushmog/drivers/ur/rtde_errors.hpp"
#include "rtde_stream.hpp"

namespace pushmog::drivers::ur {
namespace {

constexpr std::uint32_t kFirstESeriesMajor = 5;

std::string milliseconds(std::chrono::milliseconds duration) { return std::to_string(duration.count()) + " ms"; }

template <class Reply>
Reply as(RtdeControllerPackage package) {
  // request() only hands back a reply whose type byte matched, and decoding maps each type
  // byte to one alternative, so this holds by construction.
  return std::get<Reply>(std::move(package));
}

// The fields of an accepted setup, or the refusal as a typed error.
std::vector<RtdeFieldSpec> accepted_fields(const std::vector<std::string>& names,
                                           const std::vector<RtdeSetupAnswer>& answers, const char* name) {
  if (answers.size() != names.size())
    throw RtdeProtocolError(std::string("RTDE: the ") + name + " reply names " + std::to_string(answers.size()) +
                            " types for " + std::to_string(names.size()) + " fields");
  std::vector<std::string> not_found;
  std::vector<std::string> in_use;
  std::vector<RtdeFieldSpec> fields;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (const auto* type = std::get_if<RtdeType>(&answers[i]))
      fields.push_back({names[i], *type});
    else if (std::get<RtdeFieldRefusal>(answers[i]) == RtdeFieldRefusal::NotFound)
      not_found.push_back(names[i]);
    else
      in_use.push_back(names[i]);
  }
  // A misspelt name is the caller's to fix before any ownership question.
  if (!not_found.empty()) throw RtdeFieldNotFound(std::move(not_found));
  if (!in_use.empty()) throw RtdeFieldInUse(std::move(in_use));
  return fields;
}

}  // namespace

RtdeClient::RtdeClient(const std::string& host, std::uint16_t port, RtdeClientOptions options)
    : options_(options),
      stream_(std::make_unique<detail::RtdeStream>(
          detail::RtdeStream::connect(host, port, options.connect_timeout))),
      reader_([this] { read_loop(); }) {
  try {
    negotiate_protocol();
    version_ = as<RtdeControllerVersion>(
        request(RtdeGetUrcontrolVersion{}, RtdePackageType::GetUrcontrolVersion, "GET_URCONTROL_VERSION"));
  } catch (...) {
    disconnect();
    throw;
  }
}

RtdeClient::~RtdeClient() { disconnect(); }

void RtdeClient::negotiate_protocol() {
  for (const auto protocol : {RtdeProtocol::V2, RtdeProtocol::V1}) {
    {
      std::lock_guard lock(mutex_);
      proposed_protocol_ = protocol;
    }
    const auto reply = as<RtdeProtocolVersionReply>(
        request(RtdeRequestProtocolVersion{static_cast<std::uint16_t>(protocol)},
                RtdePackageType::RequestProtocolVersion, "REQUEST_PROTOCOL_VERSION"));
    if (reply.accepted) return;
  }
  throw RtdeIncompatibleVersion("RTDE: the controller refused protocol versions 2 and 1");
}

RtdeProtocol RtdeClient::protocol() const {
  std::lock_guard lock(mutex_);
  return protocol_;
}

double RtdeClient::max_frequency() const { return version_.major >= kFirstESeriesMajor ? 500.0 : 125.0; }

std::shared_ptr<const RtdeRecipe> RtdeClient::setup_outputs(const std::vector<std::string>& names,
                                                            std::optional<double> frequency) {
  const double hz = frequency.value_or(max_frequency());
  if (!(hz > 0.0 && hz <= max_frequency()))
    throw std::invalid_argument("RTDE output frequency " + std::to_string(hz) + " Hz is outside (0, " +
                                std::to_string(max_frequency()) + "] for controller " +
                                std::to_string(version_.major) + ".x");
  if (started()) throw std::logic_error("RTDE: pause() before replacing the output recipe");
  const auto reply = as<RtdeSetupOutputsReply>(
      request(RtdeSetupOutputs{hz, names}, RtdePackageType::SetupOutputs, "CONTROL_PACKAGE_SETUP_OUTPUTS"));
  auto fields = accepted_fields(names, reply.answers, "CONTROL_PACKAGE_SETUP_OUTPUTS");
  if (reply.recipe_id && *reply.recipe_id == 0)
    throw RtdeRequestRefused("RTDE: the controller refused the output recipe (recipe id 0)");
  auto recipe = std::make_shared<const RtdeRecipe>(reply.recipe_id.value_or(0), std::move(fields));
  std::lock_guard lock(mutex_);
  output_recipe_ = recipe;
  return recipe;
}

RtdeRecipe RtdeClient::setup_inputs(const std::vector<std::string>& names) {
  const auto reply = as<RtdeSetupInputsReply>(
      request(RtdeSetupInputs{names}, RtdePackageType::SetupInputs, "CONTROL_PACKAGE_SETUP_INPUTS"));
  auto fields = accepted_fields(names, reply.answers, "CONTROL_PACKAGE_SETUP_INPUTS");
  if (reply.recipe_id == 0) throw RtdeRequestRefused("RTDE: the controller refused the input recipe (recipe id 0)");
  return RtdeRecipe(reply.recipe_id, std::move(fields));
}

void RtdeClient::start() {
  const auto reply = as<RtdeStartReply>(request(RtdeStart{}, RtdePackageType::Start, "CONTROL_PACKAGE_START"));
  if (!reply.accepted) throw RtdeRequestRefused("RTDE: the controller did not accept START");
  std::lock_guard lock(mutex_);
  started_ = true;
}

void RtdeClient::pause() {
  const auto reply = as<RtdePauseReply>(request(RtdePause{}, RtdePackageType::Pause, "CONTROL_PACKAGE_PAUSE"));
  if (!reply.accepted) throw RtdeRequestRefused("RTDE: the controller did not accept PAUSE");
  std::lock_guard lock(mutex_);
  started_ = false;
}

bool RtdeClient::started() const {
  std::lock_guard lock(mutex_);
  return started_;
}

std::optional<RtdeState> RtdeClient::latest() const {
  std::lock_guard lock(mutex_);
  throw_if_failed();
  return latest_;
}

RtdeState RtdeClient::wait_for_state(std::uint64_t after_sequence, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  const bool ready = changed_.wait_for(lock, timeout, [&] {
    return failure_ != nullptr || (latest_ && latest_->sequence() > after_sequence);
  });
  throw_if_failed();
  if (!ready) {
    std::string newest = "no state received yet";
    if (latest_) {
      const auto age = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - latest_->received_at());
      newest = "the newest, sequence " + std::to_string(latest_->sequence()) + ", is " + milliseconds(age) + " old";
    }
    throw RtdeTimeout("RTDE: no state after sequence " + std::to_string(after_sequence) + " within " +
                      milliseconds(timeout) + " (" + newest + ")");
  }
  return *latest_;
}

void RtdeClient::send_inputs(const RtdeRecipe& recipe, std::span<const RtdeValue> values) {
  send_package(RtdeDataPackage{recipe.id(), recipe.pack(values)});
}

void RtdeClient::send_text_message(const RtdeTextMessage& message) { send_package(message); }

std::optional<RtdeTextMessage> RtdeClient::wait_for_text_message(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return !inbox_.empty() || failure_ != nullptr; });
  // Messages that arrived before the end are still worth reading: they often say why.
  if (!inbox_.empty()) {
    auto message = std::move(inbox_.front());
    inbox_.pop_front();
    return message;
  }
  throw_if_failed();
  return std::nullopt;
}

std::size_t RtdeClient::dropped_text_messages() const {
  std::lock_guard lock(mutex_);
  return dropped_text_messages_;
}

bool RtdeClient::connected() const {
  std::lock_guard lock(mutex_);
  return failure_ == nullptr;
}

void RtdeClient::disconnect() noexcept {
  std::lock_guard guard(disconnect_mutex_);
  fail(std::make_exception_ptr(RtdeConnectionLost("RTDE: the client disconnected")));
  if (reader_.joinable()) reader_.join();
}

RtdeControllerPackage RtdeClient::request(const RtdeClientPackage& package, RtdePackageType reply,
                                          const char* name) {
  std::lock_guard serial(request_mutex_);
  {
    std::lock_guard lock(mutex_);
    throw_if_failed();
    awaited_reply_ = reply;
    reply_.reset();
  }
  send_package(package);
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, options_.reply_timeout, [&] { return reply_.has_value() || failure_ != nullptr; });
  if (reply_) {
    auto answer = std::move(*reply_);
    reply_.reset();
    return answer;
  }
  throw_if_failed();
  awaited_reply_.reset();
  lock.unlock();
  const std::string late = std::string("the controller did not answer ") + name + " within " +
                           milliseconds(options_.reply_timeout);
  fail(std::make_exception_ptr(RtdeConnectionLost("RTDE: closed the connection after " + late)));
  throw RtdeTimeout("RTDE: " + late);
}

void RtdeClient::send_package(const RtdeClientPackage& package) {
  RtdeProtocol protocol;
  {
    std::lock_guard lock(mutex_);
    throw_if_failed();
    protocol = protocol_;
  }
  const auto bytes = encode_client_package(package, protocol);
  std::lock_guard serial(send_mutex_);
  try {
    stream_->send(bytes, Clock::now() + options_.reply_timeout);
  } catch (const RtdeTimeout&) {
    fail(std::make_exception_ptr(RtdeConnectionLost("RTDE: closed the connection after a package could not be sent "
                                                    "within " + milliseconds(options_.reply_timeout))));
    throw;
  } catch (const RtdeError&) {
    fail(std::current_exception());
    throw;
  }
}

void RtdeClient::read_loop() noexcept {
  try {
    while (true) {
      if (const auto frame = stream_->receive(Clock::time_point::max())) handle(*frame);
    }
  } catch (...) {
    fail(std::current_exception());
  }
}

void RtdeClient::handle(const RtdeFrame& frame) {
  RtdeProtocol protocol;
  {
    std::lock_guard lock(mutex_);
    protocol = protocol_;
  }
  auto package = decode_controller_package(frame, protocol);
  if (auto* data = std::get_if<RtdeDataPackage>(&package)) {
    store_state(std::move(*data));
    return;
  }
  std::lock_guard lock(mutex_);
  if (auto* text = std::get_if<RtdeTextMessage>(&package)) {
    inbox_.push_back(std::move(*text));
    if (inbox_.size() > options_.text_message_capacity) {
      inbox_.pop_front();
      ++dropped_text_messages_;
    }
  } else {
    if (awaited_reply_ != frame.type)
      throw RtdeProtocolError("RTDE: the controller sent an unrequested reply of type '" +
                              std::string(1, static_cast<char>(frame.type)) + "'");
    // The switch happens here, in stream order, so that whatever follows the accepting reply
    // is read in the new protocol.
    if (const auto* version = std::get_if<RtdeProtocolVersionReply>(&package); version && version->accepted)
      protocol_ = proposed_protocol_;
    awaited_reply_.reset();
    reply_ = std::move(package);
  }
  changed_.notify_all();
}

void RtdeClient::store_state(RtdeDataPackage data) {
  std::shared_ptr<const RtdeRecipe> recipe;
  {
    std::lock_guard lock(mutex_);
    recipe = output_recipe_;
  }
  if (!recipe) throw RtdeProtocolError("RTDE: a data package arrived before any output recipe was set up");
  if (data.recipe_id && *data.recipe_id != recipe->id())
    throw RtdeProtocolError("RTDE: a data package for recipe " + std::to_string(*data.recipe_id) +
                            ", the output recipe is " + std::to_string(recipe->id()));
  auto values = unpack_rtde_values(data.values, recipe->types());
  const auto now = Clock::now();
  std::lock_guard lock(mutex_);
  latest_.emplace(++sequence_, now, std::move(recipe), std::move(values));
  changed_.notify_all();
}

void RtdeClient::fail(std::exception_ptr reason) noexcept {
  {
    std::lock_guard lock(mutex_);
    if (failure_ == nullptr) failure_ = std::move(reason);
  }
  changed_.notify_all();
  stream_->shutdown();
}

void RtdeClient::throw_if_failed() const {
  if (failure_ != nullptr) std::rethrow_exception(failure_);
}

}  // namespace pushmog::drivers::ur
