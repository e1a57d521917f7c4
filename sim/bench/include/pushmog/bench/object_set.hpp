// The standard object set (tests/data/object_set.json): the prisms every bench scene is made of.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::bench {

struct ObjectShape {
  std::string id;
  std::vector<planner::Vec2> footprint;  // counter-clockwise, about its area centroid (m)
  double height = 0.0;                   // m
};

// The file is missing, not JSON, or not an object set; the message names the file and field.
class ObjectSetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads {"objects": [{"id", "height", "polygon": [[x, y], ...]}, ...]}; every footprint must be a
// valid convex polygon (planner::ConvexPolygon) and every id unique. Throws ObjectSetError.
std::vector<ObjectShape> load_object_set(const std::string& path);

}  // namespace pushmog::bench
