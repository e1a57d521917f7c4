// The RTDE data types (guide, "Data types"): their wire names, sizes and big-endian packing.
// A data package is the values of its recipe back to back, so packing needs the values and
// unpacking needs the recipe's types.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <variant>
#include <vector>

namespace pushmog::drivers::ur {

enum class RtdeType : std::uint8_t {
  Bool,
  Uint8,
  Uint32,
  Uint64,
  Int32,
  Double,
  Vector3d,
  Vector6d,
  Vector6Int32,
  Vector6Uint32,
};

using Vector3d = std::array<double, 3>;
using Vector6d = std::array<double, 6>;
using Vector6Int32 = std::array<std::int32_t, 6>;
using Vector6Uint32 = std::array<std::uint32_t, 6>;

// The alternatives follow RtdeType's order, so that a value's index() is its type.
using RtdeValue = std::variant<bool, std::uint8_t, std::uint32_t, std::uint64_t, std::int32_t, double, Vector3d,
                               Vector6d, Vector6Int32, Vector6Uint32>;

// "BOOL", "UINT8", ..., "VECTOR6UINT32": the names setup replies carry.
std::string_view rtde_type_name(RtdeType type);
std::optional<RtdeType> parse_rtde_type(std::string_view name);
std::size_t rtde_type_size(RtdeType type);
RtdeType rtde_type_of(const RtdeValue& value);

std::vector<std::uint8_t> pack_rtde_values(std::span<const RtdeValue> values);

// Throws RtdeMalformedPackage when the bytes are not exactly the recipe's values.
std::vector<RtdeValue> unpack_rtde_values(std::span<const std::uint8_t> bytes, std::span<const RtdeType> types);

}  // namespace pushmog::drivers::ur
