// The bridge that makes the simulated controller's two stories one: ControllerModes (what the
// Dashboard server reads and changes) is the source of truth for the robot mode and the safety
// mode; the bridge pushes them into the shared ControllerState that the RTDE server streams and
// the control-program emulator obeys (robot_mode, safety_mode, safety_status,
// safety_status_bits, the power-on bit of robot_status_bits). The program runs the other way:
// the emulator's control program playing or stopped is reflected in the modes' runtime state
// and program name, and a Dashboard `stop` (or `play`) in the modes stops (or starts) the
// emulated program. Polling, at `frequency` Hz, in a thread of its own (or sync() by hand).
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

#include "pushmog/sim/cell/controller_modes.hpp"
#include "pushmog/sim/program/control_program_emulator.hpp"
#include "pushmog/sim/ur/controller_state.hpp"

namespace pushmog::sim::cell {

// safety_status_bits as a controller sets them for a safety mode: NORMAL bit 0, REDUCED 1,
// PROTECTIVE_STOP 2, RECOVERY 3, SAFEGUARD_STOP 4, SYSTEM_EMERGENCY_STOP 5 and 7,
// ROBOT_EMERGENCY_STOP 6 and 7, VIOLATION 8, FAULT 9 (and 10, stopped due to safety, for the
// stops).
std::uint32_t safety_status_bits_for(SafetyMode mode);
// Whether the arm's power is on in this robot mode (robot_status_bits bit 0).
bool powered(RobotMode mode);

struct ModesBridgeOptions {
  double frequency = 500.0;  // Hz
  std::chrono::milliseconds retry_window{250};
  // The name the modes (and Dashboard programState) give the emulated control program.
  std::string control_program_name = "pushmog_control";
  // One line per event; empty: nothing.
  std::function<void(std::string_view)> log;
};

class ModesBridge {
 public:
  // Pushes the modes into the controller state at once. std::invalid_argument for a null part
  // or a frequency that is not > 0.
  ModesBridge(std::shared_ptr<ControllerModes> modes, std::shared_ptr<ur::ControllerState> state,
              std::shared_ptr<program::ControlProgramEmulator> emulator, ModesBridgeOptions options = {});
  // stop().
  ~ModesBridge();
  ModesBridge(const ModesBridge&) = delete;
  ModesBridge& operator=(const ModesBridge&) = delete;

  // One poll: the modes into the state, then the program's runtime both ways.
  void sync();
  // The emulator refused to start the control program (its log says so). On a real
  // controller the Dashboard's unlock or brake release has taken effect by the time its reply
  // is sent, so a program sent right after the reply runs; here the modes reach the state on
  // the next poll. A refusal is therefore retried once, by the next poll that finds the modes
  // allowing it within `retry_window` of the refusal.
  void program_start_refused();
  void start();           // the polling thread; idempotent
  void stop() noexcept;   // ends it within one period; idempotent

 private:
  void push_modes(const ModesSnapshot& modes);
  void log(const std::string& line) const;

  std::shared_ptr<ControllerModes> modes_;
  std::shared_ptr<ur::ControllerState> state_;
  std::shared_ptr<program::ControlProgramEmulator> emulator_;
  ModesBridgeOptions options_;

  std::mutex sync_mutex_;
  bool first_ = true;
  RuntimeState last_modes_runtime_ = RuntimeState::Stopped;
  bool last_running_ = false;
  // Its own lock: the emulator's log reports a refusal from inside a start that sync() makes.
  std::mutex refused_mutex_;
  std::optional<std::chrono::steady_clock::time_point> refused_at_;

  std::mutex thread_mutex_;
  std::condition_variable wake_;
  bool stop_requested_ = false;
  std::thread thread_;
};

}  // namespace pushmog::sim::cell
