#include "pushmog/sim/cell/controller_modes.hpp"

#include <utility>

namespace pushmog::sim::cell {

ControllerModes::ControllerModes(std::chrono::milliseconds protective_stop_hold, ModesSnapshot initial)
    : hold_(protective_stop_hold), state_(std::move(initial)) {
  if (state_.safety_mode == SafetyMode::ProtectiveStop) protective_stop_at_ = std::chrono::steady_clock::now();
}

ModesSnapshot ControllerModes::snapshot() const {
  std::lock_guard lock(mutex_);
  return state_;
}

RobotMode ControllerModes::robot_mode() const {
  std::lock_guard lock(mutex_);
  return state_.robot_mode;
}

SafetyMode ControllerModes::safety_mode() const {
  std::lock_guard lock(mutex_);
  return state_.safety_mode;
}

RuntimeState ControllerModes::runtime_state() const {
  std::lock_guard lock(mutex_);
  return state_.runtime_state;
}

std::string ControllerModes::program() const {
  std::lock_guard lock(mutex_);
  return state_.program;
}

bool ControllerModes::remote_control() const {
  std::lock_guard lock(mutex_);
  return state_.remote_control;
}

void ControllerModes::set_robot_mode(RobotMode mode) {
  std::lock_guard lock(mutex_);
  state_.robot_mode = mode;
}

void ControllerModes::set_safety_mode(SafetyMode mode) {
  std::lock_guard lock(mutex_);
  enter_safety_mode(mode);
}

void ControllerModes::set_runtime_state(RuntimeState state) {
  std::lock_guard lock(mutex_);
  state_.runtime_state = state;
}

void ControllerModes::set_program(std::string program) {
  std::lock_guard lock(mutex_);
  state_.program = std::move(program);
}

void ControllerModes::set_remote_control(bool remote) {
  std::lock_guard lock(mutex_);
  state_.remote_control = remote;
}

bool ControllerModes::power_on() {
  std::lock_guard lock(mutex_);
  if (emergency(state_.safety_mode)) return false;
  if (state_.robot_mode == RobotMode::PowerOff) state_.robot_mode = RobotMode::Idle;
  return true;
}

void ControllerModes::power_off() {
  std::lock_guard lock(mutex_);
  state_.robot_mode = RobotMode::PowerOff;
  state_.runtime_state = RuntimeState::Stopped;
}

bool ControllerModes::brake_release() {
  std::lock_guard lock(mutex_);
  if (state_.robot_mode != RobotMode::Idle && state_.robot_mode != RobotMode::Running) return false;
  if (emergency(state_.safety_mode)) return false;
  state_.robot_mode = RobotMode::Running;
  return true;
}

bool ControllerModes::play() {
  std::lock_guard lock(mutex_);
  const bool safe = state_.safety_mode == SafetyMode::Normal || state_.safety_mode == SafetyMode::Reduced;
  if (state_.robot_mode != RobotMode::Running || !safe || state_.program.empty()) return false;
  state_.runtime_state = RuntimeState::Playing;
  return true;
}

bool ControllerModes::pause() {
  std::lock_guard lock(mutex_);
  if (state_.runtime_state != RuntimeState::Playing) return false;
  state_.runtime_state = RuntimeState::Paused;
  return true;
}

void ControllerModes::stop() {
  std::lock_guard lock(mutex_);
  state_.runtime_state = RuntimeState::Stopped;
}

bool ControllerModes::load(std::string program) {
  std::lock_guard lock(mutex_);
  if (state_.runtime_state == RuntimeState::Playing) return false;
  state_.program = std::move(program);
  state_.runtime_state = RuntimeState::Stopped;
  return true;
}

bool ControllerModes::restart_safety() {
  std::lock_guard lock(mutex_);
  if (emergency(state_.safety_mode)) return false;
  enter_safety_mode(SafetyMode::Normal);
  state_.robot_mode = RobotMode::PowerOff;
  state_.runtime_state = RuntimeState::Stopped;
  return true;
}

UnlockResult ControllerModes::unlock_protective_stop() {
  std::lock_guard lock(mutex_);
  if (state_.safety_mode != SafetyMode::ProtectiveStop) return UnlockResult::not_protective_stop;
  if (std::chrono::steady_clock::now() - protective_stop_at_ < hold_) return UnlockResult::too_soon;
  enter_safety_mode(SafetyMode::Normal);
  return UnlockResult::unlocked;
}

void ControllerModes::protective_stop() {
  std::lock_guard lock(mutex_);
  // An emergency stop outranks a protective one: the arm is already without power.
  if (emergency(state_.safety_mode)) return;
  enter_safety_mode(SafetyMode::ProtectiveStop);
  if (state_.runtime_state == RuntimeState::Playing) state_.runtime_state = RuntimeState::Paused;
}

void ControllerModes::emergency_stop(bool system) {
  std::lock_guard lock(mutex_);
  enter_safety_mode(system ? SafetyMode::SystemEmergencyStop : SafetyMode::RobotEmergencyStop);
  state_.robot_mode = RobotMode::PowerOff;
  state_.runtime_state = RuntimeState::Stopped;
}

void ControllerModes::release_emergency_stop() {
  std::lock_guard lock(mutex_);
  if (emergency(state_.safety_mode)) enter_safety_mode(SafetyMode::Normal);
}

bool ControllerModes::emergency(SafetyMode mode) {
  return mode == SafetyMode::RobotEmergencyStop || mode == SafetyMode::SystemEmergencyStop;
}

void ControllerModes::enter_safety_mode(SafetyMode mode) {
  if (mode == SafetyMode::ProtectiveStop && state_.safety_mode != SafetyMode::ProtectiveStop) {
    protective_stop_at_ = std::chrono::steady_clock::now();
  }
  state_.safety_mode = mode;
}

}  // namespace pushmog::sim::cell
