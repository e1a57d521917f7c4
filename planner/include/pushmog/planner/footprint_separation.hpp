// Footprints that overlap moved apart, as a perceived or estimated table needs before the planner
// takes it: objects pressed together, leaning, or estimated with an error show overlaps that the
// objects themselves do not have.
#pragma once

#include <stdexcept>
#include <vector>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::planner {

struct Separation {
  int resolved = 0;      // overlapping pairs moved apart (a pair counts each round it overlapped)
  double largest = 0.0;  // the deepest overlap found (m)
};

class SeparationFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Each overlapping pair (convex polygons as vertex lists) is moved apart half each way along its
// shallowest separating axis, to `gap` (m) apart, round after round until none overlaps; throws
// SeparationFailed when 100 rounds leave an overlap.
Separation separate_footprints(std::vector<std::vector<Vec2>>& footprints, double gap);

}  // namespace pushmog::planner
