#include "pushmog/sim/program/control_program_emulator.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <utility>

namespace pushmog::sim::program {

namespace {

namespace status = drivers::ur::safety_status_bits;
using drivers::ur::robot_status_bits::kProgramRunning;
using ur::ControllerSnapshot;
using ur::RobotMode;
using ur::RuntimeState;
using ur::SafetyMode;

constexpr std::int32_t kHeartbeatModulus = 1'000'000;

std::int32_t as_int(ProgramState s) { return static_cast<std::int32_t>(s); }

}  // namespace

bool arguments_valid(std::int32_t command, double speed, double acceleration) {
  if (!(acceleration > 0.0)) return false;
  if (command == static_cast<std::int32_t>(Command::movej)) return speed > 0.0 && speed <= 3.14 && acceleration <= 40.0;
  if (command == static_cast<std::int32_t>(Command::movel)) return speed > 0.0 && speed <= 3.0 && acceleration <= 150.0;
  return true;
}

std::string safety_stop_reason(const ControllerSnapshot& s) {
  const std::uint32_t bits = s.safety_status_bits;
  if ((bits & (status::kEmergencyStopped | status::kSystemEmergencyStopped | status::kRobotEmergencyStopped)) != 0 ||
      s.safety_mode == SafetyMode::SystemEmergencyStop || s.safety_mode == SafetyMode::RobotEmergencyStop) {
    return "emergency stop";
  }
  if ((bits & status::kProtectiveStopped) != 0 || s.safety_mode == SafetyMode::ProtectiveStop) return "protective stop";
  if ((bits & status::kSafeguardStopped) != 0 || s.safety_mode == SafetyMode::SafeguardStop ||
      s.safety_mode == SafetyMode::AutomaticModeSafeguardStop) {
    return "safeguard stop";
  }
  if ((bits & status::kViolation) != 0 || s.safety_mode == SafetyMode::Violation) return "safety violation";
  if ((bits & status::kFault) != 0 || s.safety_mode == SafetyMode::Fault) return "safety fault";
  if ((bits & status::kStoppedDueToSafety) != 0) return "stopped due to safety";
  if ((bits & status::kRecoveryMode) != 0 || s.safety_mode == SafetyMode::Recovery) return "recovery mode";
  if (s.safety_mode != SafetyMode::Normal && s.safety_mode != SafetyMode::Reduced) {
    return "safety mode " + std::to_string(static_cast<std::int32_t>(s.safety_mode));
  }
  if (s.robot_mode != RobotMode::Running) {
    return "robot mode " + std::to_string(static_cast<std::int32_t>(s.robot_mode)) + " (not RUNNING)";
  }
  return {};
}

void publish_arm_state(const ArmState& arm, ControllerSnapshot& s) {
  s.target_q = arm.target_q;
  s.actual_q = arm.actual_q;
  s.target_qd = arm.target_qd;
  s.actual_qd = arm.actual_qd;
  s.target_qdd = arm.target_qdd;
  s.target_tcp_pose = arm.target_tcp_pose;
  s.actual_tcp_pose = arm.actual_tcp_pose;
  s.target_tcp_speed = arm.target_tcp_speed;
  s.actual_tcp_speed = arm.actual_tcp_speed;
}

ControlProgramEmulator::ControlProgramEmulator(std::shared_ptr<ur::ControllerState> state,
                                               std::shared_ptr<ArmBackend> arm, ControlProgramOptions options)
    : state_(std::move(state)), arm_(std::move(arm)), options_(std::move(options)) {
  if (!state_) throw std::invalid_argument("ControlProgramEmulator: no controller state");
  if (!arm_) throw std::invalid_argument("ControlProgramEmulator: no arm");
  if (!(options_.cycle_frequency > 0.0) || !std::isfinite(options_.cycle_frequency)) {
    throw std::invalid_argument("ControlProgramEmulator: the cycle frequency must be > 0");
  }
  if (!(options_.time_scale > 0.0) || !std::isfinite(options_.time_scale)) {
    throw std::invalid_argument("ControlProgramEmulator: the time scale must be > 0");
  }
  if (!(options_.watchdog_min_frequency > 0.0)) {
    throw std::invalid_argument("ControlProgramEmulator: the watchdog frequency must be > 0");
  }
  std::lock_guard lock(mutex_);
  apply(Writes{});
}

ControlProgramEmulator::~ControlProgramEmulator() { stop_thread(); }

void ControlProgramEmulator::log(const std::string& line) const {
  if (options_.log) {
    options_.log(line);
  } else {
    std::cerr << "pushmog-sim control program: " << line << '\n';
  }
}

// ---- the thread ----

void ControlProgramEmulator::start_thread() {
  std::lock_guard lock(thread_mutex_);
  if (thread_.joinable()) return;
  stop_requested_ = false;
  thread_ = std::thread([this] { thread_main(); });
}

void ControlProgramEmulator::stop_thread() noexcept {
  std::thread thread;
  {
    std::lock_guard lock(thread_mutex_);
    stop_requested_ = true;
    thread = std::move(thread_);
  }
  wake_.notify_all();
  if (thread.joinable()) thread.join();
}

bool ControlProgramEmulator::thread_running() const {
  std::lock_guard lock(thread_mutex_);
  return thread_.joinable();
}

void ControlProgramEmulator::thread_main() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / (options_.cycle_frequency * options_.time_scale)));
  constexpr int kMaxCatchUpCycles = 50;
  auto next = Clock::now() + period;
  std::unique_lock lock(thread_mutex_);
  while (!stop_requested_) {
    if (wake_.wait_until(lock, next, [this] { return stop_requested_; })) break;
    lock.unlock();
    try {
      std::lock_guard cycle_lock(mutex_);
      cycle_locked();
    } catch (const std::exception& e) {
      log(std::string("control cycle failed: ") + e.what());
    }
    lock.lock();
    next += period;
    const auto now = Clock::now();
    if (now - next > period * kMaxCatchUpCycles) next = now + period;  // fell far behind: no burst of cycles
  }
}

