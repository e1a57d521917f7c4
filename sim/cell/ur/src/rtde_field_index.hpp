// The number at the end of a numbered RTDE field: "output_int_register_24" after the prefix
// "output_int_register_" is 24; nothing when the name is not that prefix and digits only.
#pragma once

#include <charconv>
#include <cstddef>
#include <optional>
#include <string_view>

namespace pushmog::sim::ur {

inline std::optional<std::size_t> rtde_field_index(std::string_view name, std::string_view prefix) {
  if (!name.starts_with(prefix)) return std::nullopt;
  const auto digits = name.substr(prefix.size());
  std::size_t index = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (digits.empty() || error != std::errc{} || end != digits.data() + digits.size()) return std::nullopt;
  return index;
}

}  // namespace pushmog::sim::ur
