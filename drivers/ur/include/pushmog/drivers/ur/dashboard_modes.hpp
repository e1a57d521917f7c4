// The controller's modes as the Dashboard server names them ("Robotmode: IDLE", "Safetymode:
// PROTECTIVE_STOP", "PLAYING prog.urp"). The modes are RTDE's own enums (rtde_robot_status.hpp),
// so that a mode read over either interface compares equal.
#pragma once

#include <optional>
#include <string_view>

#include "pushmog/drivers/ur/rtde_robot_status.hpp"

namespace pushmog::drivers::ur {

// What programState reports (the runtime's transient states are folded into these three).
enum class ProgramState { Stopped, Playing, Paused };

// The Dashboard's upper-case names (POWER_OFF, PROTECTIVE_STOP, PLAYING); "UNKNOWN" for a code
// newer than this list.
std::string_view dashboard_name(RobotMode mode);
std::string_view dashboard_name(SafetyMode mode);
std::string_view dashboard_name(ProgramState state);
// nullopt for a name the Dashboard does not use.
std::optional<RobotMode> parse_robot_mode(std::string_view name);
std::optional<SafetyMode> parse_safety_mode(std::string_view name);
std::optional<ProgramState> parse_program_state(std::string_view name);

}  // namespace pushmog::drivers::ur
