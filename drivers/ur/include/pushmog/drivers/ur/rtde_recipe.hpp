// A recipe the controller accepted: its id and its fields with the types the controller named.
// Output recipes decode the stream; input recipes pack what a client writes.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "pushmog/drivers/ur/rtde_fields.hpp"
#include "pushmog/drivers/ur/rtde_types.hpp"

namespace pushmog::drivers::ur {

class RtdeRecipe {
 public:
  // `id` is 0 for a protocol-1 output recipe (protocol 1 numbers none).
  RtdeRecipe(std::uint8_t id, std::vector<RtdeFieldSpec> fields);

  std::uint8_t id() const { return id_; }
  const std::vector<RtdeFieldSpec>& fields() const { return fields_; }
  const std::vector<RtdeType>& types() const { return types_; }
  std::optional<std::size_t> index_of(std::string_view name) const;

  // The values in recipe order, packed; std::invalid_argument naming the field when the count
  // or a type differs from the recipe's.
  std::vector<std::uint8_t> pack(std::span<const RtdeValue> values) const;

 private:
  std::uint8_t id_;
  std::vector<RtdeFieldSpec> fields_;
  std::vector<RtdeType> types_;
};

}  // namespace pushmog::drivers::ur
