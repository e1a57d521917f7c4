// Small hand-made scenes for the unit tests.
#pragma once

#include <string>
#include <vector>

#include "pushmog/planner/scene.hpp"

namespace pushmog::testing {

inline planner::ObjectSpec square(const std::string& id, planner::Vec2 center, double side, double height = 0.03) {
  const double h = 0.5 * side;
  return {id,
          {{center.x - h, center.y - h}, {center.x + h, center.y - h}, {center.x + h, center.y + h},
           {center.x - h, center.y + h}},
          height};
}

inline planner::Scene scene_of(const std::vector<planner::ObjectSpec>& specs,
                               planner::Workspace ws = {{0.0, 0.0}, {0.6, 0.4}}) {
  return planner::build_scene(specs, ws, {ws.max.x + 0.15, 0.5 * (ws.min.y + ws.max.y)});
}

// The scene of shared/examples/scene-small.json.
inline planner::Scene example_scene() {
  return scene_of({
      {"a", {{0.185, 0.185}, {0.215, 0.185}, {0.215, 0.215}, {0.185, 0.215}}, 0.03},
      {"b", {{0.25, 0.184}, {0.282, 0.184}, {0.282, 0.216}, {0.25, 0.216}, {0.244, 0.2}}, 0.025},
      {"c", {{0.44, 0.29}, {0.465, 0.292}, {0.47, 0.31}, {0.452, 0.322}, {0.436, 0.308}}, 0.035},
  });
}

}  // namespace pushmog::testing
