#include "rtde_input_ownership.hpp"

#include <array>

#include "pushmog/drivers/ur/rtde_fields.hpp"
#include "rtde_field_index.hpp"

namespace pushmog::sim::ur {

bool rtde_fieldbus_owns(std::string_view input_field) {
  // The standard inputs a fieldbus unit drives; tool outputs and external_force_torque stay
  // with RTDE. Bit registers 0..63 are the fieldbus half, as integer and double 0..23 are.
  static constexpr std::array<std::string_view, 12> kStandard{
      "speed_slider_mask",           "speed_slider_fraction",        "standard_digital_output_mask",
      "standard_digital_output",     "configurable_digital_output_mask", "configurable_digital_output",
      "standard_analog_output_mask", "standard_analog_output_type",  "standard_analog_output_0",
      "standard_analog_output_1",    "input_bit_registers0_to_31",   "input_bit_registers32_to_63",
  };
  for (const auto name : kStandard)
    if (name == input_field) return true;
  for (const auto prefix : {std::string_view("input_int_register_"), std::string_view("input_double_register_")})
    if (const auto index = rtde_field_index(input_field, prefix)) return *index < drivers::ur::kRtdeUpperRangeOffset;
  return false;
}

std::vector<bool> RtdeInputOwnership::in_use(std::span<const std::string> names, std::uint64_t session,
                                             bool fieldbus_enabled) const {
  std::vector<bool> refused;
  refused.reserve(names.size());
  for (const auto& name : names) {
    const auto owner = owners_.find(name);
    refused.push_back((fieldbus_enabled && rtde_fieldbus_owns(name)) ||
                      (owner != owners_.end() && owner->second != session));
  }
  return refused;
}

void RtdeInputOwnership::claim(std::span<const std::string> names, std::uint64_t session) {
  for (const auto& name : names) owners_.emplace(name, session);
}

void RtdeInputOwnership::release(std::uint64_t session) {
  std::erase_if(owners_, [session](const auto& entry) { return entry.second == session; });
}

}  // namespace pushmog::sim::ur
