// Bench scenes after the paper's protocol (Sec. V-A) from a fixed object set: objects drawn from
// the set without replacement, each turned at random and centred in a circle of the set's
// largest radius, the circles placed uniformly at random without overlap.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "pushmog/bench/object_set.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::bench {

struct PlacementParams {
  int objects = 34;
  std::uint64_t seed = 1;
  // Without a workspace the box is sized as planner::generate_scene sizes it: the circles cover
  // this fraction of a 7:5 box (0.70 x 0.50 m for the standard set's 34 objects).
  std::optional<planner::Workspace> workspace;
  double coverage = 0.37;
};

// Throws std::invalid_argument for bad parameters (more objects than the set holds) and
// std::runtime_error when the circles do not fit the workspace.
planner::Scene place_object_set(const std::vector<ObjectShape>& set, const PlacementParams& params);

}  // namespace pushmog::bench
