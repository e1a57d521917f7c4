#include "pushmog/drivers/ur/rtde_state.hpp"

#include <utility>

namespace pushmog::drivers::ur {

RtdeState::RtdeState(std::uint64_t sequence, Clock::time_point received_at, std::shared_ptr<const RtdeRecipe> recipe,
                     std::vector<RtdeValue> values)
    : sequence_(sequence), received_at_(received_at), recipe_(std::move(recipe)), values_(std::move(values)) {}

const RtdeValue& RtdeState::value(std::string_view name) const {
  const auto index = recipe_->index_of(name);
  if (!index) throw std::invalid_argument("RTDE state: " + std::string(name) + " is not in the output recipe");
  return values_[*index];
}

}  // namespace pushmog::drivers::ur
