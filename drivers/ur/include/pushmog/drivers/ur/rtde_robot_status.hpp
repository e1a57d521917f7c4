// The codes the controller streams in robot_mode, safety_mode / safety_status, runtime_state,
// robot_status_bits and safety_status_bits (the guide and UR's client library). The enums have
// fixed underlying types so that a code newer than this list still converts and compares.
#pragma once

#include <cstdint>
#include <string_view>

namespace pushmog::drivers::ur {

enum class RobotMode : std::int32_t {
  NoController = -1,
  Disconnected = 0,
  ConfirmSafety = 1,
  Booting = 2,
  PowerOff = 3,
  PowerOn = 4,
  Idle = 5,
  Backdrive = 6,
  Running = 7,
  UpdatingFirmware = 8,
};

enum class SafetyMode : std::int32_t {
  Normal = 1,
  Reduced = 2,
  ProtectiveStop = 3,
  Recovery = 4,
  SafeguardStop = 5,
  SystemEmergencyStop = 6,
  RobotEmergencyStop = 7,
  Violation = 8,
  Fault = 9,
  ValidateJointId = 10,
  Undefined = 11,
  AutomaticModeSafeguardStop = 12,
  SystemThreePositionEnablingStop = 13,
};

enum class RuntimeState : std::uint32_t {
  Stopping = 0,
  Stopped = 1,
  Playing = 2,
  Pausing = 3,
  Paused = 4,
  Resuming = 5,
};

// The name UR's documentation gives a runtime state; "UNKNOWN" for a code newer than this list.
constexpr std::string_view runtime_state_name(RuntimeState state) {
  switch (state) {
    case RuntimeState::Stopping: return "STOPPING";
    case RuntimeState::Stopped: return "STOPPED";
    case RuntimeState::Playing: return "PLAYING";
    case RuntimeState::Pausing: return "PAUSING";
    case RuntimeState::Paused: return "PAUSED";
    case RuntimeState::Resuming: return "RESUMING";
  }
  return "UNKNOWN";
}

namespace robot_status_bits {
inline constexpr std::uint32_t kPowerOn = 1u << 0;
inline constexpr std::uint32_t kProgramRunning = 1u << 1;
inline constexpr std::uint32_t kTeachButtonPressed = 1u << 2;
inline constexpr std::uint32_t kPowerButtonPressed = 1u << 3;
}  // namespace robot_status_bits

namespace safety_status_bits {
inline constexpr std::uint32_t kNormalMode = 1u << 0;
inline constexpr std::uint32_t kReducedMode = 1u << 1;
inline constexpr std::uint32_t kProtectiveStopped = 1u << 2;
inline constexpr std::uint32_t kRecoveryMode = 1u << 3;
inline constexpr std::uint32_t kSafeguardStopped = 1u << 4;
inline constexpr std::uint32_t kSystemEmergencyStopped = 1u << 5;
inline constexpr std::uint32_t kRobotEmergencyStopped = 1u << 6;
inline constexpr std::uint32_t kEmergencyStopped = 1u << 7;
inline constexpr std::uint32_t kViolation = 1u << 8;
inline constexpr std::uint32_t kFault = 1u << 9;
inline constexpr std::uint32_t kStoppedDueToSafety = 1u << 10;
}  // namespace safety_status_bits

}  // namespace pushmog::drivers::ur
