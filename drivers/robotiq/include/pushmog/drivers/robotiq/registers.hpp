// The 2F-85's Modbus register codec, no I/O: the commands written at 0x03E8 (robot output) and
// the status read at 0x07D0 (robot input), three 16-bit words each, the lower-numbered gripper
// byte in the high half of each word. Both directions are given so that the driver and the
// simulated gripper share one definition of the bits.
#pragma once

#include <array>
#include <cstdint>

#include "pushmog/drivers/robotiq/faults.hpp"

namespace pushmog::drivers::robotiq {

inline constexpr std::uint16_t kCommandAddress = 0x03E8;
inline constexpr std::uint16_t kStatusAddress = 0x07D0;
// Words that carry meaning; the device has 8 per block (16 bytes), bytes 6-15 reserved.
inline constexpr std::size_t kRegisterCount = 3;
inline constexpr std::size_t kBlockRegisters = 8;
inline constexpr int kDefaultSlaveId = 9;

using RegisterWords = std::array<std::uint16_t, kRegisterCount>;

// rARD: the direction the fingers move in during an automatic release.
enum class ReleaseDirection : std::uint8_t { closing = 0, opening = 1 };

struct GripperCommand {
  bool activate = false;           // rACT: 0 resets the gripper and clears faults
  bool go_to = false;              // rGTO
  bool automatic_release = false;  // rATR
  ReleaseDirection release_direction = ReleaseDirection::closing;  // rARD
  std::uint8_t position = 0;  // rPR: 0 open .. 255 closed
  std::uint8_t speed = 0;     // rSP: 0 slowest .. 255 fastest
  std::uint8_t force = 0;     // rFR: 0 weakest .. 255 strongest

  bool operator==(const GripperCommand&) const = default;
};

// gSTA
enum class ActivationStatus : std::uint8_t { reset = 0, activating = 1, unused = 2, active = 3 };

// gOBJ, meaningful only while gGTO = 1.
enum class ObjectStatus : std::uint8_t {
  moving = 0,
  contact_while_opening = 1,  // stopped on an outer object (fingers opening into it)
  contact_while_closing = 2,  // stopped on an inner object (fingers closing on it)
  at_position = 3,            // at the requested position, no object (or object lost)
};

// Byte 0, GRIPPER STATUS: the first status word alone, which is what the manual's activation
// example polls.
struct GripperState {
  bool activated = false;  // gACT
  bool going = false;      // gGTO
  ActivationStatus activation = ActivationStatus::reset;
  ObjectStatus object = ObjectStatus::moving;

  bool operator==(const GripperState&) const = default;
};

struct GripperStatus {
  GripperState state;
  FaultCode fault = FaultCode::none;     // gFLT
  std::uint8_t controller_fault = 0;     // kFLT
  std::uint8_t position_echo = 0;        // gPR
  std::uint8_t position = 0;             // gPO: 0 open .. 255 closed
  std::uint8_t current = 0;              // gCU: about 10 mA per unit

  double current_a() const noexcept { return current * 0.010; }
  bool operator==(const GripperStatus&) const = default;
};

RegisterWords encode_command(const GripperCommand& command) noexcept;
GripperCommand decode_command(const RegisterWords& words) noexcept;

std::uint16_t encode_state(const GripperState& state) noexcept;
GripperState decode_state(std::uint16_t word) noexcept;

RegisterWords encode_status(const GripperStatus& status) noexcept;
GripperStatus decode_status(const RegisterWords& words) noexcept;

}  // namespace pushmog::drivers::robotiq