// ---- stepping ----

void ControlProgramEmulator::cycle() {
  if (thread_running()) throw std::logic_error("ControlProgramEmulator::cycle: the emulator runs its own thread");
  std::lock_guard lock(mutex_);
  cycle_locked();
}

void ControlProgramEmulator::run_for(double seconds) {
  if (!(seconds > 0.0)) return;
  const auto n = static_cast<std::uint64_t>(std::ceil(seconds * options_.cycle_frequency - 1e-9));
  for (std::uint64_t i = 0; i < n; ++i) cycle();
}

double ControlProgramEmulator::simulated_time() const {
  std::lock_guard lock(mutex_);
  return time_;
}

std::uint64_t ControlProgramEmulator::cycles() const {
  std::lock_guard lock(mutex_);
  return cycles_;
}

bool ControlProgramEmulator::program_running() const {
  std::lock_guard lock(mutex_);
  return program_.running;
}

std::string ControlProgramEmulator::last_stop_reason() const {
  std::lock_guard lock(mutex_);
  return last_stop_reason_;
}

void ControlProgramEmulator::cycle_locked() {
  const double dt = 1.0 / options_.cycle_frequency;
  time_ += dt;
  ++cycles_;
  arm_->step(dt);
  const std::optional<std::string> fault = arm_->take_fault();
  const ControllerSnapshot snapshot = state_->snapshot();
  Writes writes;

  const std::string safety = safety_stop_reason(snapshot);
  if (!safety.empty()) {
    arm_->halt();
    if (program_.running) end_program(safety + ": the arm halted", false, writes);
    if (program_.start_pending) {
      program_.start_pending = false;
      writes.runtime_state = RuntimeState::Stopped;
      log("the control program did not start: " + safety);
    }
  } else if (program_.running) {
    if (snapshot.runtime_state != RuntimeState::Playing) {
      writes.keep_runtime_state = true;
      end_program("runtime_state set to " + std::string(drivers::ur::runtime_state_name(snapshot.runtime_state)) + " (a Dashboard stop)", true,
                  writes);
    } else if (fault) {
      end_program("runtime error: " + *fault, false, writes);
    } else {
      const std::uint64_t arrivals = snapshot.input_int_register_writes[registers::kInKeepalive];
      if (arrivals != program_.keepalive_writes) {
        program_.keepalive_writes = arrivals;
        program_.keepalive_at = time_;
      } else if ((time_ - program_.keepalive_at) / options_.time_scale > 1.0 / options_.watchdog_min_frequency + 1e-9) {
        char text[160];
        std::snprintf(text, sizeof text,
                      "watchdog: no input package carried input_int_register_26 for %.3f s (minimum %.4g Hz)",
                      (time_ - program_.keepalive_at) / options_.time_scale, options_.watchdog_min_frequency);
        end_program(text, true, writes);
      }
      if (program_.running) run_loop_iteration(snapshot, writes);
    }
  } else if (program_.start_pending && arm_->state().phase == MotionPhase::rest) {
    program_ = Program{};
    program_.running = true;
    program_.keepalive_at = time_;
    writes.initialise = true;
    log("the control program started (the replaced program's motion has ended)");
  }
  apply(writes);
}

