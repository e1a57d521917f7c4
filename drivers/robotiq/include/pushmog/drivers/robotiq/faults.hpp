// The gripper's fault codes (gFLT, the low nibble of FAULT STATUS) as the 2F-85 manual names them,
// their classes, and the typed error a client raises when the gripper reports one.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "pushmog/drivers/robotiq/errors.hpp"

namespace pushmog::drivers::robotiq {

// Values are the register's. Codes the manual does not list (0x01-0x04, 0x06) are representable
// too, because a newer firmware may report them.
enum class FaultCode : std::uint8_t {
  none = 0x00,
  action_delayed = 0x05,
  activation_bit_not_set = 0x07,
  over_temperature = 0x08,
  no_communication = 0x09,
  under_voltage = 0x0A,
  automatic_release_in_progress = 0x0B,
  internal_fault = 0x0C,
  activation_fault = 0x0D,
  over_current = 0x0E,
  automatic_release_completed = 0x0F,
};

// The manual's three groups: priority faults (solid blue LED: the command waits or was refused),
// minor faults (solid red: cleared when the condition clears), major faults (blinking red/blue:
// a reset, a rising edge on rACT, is needed).
enum class FaultClass : std::uint8_t { none, priority, minor, major };

FaultClass fault_class(FaultCode code) noexcept;
std::string_view fault_class_name(FaultClass fault_class) noexcept;
// The manual's wording for the code ("Under minimum operating voltage", ...).
std::string_view fault_description(FaultCode code) noexcept;
// "major fault 0x0A: under minimum operating voltage" style text.
std::string describe_fault(FaultCode code);

class GripperFault : public GripperError {
 public:
  GripperFault(FaultCode code, std::uint8_t controller_fault);

  FaultCode code() const noexcept { return code_; }
  FaultClass fault_class() const noexcept { return robotiq::fault_class(code_); }
  // kFLT, the high nibble of FAULT STATUS, reported alongside.
  std::uint8_t controller_fault() const noexcept { return controller_fault_; }
  bool needs_reset() const noexcept { return fault_class() == FaultClass::major; }

 private:
  FaultCode code_;
  std::uint8_t controller_fault_;
};

}  // namespace pushmog::drivers::robotiq
