// The table frame (the planner's: x, y on the table, z up, the table top at z = 0) in the robot's
// base frame, and the TCP poses of the jaw. The TCP is the centre between the pad tips with the
// tool pointing down and the jaw axis (pad to pad) along the tool's x axis, so that
// R_base_tool = R_base_table Rz(jaw_yaw) Rx(pi): the simulated cell's convention too.
#pragma once

#include <array>

#include <Eigen/Geometry>

#include "pushmog/cell/cell_config.hpp"
#include "pushmog/drivers/ur/rtde_types.hpp"

namespace pushmog::cell {

using drivers::ur::Vector6d;
using Point3 = std::array<double, 3>;

struct ToolInTable {
  Point3 position{};
  double jaw_yaw = 0.0;  // in (-pi, pi]
};

class TableFrame {
 public:
  explicit TableFrame(const TableToRobot& to_robot);

  // x, y, z and rotation vector in the base frame, as moveL takes it.
  Vector6d tool_pose(const Point3& position, double jaw_yaw) const;
  ToolInTable to_table(const Vector6d& tcp_pose) const;
  Point3 to_base(const Point3& position) const;

 private:
  Eigen::Isometry3d table_to_base_;
};

bool box_contains(const WorkspaceBoxConfig& box, const Point3& base_position);

// The jaw is symmetric: of axis + k pi, the yaw nearest to `current`, kept within [-pi, pi] so
// that the wrist never winds up over many trips.
double nearest_jaw_yaw(double axis, double current);

}  // namespace pushmog::cell