// One pass of the script's `while True:` body, up to its sync().
void ControlProgramEmulator::run_loop_iteration(const ControllerSnapshot& snapshot, Writes& writes) {
  auto write = [&](std::size_t reg, std::int32_t value) { writes.registers.emplace_back(reg, value); };

  if (program_.blocked != Blocked::none) {
    // Still inside stopl/stopj: the loop goes on once the arm is at rest.
    if (arm_->state().phase != MotionPhase::rest) return;
    const Blocked blocked = std::exchange(program_.blocked, Blocked::none);
    if (blocked == Blocked::stop_then_done) {
      write(registers::kOutFinished, program_.blocked_counter);
      write(registers::kOutState, as_int(ProgramState::done));
    } else {
      start_move(program_.blocked_command, program_.blocked_speed, program_.blocked_acceleration, snapshot, writes);
    }
    return;
  }

  program_.heartbeat = (program_.heartbeat + 1) % kHeartbeatModulus;
  write(registers::kOutHeartbeat, program_.heartbeat);

  const auto& in = snapshot.input_registers;
  const std::int32_t counter = in.int_registers[registers::kInCounter];
  if (counter != program_.last_counter) {
    program_.last_counter = counter;
    const std::int32_t command = in.int_registers[registers::kInCommand];
    const double speed = in.double_registers[registers::kInSpeed];
    const double acceleration = in.double_registers[registers::kInAcceleration];
    write(registers::kOutTaken, counter);
    const bool is_move =
        command == static_cast<std::int32_t>(Command::movej) || command == static_cast<std::int32_t>(Command::movel);
    const bool is_stop =
        command == static_cast<std::int32_t>(Command::stopl) || command == static_cast<std::int32_t>(Command::stopj);
    if (!arguments_valid(command, speed, acceleration) || (!is_move && !is_stop)) {
      char text[160];
      std::snprintf(text, sizeof text, "command %d (counter %d) refused: speed %.6g, acceleration %.6g", command, counter,
                    speed, acceleration);
      log(text);
      write(registers::kOutFinished, counter);
      write(registers::kOutState, as_int(ProgramState::refused));
    } else if (is_move) {
      // A new move replaces a running one: kill mover, stopl(acceleration), then the new move.
      if (program_.moving) arm_->stop_l(acceleration);
      if (arm_->state().phase != MotionPhase::rest) {
        program_.blocked = Blocked::stop_then_move;
        program_.blocked_command = command;
        program_.blocked_speed = speed;
        program_.blocked_acceleration = acceleration;
        return;
      }
      start_move(command, speed, acceleration, snapshot, writes);
    } else {
      program_.moving = false;
      if (command == static_cast<std::int32_t>(Command::stopl)) {
        arm_->stop_l(acceleration);
      } else {
        arm_->stop_j(acceleration);
      }
      if (arm_->state().phase != MotionPhase::rest) {
        program_.blocked = Blocked::stop_then_done;
        program_.blocked_counter = counter;
        return;
      }
      write(registers::kOutFinished, counter);
      write(registers::kOutState, as_int(ProgramState::done));
    }
  }

  if (program_.running && program_.moving && arm_->state().phase == MotionPhase::rest) {
    program_.moving = false;
    write(registers::kOutFinished, program_.last_counter);
    write(registers::kOutState, as_int(ProgramState::done));
  }
}

void ControlProgramEmulator::start_move(std::int32_t command, double speed, double acceleration,
                                        const ControllerSnapshot& snapshot, Writes& writes) {
  Vector6d target{};
  for (std::size_t i = 0; i < 6; ++i) target[i] = snapshot.input_registers.double_registers[registers::kInTarget + i];
  try {
    if (command == static_cast<std::int32_t>(Command::movej)) {
      arm_->move_j(target, speed, acceleration);
    } else {
      arm_->move_l(target, speed, acceleration);
    }
  } catch (const std::exception& e) {
    // URControl halts a program whose move has no solution (a runtime exception).
    program_.moving = false;
    end_program(std::string("runtime error: ") + e.what(), false, writes);
    return;
  }
  program_.moving = true;
  writes.registers.emplace_back(registers::kOutState, as_int(ProgramState::moving));
}

