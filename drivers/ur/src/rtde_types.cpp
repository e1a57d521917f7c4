#include "pushmog/drivers/ur/rtde_types.hpp"

#include <string>

#include "pushmog/drivers/ur/rtde_errors.hpp"
#include "rtde_bytes.hpp"

namespace pushmog::drivers::ur {
namespace {

struct TypeInfo {
  RtdeType type;
  std::string_view name;
  std::size_t size;
};

constexpr std::array<TypeInfo, 10> kTypes{{
    {RtdeType::Bool, "BOOL", 1},
    {RtdeType::Uint8, "UINT8", 1},
    {RtdeType::Uint32, "UINT32", 4},
    {RtdeType::Uint64, "UINT64", 8},
    {RtdeType::Int32, "INT32", 4},
    {RtdeType::Double, "DOUBLE", 8},
    {RtdeType::Vector3d, "VECTOR3D", 24},
    {RtdeType::Vector6d, "VECTOR6D", 48},
    {RtdeType::Vector6Int32, "VECTOR6INT32", 24},
    {RtdeType::Vector6Uint32, "VECTOR6UINT32", 24},
}};

const TypeInfo& info(RtdeType type) { return kTypes.at(static_cast<std::size_t>(type)); }

template <class T>
void put(std::vector<std::uint8_t>& out, const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    out.push_back(value ? 1 : 0);
  } else if constexpr (std::is_arithmetic_v<T>) {
    detail::put_be(out, value);
  } else {
    for (const auto element : value) detail::put_be(out, element);
  }
}

template <class T>
T take(detail::ByteReader& reader) {
  if constexpr (std::is_same_v<T, bool>) {
    // The guide: 0 is false, anything else true.
    return reader.get<std::uint8_t>("BOOL") != 0;
  } else if constexpr (std::is_arithmetic_v<T>) {
    return reader.get<T>("value");
  } else {
    T vector{};
    for (auto& element : vector) element = reader.get<typename T::value_type>("vector element");
    return vector;
  }
}

template <std::size_t I = 0>
RtdeValue take_as(RtdeType type, detail::ByteReader& reader) {
  if constexpr (I < std::variant_size_v<RtdeValue>) {
    if (static_cast<std::size_t>(type) == I) return take<std::variant_alternative_t<I, RtdeValue>>(reader);
    return take_as<I + 1>(type, reader);
  } else {
    throw RtdeMalformedPackage("RTDE: unknown data type");
  }
}

}  // namespace

std::string_view rtde_type_name(RtdeType type) { return info(type).name; }

std::optional<RtdeType> parse_rtde_type(std::string_view name) {
  for (const auto& entry : kTypes)
    if (entry.name == name) return entry.type;
  return std::nullopt;
}

std::size_t rtde_type_size(RtdeType type) { return info(type).size; }

RtdeType rtde_type_of(const RtdeValue& value) { return static_cast<RtdeType>(value.index()); }

std::vector<std::uint8_t> pack_rtde_values(std::span<const RtdeValue> values) {
  std::vector<std::uint8_t> out;
  for (const auto& value : values) std::visit([&out](const auto& v) { put(out, v); }, value);
  return out;
}

std::vector<RtdeValue> unpack_rtde_values(std::span<const std::uint8_t> bytes, std::span<const RtdeType> types) {
  std::size_t expected = 0;
  for (const auto type : types) expected += rtde_type_size(type);
  if (bytes.size() != expected)
    throw RtdeMalformedPackage("RTDE data package: " + std::to_string(bytes.size()) + " bytes of values where the " +
                               std::to_string(types.size()) + "-field recipe needs " + std::to_string(expected));
  detail::ByteReader reader(bytes);
  std::vector<RtdeValue> values;
  values.reserve(types.size());
  for (const auto type : types) values.push_back(take_as(type, reader));
  return values;
}

}  // namespace pushmog::drivers::ur
