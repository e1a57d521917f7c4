// The simulated controller running drivers/ur/scripts/pushmog_control.script: the register
// state machine of docs/ur-control-program.md, cycle by cycle, against the shared
// ControllerState, with the arm behind an ArmBackend.
//
// Every control cycle (500 Hz by default, in its own thread or stepped by the caller):
//   1. the arm is stepped and its state published (target_q, actual_q, target_qd, actual_qd,
//      target_qdd, target/actual_TCP_pose, target/actual_TCP_speed), program running or not;
//   2. a safety stop (safety_mode not NORMAL/REDUCED, or a stop bit in safety_status_bits: 2
//      protective, 7 emergency, ...) or a robot_mode other than RUNNING halts the arm at once and
//      stops the program (runtime_state STOPPED);
//   3. while the program runs: runtime_state set to anything but PLAYING by someone else (the
//      Dashboard's `stop`) stops it and the motion decelerates; the watchdog stops it the same
//      way when no input package carrying input_int_register_26 arrived for 1 / 10 Hz
//      (ControllerSnapshot::input_int_register_writes[26] did not advance); otherwise one
//      iteration of the script's main loop runs: the heartbeat, a new counter value taken and
//      acted on once (validated exactly as the script does), a finished move reported.
// After a stop the output registers keep their last values; the program must be sent again.
//
// As in the script, the main loop blocks inside stopl/stopj: while a STOPL/STOPJ or the stop
// before a replacing move decelerates, no heartbeat is written and no counter is read; a
// replacing move reads its target registers once the arm is at rest.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "pushmog/sim/program/arm_backend.hpp"
#include "pushmog/sim/ur/controller_state.hpp"

namespace pushmog::sim::program {

// The registers of docs/ur-control-program.md.
namespace registers {
inline constexpr std::size_t kInCommand = 24;
inline constexpr std::size_t kInCounter = 25;
inline constexpr std::size_t kInKeepalive = 26;
inline constexpr std::size_t kInTarget = 24;  // doubles 24..29
inline constexpr std::size_t kInSpeed = 30;
inline constexpr std::size_t kInAcceleration = 31;
inline constexpr std::size_t kOutState = 24;
inline constexpr std::size_t kOutTaken = 25;
inline constexpr std::size_t kOutFinished = 26;
inline constexpr std::size_t kOutHeartbeat = 27;
}  // namespace registers

enum class Command : std::int32_t { none = 0, movej = 1, movel = 2, stopl = 3, stopj = 4 };
enum class ProgramState : std::int32_t { not_running = 0, ready = 1, moving = 2, done = 3, refused = 4 };

// The script's arguments_valid(), with the doc's "deceleration > 0" read as `!(a > 0)` refuses
// (so a NaN is refused everywhere): acceleration > 0; MOVEJ 0 < speed <= 3.14 and a <= 40;
// MOVEL 0 < speed <= 3 and a <= 150; anything else passes here (an unknown command is refused
// afterwards).
bool arguments_valid(std::int32_t command, double speed, double acceleration);

// Why a safety stop holds the arm, or empty when none does (safety_mode, safety_status_bits,
// robot_mode of the snapshot).
std::string safety_stop_reason(const ur::ControllerSnapshot& snapshot);

// Writes the arm's streamed fields into a controller snapshot: target_q, actual_q, target_qd,
// actual_qd, target_qdd, target_TCP_pose, actual_TCP_pose, target_TCP_speed, actual_TCP_speed.
// The emulator does this every cycle; nothing else of the snapshot is touched.
void publish_arm_state(const ArmState& arm, ur::ControllerSnapshot& snapshot);

struct ControlProgramOptions {
  double cycle_frequency = 500.0;  // Hz: e-Series 500, CB3 125
  // Simulated seconds per wall-clock second for the own thread (> 1: faster than real time).
  double time_scale = 1.0;
  // rtde_set_watchdog("input_int_register_26", 10, "stop"). It watches the controlling
  // process, so it counts wall-clock seconds (simulated ones / time_scale): a faster simulation
  // does not ask the client for a faster keepalive.
  double watchdog_min_frequency = 10.0;
  // How the motion stops when the program stops (watchdog, Dashboard stop, replaced program):
  // stopl for a linear motion, stopj otherwise.
  double program_stop_linear_deceleration = 4.0;  // m/s^2
  double program_stop_joint_deceleration = 4.0;   // rad/s^2
  // One line per event (program started, stopped and why, refused, ...); empty: stderr.
  std::function<void(std::string_view)> log;
};

class ControlProgramEmulator {
 public:
  // Publishes the arm's state at once. Throws std::invalid_argument for a null state or arm, or
  // a cycle frequency or time scale that is not > 0.
  ControlProgramEmulator(std::shared_ptr<ur::ControllerState> state, std::shared_ptr<ArmBackend> arm,
                         ControlProgramOptions options = {});
  // stop_thread(); the program is left as it is.
  ~ControlProgramEmulator();
  ControlProgramEmulator(const ControlProgramEmulator&) = delete;
  ControlProgramEmulator& operator=(const ControlProgramEmulator&) = delete;

