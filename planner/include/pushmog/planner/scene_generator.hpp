// Random scenes as in the paper's protocol: convex polygons of 3 to 8 sides placed uniformly at
// random as non-overlapping circles of the largest object radius.
#pragma once

#include <cstdint>
#include <optional>

#include "pushmog/planner/scene.hpp"

namespace pushmog::planner {

struct SceneGeneratorParams {
  int objects = 34;
  std::uint64_t seed = 1;
  int min_sides = 3;
  int max_sides = 8;
  // Each object's minimum width d* is drawn in this range, so the 85 mm gripper holds 2 or 3.
  double min_grasp_width = 0.026;
  double max_grasp_width = 0.040;
  double max_radius = 0.035;  // circumradius bound: the placement circles' radius (m)
  double min_height = 0.02;
  double max_height = 0.04;
  // Without a workspace the box is sized so that circles cover `coverage` of it (0.7 x 0.5 m
  // for 34 objects at the default).
  std::optional<Workspace> workspace;
  double coverage = 0.37;
};

// Throws std::invalid_argument on bad parameters and std::runtime_error when the objects do
// not fit the workspace.
Scene generate_scene(const SceneGeneratorParams& params);

}  // namespace pushmog::planner
