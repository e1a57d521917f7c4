#include "pushmog/cell/table_frame.hpp"

#include <cmath>
#include <numbers>

namespace pushmog::cell {

bool box_contains(const WorkspaceBoxConfig& box, const Point3& p) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(p[i] >= box.min[i] && p[i] <= box.max[i])) return false;
  }
  return true;
}

double nearest_jaw_yaw(double axis, double current) {
  constexpr double pi = std::numbers::pi;
  double yaw = axis + pi * std::round((current - axis) / pi);
  if (yaw > pi) yaw -= pi;
  if (yaw < -pi) yaw += pi;
  return yaw;
}

}  // namespace pushmog::cell
