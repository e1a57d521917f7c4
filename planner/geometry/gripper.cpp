#include "pushmog/planner/gripper.hpp"

#include <stdexcept>
#include <string>

namespace pushmog::planner {

namespace {

void require_positive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("gripper.") + field + ": must be a positive number (metres)");
  }
}

}  // namespace

void Gripper::validate() const {
  require_positive(max_opening, "max_opening");
  require_positive(pad_width, "pad_width");
  require_positive(pad_thickness, "pad_thickness");
  if (!std::isfinite(push_opening_fraction) || push_opening_fraction <= 0.0 || push_opening_fraction > 1.0) {
    throw std::invalid_argument("gripper.push_opening_fraction: must be in (0, 1]");
  }
}

std::array<ConvexPolygon, 2> pad_polygons(const Gripper& gripper, const JawPose& pose) {
  const Vec2 axis = unit_vector(pose.axis);
  const double offset = 0.5 * pose.opening + 0.5 * gripper.pad_thickness;
  return {ConvexPolygon::rectangle(pose.center - axis * offset, pose.axis, 0.5 * gripper.pad_thickness,
                                   0.5 * gripper.pad_width),
          ConvexPolygon::rectangle(pose.center + axis * offset, pose.axis, 0.5 * gripper.pad_thickness,
                                   0.5 * gripper.pad_width)};
}

ConvexPolygon closing_region(const Gripper& gripper, const JawPose& pose) {
  return ConvexPolygon::rectangle(pose.center, pose.axis, 0.5 * pose.opening, 0.5 * gripper.pad_width);
}

bool pads_sweep_overlaps(const Gripper& gripper, const JawPose& pose, Vec2 displacement,
                         const ConvexPolygon& obstacle, double tolerance) {
  for (const ConvexPolygon& pad : pad_polygons(gripper, pose)) {
    if (sweep_overlaps(pad, displacement, obstacle, tolerance)) return true;
  }
  return false;
}

}  // namespace pushmog::planner