void ControlProgramEmulator::decelerate_motion() {
  const ArmState s = arm_->state();
  if (s.phase != MotionPhase::moving) return;  // at rest, or already stopping
  if (s.kind == MotionKind::linear) {
    arm_->stop_l(options_.program_stop_linear_deceleration);
  } else {
    arm_->stop_j(options_.program_stop_joint_deceleration);
  }
}

void ControlProgramEmulator::end_program(const std::string& reason, bool decelerate, Writes& writes) {
  program_.running = false;
  program_.start_pending = false;
  program_.moving = false;
  program_.blocked = Blocked::none;
  if (decelerate) decelerate_motion();
  last_stop_reason_ = reason;
  log("the control program stopped: " + reason);
  writes.program_stopped = true;
  if (!writes.keep_runtime_state) writes.runtime_state = RuntimeState::Stopped;
}

void ControlProgramEmulator::apply(const Writes& writes) {
  const ArmState arm = arm_->state();
  state_->update([&](ControllerSnapshot& s) {
    publish_arm_state(arm, s);
    for (const auto& [reg, value] : writes.registers) s.output_registers.int_registers[reg] = value;
    if (writes.program_stopped) s.robot_status_bits &= ~kProgramRunning;
    if (writes.runtime_state) s.runtime_state = *writes.runtime_state;
    if (writes.initialise) {
      // The script's start: last_counter = read_input_integer_register(25); taken = finished =
      // it; state 1. The watchdog counts from here.
      const std::int32_t counter = s.input_registers.int_registers[registers::kInCounter];
      program_.last_counter = counter;
      program_.keepalive_writes = s.input_int_register_writes[registers::kInKeepalive];
      s.output_registers.int_registers[registers::kOutTaken] = counter;
      s.output_registers.int_registers[registers::kOutFinished] = counter;
      s.output_registers.int_registers[registers::kOutState] = as_int(ProgramState::ready);
      s.runtime_state = RuntimeState::Playing;
      s.robot_status_bits |= kProgramRunning;
    }
  });
}

// ---- programs sent ----

bool ControlProgramEmulator::start_program() {
  std::lock_guard lock(mutex_);
  const ControllerSnapshot snapshot = state_->snapshot();
  const std::string safety = safety_stop_reason(snapshot);
  if (!safety.empty()) {
    log("the control program cannot start: " + safety);
    return false;
  }
  Writes writes;
  if (program_.running) end_program("replaced by a newly sent program", true, writes);
  if (arm_->state().phase == MotionPhase::rest) {
    program_ = Program{};
    program_.running = true;
    program_.keepalive_at = time_;
    writes.initialise = true;
    log("the control program started");
  } else {
    program_ = Program{};
    program_.start_pending = true;
    writes.runtime_state = RuntimeState::Stopping;
    log("the control program starts once the arm is at rest");
  }
  apply(writes);
  return true;
}

void ControlProgramEmulator::run_unknown_program(std::string_view name) {
  std::lock_guard lock(mutex_);
  std::string quoted(1, '\'');
  quoted.append(name);
  quoted.push_back('\'');
  const std::string safety = safety_stop_reason(state_->snapshot());
  if (!safety.empty()) {
    log("program " + quoted + " cannot start: " + safety);
    return;
  }
  Writes writes;
  if (program_.running) end_program("replaced by program " + quoted, true, writes);
  if (program_.start_pending) program_.start_pending = false;
  apply(writes);
  log("program " + quoted +
      " is not the pushmog control program (def pushmog_control():) and cannot be emulated: it plays and stops at once");
  state_->update([](ControllerSnapshot& s) {
    s.runtime_state = RuntimeState::Playing;
    s.robot_status_bits |= kProgramRunning;
  });
  state_->update([](ControllerSnapshot& s) {
    s.runtime_state = RuntimeState::Stopped;
    s.robot_status_bits &= ~kProgramRunning;
  });
  last_stop_reason_ = "program " + quoted + " cannot be emulated";
}

void ControlProgramEmulator::stop_program(std::string_view reason) {
  std::lock_guard lock(mutex_);
  Writes writes;
  if (program_.running) {
    end_program(std::string(reason), true, writes);
  } else if (program_.start_pending) {
    program_.start_pending = false;
    writes.runtime_state = RuntimeState::Stopped;
    last_stop_reason_ = std::string(reason);
  }
  apply(writes);
}

}  // namespace pushmog::sim::program
