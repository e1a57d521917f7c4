#include "modbus_responder.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <system_error>
#include <utility>

namespace pushmog::sim::robotiq {

using drivers::robotiq::kCommandAddress;
using drivers::robotiq::kStatusAddress;

namespace {

constexpr std::uint8_t kReadHolding = 0x03;
constexpr std::uint8_t kReadInput = 0x04;
constexpr std::uint8_t kWriteSingle = 0x06;
constexpr std::uint8_t kWriteMultiple = 0x10;

std::uint16_t be16(const std::uint8_t* bytes) {
  return static_cast<std::uint16_t>((bytes[0] << 8) | bytes[1]);
}

bool in_block(std::uint16_t address, std::uint16_t count, std::uint16_t base) {
  return count >= 1 && address >= base && address + count <= base + kBlockRegisters;
}

}  // namespace

ModbusResponder::ModbusResponder(GripperModel& model, std::function<SimTime()> clock, LinkControl& control,
                                 int slave_id)
    : model_(model),
      clock_(std::move(clock)),
      control_(control),
      slave_id_(slave_id),
      // Holding registers span both blocks so that FC03 reaches the status block and FC06/FC16
      // the command block; input registers hold the status block for FC04.
      mapping_(modbus_mapping_new_start_address(0, 0, 0, 0, kCommandAddress,
                                                kStatusAddress + kBlockRegisters - kCommandAddress, kStatusAddress,
                                                kBlockRegisters)) {
  if (mapping_ == nullptr) throw std::system_error(errno, std::generic_category(), "modbus_mapping_new_start_address");
}

ModbusResponder::~ModbusResponder() { modbus_mapping_free(mapping_); }

int ModbusResponder::serve(modbus_t* ctx, const std::uint8_t* request, int length) {
  const int offset = modbus_get_header_length(ctx);
  // Function code, address and a count or value: the shortest request the device serves.
  if (length < offset + 5 || request[offset - 1] != slave_id_ || !control_.responding()) return 0;
  const std::uint8_t function = request[offset];
  const std::uint16_t address = be16(request + offset + 1);
  const std::uint16_t count_or_value = be16(request + offset + 3);
  switch (function) {
    case kReadHolding:
    case kReadInput: {
      if (!in_block(address, count_or_value, kStatusAddress)) return 0;
      const StatusBlock block = model_.read_status(clock_());
      std::copy(block.begin(), block.end(), mapping_->tab_input_registers);
      std::copy(block.begin(), block.end(), mapping_->tab_registers + (kStatusAddress - kCommandAddress));
      break;
    }
    case kWriteSingle: {
      if (!in_block(address, 1, kCommandAddress)) return 0;
      const std::array<std::uint16_t, 1> word{count_or_value};
      model_.write_commands(address - kCommandAddress, word, clock_());
      break;
    }
    case kWriteMultiple: {
      const int bytes = 2 * count_or_value;
      if (!in_block(address, count_or_value, kCommandAddress) || length < offset + 6 + bytes ||
          request[offset + 5] != bytes) {
        return 0;
      }
      std::array<std::uint16_t, kBlockRegisters> words{};
      for (std::uint16_t i = 0; i < count_or_value; ++i) words[i] = be16(request + offset + 6 + 2 * i);
      model_.write_commands(address - kCommandAddress, std::span(words.data(), count_or_value), clock_());
      break;
    }
    default:
      return 0;
  }
  if (!control_.wait_response_delay()) return 0;
  return modbus_reply(ctx, request, length, mapping_);
}

}  // namespace pushmog::sim::robotiq
