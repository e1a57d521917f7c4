// How real numbers go on the wire: rounded to 1e-6 of their unit (micrometres, microradians),
// which is below any sensor or actuator the plans drive and keeps the documents short.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::api::detail {

// Adding 0.0 turns -0.0 into 0.0, so that a tiny negative never prints as "-0.0".
inline double wire_number(double value) { return std::round(value * 1e6) / 1e6 + 0.0; }

inline nlohmann::ordered_json wire_point(planner::Vec2 p) {
  return nlohmann::ordered_json::array({wire_number(p.x), wire_number(p.y)});
}

}  // namespace pushmog::api::detail
