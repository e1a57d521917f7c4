// A quasi-static squeeze model of closing parallel jaws over several objects.
//
// The pads close along the jaw axis; each object slides only along that axis (no turning) and
// pushes whatever lies ahead of it. The jaws stop when a chain of contacts joins one pad to the
// other: the chain that closes first is the one with the least total free travel, a shortest
// path from pad to pad whose edge weights are the free travel between consecutive bodies.
// The objects on that chain (and on any chain within `tolerance` of it) are clamped: those
// are the ones predicted to lift.
#pragma once

#include <span>
#include <vector>

#include "pushmog/planner/gripper.hpp"

namespace pushmog::planner {

struct SqueezeResult {
  std::vector<int> clamped;   // indices into the `objects` span, ascending
  double closed_width = 0.0;  // distance between the pads' inner faces when they stop
};

SqueezeResult squeeze(const Gripper& gripper, const JawPose& pose, std::span<const ConvexPolygon> objects,
                      double tolerance);

}  // namespace pushmog::planner
