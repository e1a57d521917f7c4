#include "pushmog/drivers/ur/dashboard_client.hpp"

#include <charconv>
#include <thread>
#include <utility>

#include "dashboard_socket.hpp"

namespace pushmog::drivers::ur {

namespace {

using Reason = DashboardError::Reason;

constexpr std::string_view kGreeting = "Connected: Universal Robots Dashboard Server";

Reason reason_of(const detail::SocketFailure& failure) {
  return failure.kind() == detail::SocketFailure::Kind::timeout ? Reason::timeout : Reason::connection;
}

std::string describe(const std::string& command, const std::string& reply, const std::string& message) {
  std::string text = "dashboard '" + command + "': " + message;
  if (!reply.empty()) text += " (reply \"" + reply + "\")";
  return text;
}

DashboardError unexpected(std::string_view command, const std::string& reply, const std::string& expected) {
  return DashboardError(Reason::unexpected_reply, std::string(command), reply, "expected " + expected);
}

void check_single_line(std::string_view text) {
  if (text.find_first_of("\r\n") != std::string_view::npos) {
    throw std::invalid_argument("dashboard command '" + std::string(text) + "' holds a line end");
  }
}

}  // namespace

DashboardError::DashboardError(Reason reason, std::string command, std::string reply, const std::string& message)
    : std::runtime_error(describe(command, reply, message)),
      reason_(reason),
      command_(std::move(command)),
      reply_(std::move(reply)) {}

DashboardClient::DashboardClient(DashboardConfig config)
    : config_(std::move(config)), socket_(std::make_unique<detail::LineSocket>()) {}

DashboardClient::~DashboardClient() = default;

void DashboardClient::connect() {
  std::lock_guard lock(mutex_);
  socket_->close();
  const int attempts = config_.connect_attempts < 1 ? 1 : config_.connect_attempts;
  for (int attempt = 1;; ++attempt) {
    try {
      detail::LineSocket socket = detail::LineSocket::connect(config_.host, config_.port, config_.connect_timeout);
      std::string greeting = socket.read_line(config_.reply_timeout);
      if (greeting.rfind(kGreeting, 0) != 0) {
        throw DashboardError(Reason::unexpected_reply, "connect", std::move(greeting),
                             "not the Dashboard server's greeting");
      }
      *socket_ = std::move(socket);
      return;
    } catch (const detail::SocketFailure& failure) {
      if (attempt >= attempts) {
        throw DashboardError(reason_of(failure), "connect", "",
                             std::string(failure.what()) + " (attempt " + std::to_string(attempt) + " of " +
                                 std::to_string(attempts) + ")");
      }
    }
    std::this_thread::sleep_for(config_.retry_delay);
  }
}

void DashboardClient::disconnect() {
  std::lock_guard lock(mutex_);
  socket_->close();
}

bool DashboardClient::is_connected() const {
  std::lock_guard lock(mutex_);
  return socket_->is_open();
}

std::string DashboardClient::exchange(std::string_view command) {
  try {
    socket_->write_line(command, config_.reply_timeout);
    return socket_->read_line(config_.reply_timeout);
  } catch (const detail::SocketFailure& failure) {
    socket_->close();
    throw DashboardError(reason_of(failure), std::string(command), "", failure.what());
  }
}

std::string DashboardClient::request(std::string_view command) {
  check_single_line(command);
  std::lock_guard lock(mutex_);
  return exchange(command);
}

void DashboardClient::expect(std::string_view command, std::string_view success) {
  const std::string reply = request(command);
  if (reply != success) throw unexpected(command, reply, "\"" + std::string(success) + "\"");
}

std::string DashboardClient::after_prefix(std::string_view command, std::string_view prefix) {
  const std::string reply = request(command);
  if (reply.rfind(prefix, 0) != 0) throw unexpected(command, reply, "\"" + std::string(prefix) + "...\"");
  return reply.substr(prefix.size());
}

void DashboardClient::power_on() {
  expect("power on", "Powering on");
}
void DashboardClient::power_off() {
  expect("power off", "Powering off");
}
void DashboardClient::brake_release() {
  expect("brake release", "Brake releasing");
}
void DashboardClient::play() {
  expect("play", "Starting program");
}
void DashboardClient::stop() {
  expect("stop", "Stopped");
}
void DashboardClient::pause() {
  expect("pause", "Pausing program");
}
void DashboardClient::unlock_protective_stop() {
  expect("unlock protective stop", "Protective stop releasing");
}
void DashboardClient::close_safety_popup() {
  expect("close safety popup", "closing safety popup");
}
void DashboardClient::close_popup() {
  expect("close popup", "closing popup");
}
void DashboardClient::restart_safety() {
  expect("restart safety", "Restarting safety");
}

void DashboardClient::load_program(std::string_view program) {
  check_single_line(program);
  const std::string command = "load " + std::string(program);
  const std::string reply = request(command);
  // The controller may name the program by its full path.
  if (reply.rfind("Loading program: ", 0) != 0 || reply.find(program) == std::string::npos) {
    throw unexpected(command, reply, "\"Loading program: ...\" naming the program");
  }
}

void DashboardClient::quit() {
  expect("quit", "Disconnected");
  disconnect();
}

RobotMode DashboardClient::robot_mode() {
  const std::string name = after_prefix("robotmode", "Robotmode: ");
  const std::optional<RobotMode> mode = parse_robot_mode(name);
  if (!mode) throw unexpected("robotmode", "Robotmode: " + name, "a robot mode name");
  return *mode;
}

SafetyMode DashboardClient::safety_mode() {
  const std::string name = after_prefix("safetymode", "Safetymode: ");
  const std::optional<SafetyMode> mode = parse_safety_mode(name);
  if (!mode) throw unexpected("safetymode", "Safetymode: " + name, "a safety mode name");
  return *mode;
}

SafetyMode DashboardClient::safety_status() {
  const std::string name = after_prefix("safetystatus", "Safetystatus: ");
  const std::optional<SafetyMode> mode = parse_safety_mode(name);
  if (!mode) throw unexpected("safetystatus", "Safetystatus: " + name, "a safety status name");
  return *mode;
}

ProgramStatus DashboardClient::program_state() {
  const std::string reply = request("programState");
  const std::size_t space = reply.find(' ');
  const std::optional<ProgramState> state = parse_program_state(std::string_view(reply).substr(0, space));
  if (!state || space == std::string::npos)
    throw unexpected("programState", reply, "\"STOPPED|PLAYING|PAUSED <program>\"");
  return {*state, reply.substr(space + 1)};
}

bool DashboardClient::running() {
  const std::string value = after_prefix("running", "Program running: ");
  if (value != "true" && value != "false") throw unexpected("running", "Program running: " + value, "true or false");
  return value == "true";
}

std::optional<std::string> DashboardClient::loaded_program() {
  const std::string reply = request("get loaded program");
  if (reply == "No program loaded") return std::nullopt;
  if (reply.rfind("Loaded program: ", 0) != 0) {
    throw unexpected("get loaded program", reply, "\"Loaded program: <path>\" or \"No program loaded\"");
  }
  return reply.substr(16);
}

bool DashboardClient::is_in_remote_control() {
  const std::string reply = request("is in remote control");
  if (reply != "true" && reply != "false") throw unexpected("is in remote control", reply, "true or false");
  return reply == "true";
}

PolyScopeVersion DashboardClient::polyscope_version() {
  const std::string text = after_prefix("PolyscopeVersion", "URSoftware ");
  PolyScopeVersion version;
  const char* at = text.data();
  const char* end = text.data() + text.size();
  int* parts[] = {&version.major, &version.minor, &version.bugfix, &version.build};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto [next, ec] = std::from_chars(at, end, *parts[i]);
    const bool separated = i == 3 || (next != end && *next == '.');
    if (ec != std::errc() || !separated) {
      throw unexpected("PolyscopeVersion", "URSoftware " + text, "\"URSoftware <major>.<minor>.<bugfix>.<build> ...\"");
    }
    at = next + (i == 3 ? 0 : 1);
  }
  return version;
}

void DashboardClient::wait_for_robot_mode(RobotMode wanted, std::chrono::milliseconds timeout,
                                          std::chrono::milliseconds poll) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const RobotMode mode = robot_mode();
    if (mode == wanted) return;
    if (std::chrono::steady_clock::now() + poll > deadline) {
      throw DashboardError(Reason::timeout, "robotmode", "Robotmode: " + std::string(dashboard_name(mode)),
                           "robot mode not " + std::string(dashboard_name(wanted)) + " within " +
                               std::to_string(timeout.count()) + " ms");
    }
    std::this_thread::sleep_for(poll);
  }
}

}  // namespace pushmog::drivers::ur
