// The table frame in the robot's base frame and the jaw's TCP poses (drivers/ur's TableFrame,
// the convention the simulated cell shares), with the controller's two rules over them: the
// safety box, and the short way round for the jaw.
#pragma once

#include <array>

#include "pushmog/cell/cell_config.hpp"
#include "pushmog/drivers/ur/table_frame.hpp"

namespace pushmog::cell {

using drivers::ur::TableFrame;
using drivers::ur::ToolInTable;
using drivers::ur::Vector6d;
using Point3 = std::array<double, 3>;

bool box_contains(const WorkspaceBoxConfig& box, const Point3& base_position);

// The jaw is symmetric: of axis + k pi, the yaw nearest to `current`, kept within [-pi, pi] so
// that the wrist never winds up over many trips.
double nearest_jaw_yaw(double axis, double current);

}  // namespace pushmog::cell
