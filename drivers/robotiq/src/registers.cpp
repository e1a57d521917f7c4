#include "pushmog/drivers/robotiq/registers.hpp"

namespace pushmog::drivers::robotiq {

namespace {

constexpr unsigned kActivateBit = 0;
constexpr unsigned kGoToBit = 3;
constexpr unsigned kReleaseBit = 4;
constexpr unsigned kReleaseDirectionBit = 5;
constexpr unsigned kActivationShift = 4;
constexpr unsigned kObjectShift = 6;

std::uint16_t word(unsigned high, unsigned low) noexcept {
  return static_cast<std::uint16_t>(((high & 0xFFu) << 8) | (low & 0xFFu));
}
std::uint8_t high_byte(std::uint16_t w) noexcept { return static_cast<std::uint8_t>(w >> 8); }
std::uint8_t low_byte(std::uint16_t w) noexcept { return static_cast<std::uint8_t>(w & 0xFFu); }
bool bit(unsigned byte, unsigned n) noexcept { return ((byte >> n) & 1u) != 0; }
unsigned flag(bool on, unsigned n) noexcept { return on ? 1u << n : 0u; }

}  // namespace

RegisterWords encode_command(const GripperCommand& command) noexcept {
  const unsigned action = flag(command.activate, kActivateBit) | flag(command.go_to, kGoToBit) |
                          flag(command.automatic_release, kReleaseBit) |
                          flag(command.release_direction == ReleaseDirection::opening, kReleaseDirectionBit);
  return {word(action, 0), word(0, command.position), word(command.speed, command.force)};
}

GripperCommand decode_command(const RegisterWords& words) noexcept {
  const unsigned action = high_byte(words[0]);
  GripperCommand command;
  command.activate = bit(action, kActivateBit);
  command.go_to = bit(action, kGoToBit);
  command.automatic_release = bit(action, kReleaseBit);
  command.release_direction =
      bit(action, kReleaseDirectionBit) ? ReleaseDirection::opening : ReleaseDirection::closing;
  command.position = low_byte(words[1]);
  command.speed = high_byte(words[2]);
  command.force = low_byte(words[2]);
  return command;
}

std::uint16_t encode_state(const GripperState& state) noexcept {
  const unsigned byte = flag(state.activated, kActivateBit) | flag(state.going, kGoToBit) |
                        (static_cast<unsigned>(state.activation) << kActivationShift) |
                        (static_cast<unsigned>(state.object) << kObjectShift);
  return word(byte, 0);
}

GripperState decode_state(std::uint16_t w) noexcept {
  const unsigned byte = high_byte(w);
  GripperState state;
  state.activated = bit(byte, kActivateBit);
  state.going = bit(byte, kGoToBit);
  state.activation = static_cast<ActivationStatus>((byte >> kActivationShift) & 0x3u);
  state.object = static_cast<ObjectStatus>((byte >> kObjectShift) & 0x3u);
  return state;
}

RegisterWords encode_status(const GripperStatus& status) noexcept {
  const unsigned fault_byte =
      (static_cast<unsigned>(status.controller_fault & 0x0Fu) << 4) | (static_cast<unsigned>(status.fault) & 0x0Fu);
  return {encode_state(status.state), word(fault_byte, status.position_echo), word(status.position, status.current)};
}

GripperStatus decode_status(const RegisterWords& words) noexcept {
  GripperStatus status;
  status.state = decode_state(words[0]);
  const unsigned fault_byte = high_byte(words[1]);
  status.fault = static_cast<FaultCode>(fault_byte & 0x0Fu);
  status.controller_fault = static_cast<std::uint8_t>(fault_byte >> 4);
  status.position_echo = low_byte(words[1]);
  status.position = high_byte(words[2]);
  status.current = low_byte(words[2]);
  return status;
}

}  // namespace pushmog::drivers::robotiq
