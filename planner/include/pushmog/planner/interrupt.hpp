// How a caller stops a long computation without the planner reading a clock: a callback the
// planner polls at points where stopping leaves nothing half done.
#pragma once

#include <functional>
#include <stdexcept>

namespace pushmog::planner {

// Returning true stops planning with PlanningInterrupted. This is how a caller at the edge
// enforces a deadline while the planner stays pure: an empty one is never polled.
using Interrupt = std::function<bool()>;

class PlanningInterrupted : public std::runtime_error {
 public:
  PlanningInterrupted() : std::runtime_error("planning interrupted") {}
};

}  // namespace pushmog::planner
