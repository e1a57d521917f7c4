// The parallel-jaw gripper as the planner sees it from above: two rectangular pads.
#pragma once

#include <array>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::planner {

// Defaults are the Robotiq 2F-85. Convention: `max_opening` is the distance between the pads'
// inner (contact) faces when fully open; `pad_thickness` is measured along the closing axis and
// `pad_width` across it.
struct Gripper {
  double max_opening = 0.085;
  double pad_width = 0.022;
  double pad_thickness = 0.008;
  double push_opening_fraction = 0.3;

  double push_opening() const { return max_opening * push_opening_fraction; }
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

// Where the jaws are: the gripper centre, the jaw axis (direction from one pad to the other,
// an undirected angle) and the distance between the pads' inner faces.
struct JawPose {
  Vec2 center;
  double axis = 0.0;
  double opening = 0.0;
};

// The two pads as polygons, the one on the -axis side first.
std::array<ConvexPolygon, 2> pad_polygons(const Gripper& gripper, const JawPose& pose);
// The rectangle between the pads' inner faces, as wide as the pads: what closing sweeps.
ConvexPolygon closing_region(const Gripper& gripper, const JawPose& pose);
// Whether either pad, carried from `pose` along the straight path `displacement` (the jaws
// neither opening nor turning), overlaps `obstacle` anywhere on the way.
bool pads_sweep_overlaps(const Gripper& gripper, const JawPose& pose, Vec2 displacement,
                         const ConvexPolygon& obstacle, double tolerance = kOverlapTolerance);

}  // namespace pushmog::planner
