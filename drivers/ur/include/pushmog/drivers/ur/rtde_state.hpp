// One output package as the client received it. `sequence` counts the packages of the
// connection (1 for the first), `received_at` is when it arrived: together they tell a caller
// whether the state is new and how old it is.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "pushmog/drivers/ur/rtde_recipe.hpp"
#include "pushmog/drivers/ur/rtde_types.hpp"

namespace pushmog::drivers::ur {

class RtdeState {
 public:
  using Clock = std::chrono::steady_clock;

  RtdeState(std::uint64_t sequence, Clock::time_point received_at, std::shared_ptr<const RtdeRecipe> recipe,
            std::vector<RtdeValue> values);

  std::uint64_t sequence() const { return sequence_; }
  Clock::time_point received_at() const { return received_at_; }
  const RtdeRecipe& recipe() const { return *recipe_; }

  // std::invalid_argument when the field is not in the output recipe.
  const RtdeValue& value(std::string_view name) const;

  // T is the field's RTDE type (std::int32_t for robot_mode, Vector6d for actual_q, ...);
  // std::invalid_argument when it differs.
  template <class T>
  const T& get(std::string_view name) const {
    const auto& v = value(name);
    if (const auto* typed = std::get_if<T>(&v)) return *typed;
    throw std::invalid_argument("RTDE state: " + std::string(name) + " is " +
                                std::string(rtde_type_name(rtde_type_of(v))) + ", read as another type");
  }

 private:
  std::uint64_t sequence_;
  Clock::time_point received_at_;
  std::shared_ptr<const RtdeRecipe> recipe_;
  std::vector<RtdeValue> values_;
};

}  // namespace pushmog::drivers::ur
