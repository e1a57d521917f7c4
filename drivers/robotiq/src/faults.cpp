#include "pushmog/drivers/robotiq/faults.hpp"

#include <cstdio>

namespace pushmog::drivers::robotiq {

FaultClass fault_class(FaultCode code) noexcept {
  const auto value = static_cast<std::uint8_t>(code);
  if (value == 0x00) return FaultClass::none;
  if (value <= 0x07) return FaultClass::priority;
  if (value <= 0x09) return FaultClass::minor;
  return FaultClass::major;
}

std::string_view fault_class_name(FaultClass fault_class) noexcept {
  switch (fault_class) {
    case FaultClass::none: return "no fault";
    case FaultClass::priority: return "priority fault";
    case FaultClass::minor: return "minor fault";
    case FaultClass::major: return "major fault";
  }
  return "unknown fault class";
}

std::string_view fault_description(FaultCode code) noexcept {
  switch (code) {
    case FaultCode::none: return "No fault";
    case FaultCode::action_delayed:
      return "Action delayed, the activation (re-activation) must be completed prior to performing the action";
    case FaultCode::activation_bit_not_set:
      return "The activation bit must be set prior to performing the action";
    case FaultCode::over_temperature:
      return "Maximum operating temperature exceeded (>= 85 C internally), let cool down (below 80 C)";
    case FaultCode::no_communication: return "No communication during at least 1 second";
    case FaultCode::under_voltage: return "Under minimum operating voltage";
    case FaultCode::automatic_release_in_progress: return "Automatic release in progress";
    case FaultCode::internal_fault: return "Internal fault, contact support@robotiq.com";
    case FaultCode::activation_fault:
      return "Activation fault, verify that no interference or other error occurred";
    case FaultCode::over_current: return "Overcurrent triggered";
    case FaultCode::automatic_release_completed: return "Automatic release completed";
  }
  return "Reserved fault code";
}

std::string describe_fault(FaultCode code) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(code));
  std::string text(fault_class_name(fault_class(code)));
  text += ' ';
  text += hex;
  text += ": ";
  text += fault_description(code);
  return text;
}

namespace {

std::string fault_message(FaultCode code, std::uint8_t controller_fault) {
  std::string text = "Robotiq gripper " + describe_fault(code);
  if (fault_class(code) == FaultClass::major) text += " (reset required: rising edge on rACT)";
  if (controller_fault != 0) text += "; kFLT " + std::to_string(controller_fault);
  return text;
}

}  // namespace

GripperFault::GripperFault(FaultCode code, std::uint8_t controller_fault)
    : GripperError(fault_message(code, controller_fault)), code_(code), controller_fault_(controller_fault) {}

}  // namespace pushmog::drivers::robotiq
