#include "pushmog/drivers/ur/rtde_recipe.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace pushmog::drivers::ur {

RtdeRecipe::RtdeRecipe(std::uint8_t id, std::vector<RtdeFieldSpec> fields) : id_(id), fields_(std::move(fields)) {
  types_.reserve(fields_.size());
  for (const auto& field : fields_) types_.push_back(field.type);
}

std::optional<std::size_t> RtdeRecipe::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return i;
  return std::nullopt;
}

std::vector<std::uint8_t> RtdeRecipe::pack(std::span<const RtdeValue> values) const {
  if (values.size() != fields_.size())
    throw std::invalid_argument("RTDE recipe " + std::to_string(id_) + " has " + std::to_string(fields_.size()) +
                                " fields, " + std::to_string(values.size()) + " values given");
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (rtde_type_of(values[i]) != types_[i])
      throw std::invalid_argument("RTDE recipe " + std::to_string(id_) + ": " + fields_[i].name + " is " +
                                  std::string(rtde_type_name(types_[i])) + ", the value given is " +
                                  std::string(rtde_type_name(rtde_type_of(values[i]))));
  }
  return pack_rtde_values(values);
}

}  // namespace pushmog::drivers::ur
