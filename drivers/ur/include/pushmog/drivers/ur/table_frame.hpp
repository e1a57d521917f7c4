// The table in front of the UR5 and the jaw's TCP poses over it: one convention for the cell
// controller and the simulated cell. The table frame is the planner's (x, y on the table, z up,
// the table top at z = 0). The TCP is the centre between the pad tips with the tool pointing
// down and the jaw axis (pad to pad) along the tool's x axis:
//   R_base_tool = R_base_table Rz(jaw_yaw) Rx(pi).
// The real robot's installation must put its TCP there.
#pragma once

#include <array>

#include <Eigen/Geometry>

#include "pushmog/drivers/ur/rtde_types.hpp"

namespace pushmog::drivers::ur {

// The table frame in the robot's base frame: p_base = Rz(yaw) Ry(pitch) Rx(roll) p_table + t.
struct TablePose {
  std::array<double, 3> translation{};
  std::array<double, 3> rpy{};  // roll, pitch, yaw (rad)
};

struct ToolInTable {
  std::array<double, 3> position{};
  double jaw_yaw = 0.0;  // in (-pi, pi]
};

class TableFrame {
 public:
  explicit TableFrame(const TablePose& pose);

  Eigen::Isometry3d tool_transform(const std::array<double, 3>& position, double jaw_yaw) const;
  // x, y, z and rotation vector in the base frame, as moveL and actual_TCP_pose have it.
  Vector6d tool_pose(const std::array<double, 3>& position, double jaw_yaw) const;
  // The jaw yaw is read from the tool's x axis; a tool that is not pointing down is taken as if
  // it were.
  ToolInTable to_table(const Eigen::Isometry3d& tool) const;
  ToolInTable to_table(const Vector6d& tcp_pose) const;
  std::array<double, 3> to_base(const std::array<double, 3>& position) const;

 private:
  Eigen::Isometry3d table_to_base_;
};

}  // namespace pushmog::drivers::ur
