#include "pushmog/drivers/robotiq/gripper.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <thread>
#include <utility>

#include "modbus_link.hpp"

namespace pushmog::drivers::robotiq {

namespace {

using Clock = std::chrono::steady_clock;

std::string wait_message(const std::string& awaited, std::chrono::milliseconds timeout, const GripperStatus& s) {
  return "Robotiq gripper: " + awaited + " did not complete within " + std::to_string(timeout.count()) +
         " ms (gSTA " + std::to_string(static_cast<int>(s.state.activation)) + ", gOBJ " +
         std::to_string(static_cast<int>(s.state.object)) + ", gPR " + std::to_string(s.position_echo) + ", gPO " +
         std::to_string(s.position) + ")";
}

const GripperOptions& checked(const GripperOptions& options) {
  if (options.response_timeout <= std::chrono::milliseconds::zero()) {
    throw std::invalid_argument("GripperOptions::response_timeout must be positive");
  }
  if (options.request_interval < std::chrono::milliseconds::zero()) {
    throw std::invalid_argument("GripperOptions::request_interval must not be negative");
  }
  if (options.poll_interval <= std::chrono::milliseconds::zero()) {
    throw std::invalid_argument("GripperOptions::poll_interval must be positive");
  }
  return options;
}

MotionResult motion_result(ObjectStatus object) {
  switch (object) {
    case ObjectStatus::contact_while_closing: return MotionResult::object_while_closing;
    case ObjectStatus::contact_while_opening: return MotionResult::object_while_opening;
    default: return MotionResult::reached;
  }
}

}  // namespace

WaitTimeout::WaitTimeout(std::string awaited, std::chrono::milliseconds timeout, const GripperStatus& last_status)
    : GripperError(wait_message(awaited, timeout, last_status)),
      awaited_(std::move(awaited)),
      last_status_(last_status) {}

RobotiqGripper::RobotiqGripper(GripperLink link, GripperOptions options)
    : options_(checked(options)),
      link_(std::make_unique<ModbusLink>(link, options_.slave_id, options_.response_timeout,
                                         options_.request_interval)) {}

RobotiqGripper::~RobotiqGripper() = default;
RobotiqGripper::RobotiqGripper(RobotiqGripper&&) noexcept = default;
RobotiqGripper& RobotiqGripper::operator=(RobotiqGripper&&) noexcept = default;

void RobotiqGripper::write_command(const GripperCommand& command) {
  const RegisterWords words = encode_command(command);
  link_->write_registers(kCommandAddress, words);
}

GripperState RobotiqGripper::read_state() {
  std::array<std::uint16_t, 1> word{};
  link_->read_registers(options_.status_function, kStatusAddress, word);
  return decode_state(word[0]);
}

GripperStatus RobotiqGripper::status() {
  RegisterWords words{};
  link_->read_registers(options_.status_function, kStatusAddress, words);
  return decode_status(words);
}

bool RobotiqGripper::object_detected() {
  const GripperState state = status().state;
  return state.going && (state.object == ObjectStatus::contact_while_closing ||
                         state.object == ObjectStatus::contact_while_opening);
}

double RobotiqGripper::opening() { return options_.calibration.opening_at(status().position); }

void RobotiqGripper::fail_wait(const char* awaited, std::chrono::milliseconds timeout) {
  // A fault explains the timeout better than the timeout itself.
  const GripperStatus last = status();
  if (last.fault != FaultCode::none) throw GripperFault(last.fault, last.controller_fault);
  throw WaitTimeout(awaited, timeout, last);
}

GripperState RobotiqGripper::wait_for_state(bool (*done)(const GripperState&), Clock::time_point deadline,
                                            const char* awaited, std::chrono::milliseconds timeout) {
  for (;;) {
    const GripperState state = read_state();
    if (done(state)) return state;
    const auto now = Clock::now();
    if (now >= deadline) fail_wait(awaited, timeout);
    std::this_thread::sleep_for(std::min<Clock::duration>(options_.poll_interval, deadline - now));
  }
}

void RobotiqGripper::activate(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  last_move_.reset();
  // The manual's sequence: clear rACT, see the reset, then the rising edge on rACT. Only the
  // status word is polled, as in the manual's example; the full status is read at the end.
  write_command(GripperCommand{});
  wait_for_state([](const GripperState& s) { return !s.activated && s.activation == ActivationStatus::reset; },
                 deadline, "reset", timeout);
  GripperCommand activation;
  activation.activate = true;
  write_command(activation);
  wait_for_state([](const GripperState& s) { return s.activated && s.activation == ActivationStatus::active; },
                 deadline, "activation", timeout);
  const GripperStatus final_status = status();
  if (final_status.fault != FaultCode::none) throw GripperFault(final_status.fault, final_status.controller_fault);
}

void RobotiqGripper::move_to_position(std::uint8_t position, std::uint8_t speed, std::uint8_t force) {
  GripperCommand command;
  command.activate = true;  // rACT must stay set or the gripper resets
  command.go_to = true;
  command.position = position;
  command.speed = speed;
  command.force = force;
  write_command(command);
  last_move_ = command;
}

void RobotiqGripper::move_to_opening(double opening_m, std::uint8_t speed, std::uint8_t force) {
  move_to_position(options_.calibration.position_for(opening_m), speed, force);
}

MotionOutcome RobotiqGripper::wait_for_motion(std::chrono::milliseconds timeout) {
  if (!last_move_) throw std::logic_error("RobotiqGripper::wait_for_motion: no move requested since activation");
  const std::uint8_t requested = last_move_->position;
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const GripperStatus s = status();
    if (s.fault != FaultCode::none && s.fault != FaultCode::action_delayed) {
      throw GripperFault(s.fault, s.controller_fault);
    }
    // Until gPR echoes the request the status may describe the previous command.
    if (s.fault == FaultCode::none && s.state.going && s.position_echo == requested &&
        s.state.object != ObjectStatus::moving) {
      return MotionOutcome{motion_result(s.state.object), s, options_.calibration.opening_at(s.position)};
    }
    const auto now = Clock::now();
    if (now >= deadline) {
      if (s.fault != FaultCode::none) throw GripperFault(s.fault, s.controller_fault);
      throw WaitTimeout("motion to position " + std::to_string(requested), timeout, s);
    }
    std::this_thread::sleep_for(std::min<Clock::duration>(options_.poll_interval, deadline - now));
  }
}

MotionOutcome RobotiqGripper::open(std::uint8_t speed, std::uint8_t force, std::chrono::milliseconds timeout) {
  move_to_position(0, speed, force);
  return wait_for_motion(timeout);
}

MotionOutcome RobotiqGripper::close(std::uint8_t speed, std::uint8_t force, std::chrono::milliseconds timeout) {
  move_to_position(255, speed, force);
  return wait_for_motion(timeout);
}

void RobotiqGripper::automatic_release(ReleaseDirection direction, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  last_move_.reset();
  GripperCommand command;
  command.activate = true;
  command.automatic_release = true;
  command.release_direction = direction;
  write_command(command);
  for (;;) {
    const GripperStatus s = status();
    if (s.fault == FaultCode::automatic_release_completed) return;
    if (s.fault != FaultCode::none && s.fault != FaultCode::automatic_release_in_progress) {
      throw GripperFault(s.fault, s.controller_fault);
    }
    const auto now = Clock::now();
    if (now >= deadline) throw WaitTimeout("automatic release", timeout, s);
    std::this_thread::sleep_for(std::min<Clock::duration>(options_.poll_interval, deadline - now));
  }
}

}  // namespace pushmog::drivers::robotiq
