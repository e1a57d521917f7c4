#include "pushmog/cell/cell_devices.hpp"

#include <thread>

namespace pushmog::cell {

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::protective_stop:
      return "protective_stop";
    case FaultKind::emergency_stop:
      return "emergency_stop";
    case FaultKind::arm_connection:
      return "arm_connection";
    case FaultKind::arm_program:
      return "arm_program";
    case FaultKind::arm_timeout:
      return "arm_timeout";
    case FaultKind::arm_refused:
      return "arm_refused";
    case FaultKind::unsafe_target:
      return "unsafe_target";
    case FaultKind::gripper:
      return "gripper";
    case FaultKind::camera:
      return "camera";
    case FaultKind::planner:
      return "planner";
    case FaultKind::planner_refused:
      return "planner_refused";
    case FaultKind::interrupted:
      return "interrupted";
    case FaultKind::internal:
      return "internal";
  }
  return "?";
}

CellFault::CellFault(FaultKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}

std::chrono::steady_clock::time_point SystemClock::now() { return std::chrono::steady_clock::now(); }

void SystemClock::sleep_for(std::chrono::milliseconds duration) { std::this_thread::sleep_for(duration); }

}  // namespace pushmog::cell