  // The control cycle in a thread of its own, every 1 / (cycle_frequency * time_scale) wall
  // seconds. Idempotent.
  void start_thread();
  // Ends the thread within one cycle; idempotent, never waits on anything else.
  void stop_thread() noexcept;
  bool thread_running() const;

  // One control cycle of 1 / cycle_frequency simulated seconds, for a caller that owns the
  // clock (tests). std::logic_error while the own thread runs.
  void cycle();
  // Cycles until `seconds` of simulated time have passed (rounded up to whole cycles).
  void run_for(double seconds);

  // "The program is sent": starts the control program, replacing a running one (whose motion
  // is stopped first; the new one initialises once the arm is at rest, runtime_state STOPPING
  // meanwhile). On start: taken = finished = the counter found, state 1, runtime_state
  // PLAYING, robot_status_bits bit 1 set. Returns false, changing nothing but the log, when no
  // program can run now (a safety stop, robot_mode not RUNNING).
  bool start_program();
  // A `def` program that is not the control program: it replaces a running one and, as it
  // cannot be emulated, plays and stops at once (runtime_state PLAYING, then STOPPED; logged).
  void run_unknown_program(std::string_view name);
  // Stops the program as the Dashboard's `stop` does: runtime_state STOPPED, motion decelerated.
  void stop_program(std::string_view reason = "stopped");

  bool program_running() const;
  // Why the program last stopped ("watchdog: ...", "protective stop", ...); empty before.
  std::string last_stop_reason() const;
  // Simulated seconds and cycles since construction.
  double simulated_time() const;
  std::uint64_t cycles() const;
  double cycle_period() const { return 1.0 / options_.cycle_frequency; }

  const std::shared_ptr<ur::ControllerState>& controller_state() const { return state_; }
  const std::shared_ptr<ArmBackend>& arm() const { return arm_; }

 private:
  // The script's blocking stopl/stopj, and what follows once the arm is at rest.
  enum class Blocked { none, stop_then_move, stop_then_done };

  struct Program {
    bool running = false;
    bool start_pending = false;
    std::int32_t last_counter = 0;
    std::int32_t heartbeat = 0;
    bool moving = false;
    Blocked blocked = Blocked::none;
    std::int32_t blocked_command = 0;
    double blocked_speed = 0.0;
    double blocked_acceleration = 0.0;
    std::int32_t blocked_counter = 0;
    std::uint64_t keepalive_writes = 0;
    double keepalive_at = 0.0;  // simulated time of the last arrival (or of the start)
  };

  // What one cycle writes into the controller state, applied in one update.
  // Applied in this order: the output registers, the program-running bit cleared, the
  // runtime_state, then the start.
  struct Writes {
    std::vector<std::pair<std::size_t, std::int32_t>> registers;
    bool program_stopped = false;     // robot_status_bits bit 1 cleared
    bool keep_runtime_state = false;  // someone else set it: end_program leaves it
    std::optional<ur::RuntimeState> runtime_state;
    bool initialise = false;  // the program starts: read the counter, taken = finished = it, state 1, PLAYING
  };

  void cycle_locked();
  void run_loop_iteration(const ur::ControllerSnapshot& snapshot, Writes& writes);
  void start_move(std::int32_t command, double speed, double acceleration, const ur::ControllerSnapshot& snapshot,
                  Writes& writes);
  void end_program(const std::string& reason, bool decelerate, Writes& writes);
  void decelerate_motion();
  void apply(const Writes& writes);
  void log(const std::string& line) const;
  void thread_main();

  std::shared_ptr<ur::ControllerState> state_;
  std::shared_ptr<ArmBackend> arm_;
  ControlProgramOptions options_;

  mutable std::mutex mutex_;  // the program, the arm calls, the clock
  Program program_;
  std::string last_stop_reason_;
  double time_ = 0.0;
  std::uint64_t cycles_ = 0;

  mutable std::mutex thread_mutex_;
  std::condition_variable wake_;
  bool stop_requested_ = false;
  std::thread thread_;
};

}  // namespace pushmog::sim::program
