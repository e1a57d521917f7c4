#include "pushmog/drivers/ur/dashboard_modes.hpp"

#include <array>
#include <utility>

namespace pushmog::drivers::ur {

namespace {

constexpr std::array<std::pair<RobotMode, std::string_view>, 10> kRobotModes{{
    {RobotMode::NoController, "NO_CONTROLLER"},
    {RobotMode::Disconnected, "DISCONNECTED"},
    {RobotMode::ConfirmSafety, "CONFIRM_SAFETY"},
    {RobotMode::Booting, "BOOTING"},
    {RobotMode::PowerOff, "POWER_OFF"},
    {RobotMode::PowerOn, "POWER_ON"},
    {RobotMode::Idle, "IDLE"},
    {RobotMode::Backdrive, "BACKDRIVE"},
    {RobotMode::Running, "RUNNING"},
    {RobotMode::UpdatingFirmware, "UPDATING_FIRMWARE"},
}};

constexpr std::array<std::pair<SafetyMode, std::string_view>, 13> kSafetyModes{{
    {SafetyMode::Normal, "NORMAL"},
    {SafetyMode::Reduced, "REDUCED"},
    {SafetyMode::ProtectiveStop, "PROTECTIVE_STOP"},
    {SafetyMode::Recovery, "RECOVERY"},
    {SafetyMode::SafeguardStop, "SAFEGUARD_STOP"},
    {SafetyMode::SystemEmergencyStop, "SYSTEM_EMERGENCY_STOP"},
    {SafetyMode::RobotEmergencyStop, "ROBOT_EMERGENCY_STOP"},
    {SafetyMode::Violation, "VIOLATION"},
    {SafetyMode::Fault, "FAULT"},
    {SafetyMode::ValidateJointId, "VALIDATE_JOINT_ID"},
    {SafetyMode::Undefined, "UNDEFINED_SAFETY_MODE"},
    {SafetyMode::AutomaticModeSafeguardStop, "AUTOMATIC_MODE_SAFEGUARD_STOP"},
    {SafetyMode::SystemThreePositionEnablingStop, "SYSTEM_THREE_POSITION_ENABLING_STOP"},
}};

constexpr std::array<std::pair<ProgramState, std::string_view>, 3> kProgramStates{{
    {ProgramState::Stopped, "STOPPED"},
    {ProgramState::Playing, "PLAYING"},
    {ProgramState::Paused, "PAUSED"},
}};

template <typename Enum, std::size_t N>
std::string_view name_in(const std::array<std::pair<Enum, std::string_view>, N>& table, Enum value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return "UNKNOWN";
}

template <typename Enum, std::size_t N>
std::optional<Enum> value_in(const std::array<std::pair<Enum, std::string_view>, N>& table, std::string_view name) {
  for (const auto& [v, n] : table) {
    if (n == name) return v;
  }
  return std::nullopt;
}

}  // namespace

std::string_view dashboard_name(RobotMode mode) { return name_in(kRobotModes, mode); }
std::string_view dashboard_name(SafetyMode mode) { return name_in(kSafetyModes, mode); }
std::string_view dashboard_name(ProgramState state) { return name_in(kProgramStates, state); }
std::optional<RobotMode> parse_robot_mode(std::string_view name) { return value_in(kRobotModes, name); }
std::optional<SafetyMode> parse_safety_mode(std::string_view name) { return value_in(kSafetyModes, name); }
std::optional<ProgramState> parse_program_state(std::string_view name) { return value_in(kProgramStates, name); }

}  // namespace pushmog::drivers::ur
