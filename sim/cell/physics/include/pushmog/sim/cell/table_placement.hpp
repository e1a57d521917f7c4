// Where the physics world's table is in the robot's base frame (a flat table: a translation and
// a turn about z), and the TCP over it in the world's terms: the world's hand position is the
// TCP (the centre between the pad tips), its yaw the jaw axis. The convention itself is
// drivers/ur's TableFrame, which the cell controller uses too: a TCP at table point p with jaw
// yaw j is, in the base frame,
//   position   t + Rz(placement.yaw) p,  t = (placement.x, placement.y, placement.z)
//   rotation   R_base_tool = Rz(placement.yaw + j) Rx(pi)
#pragma once

#include <Eigen/Geometry>

#include "pushmog/drivers/ur/rtde_types.hpp"

namespace pushmog::sim::cell {

// The table frame's origin (m) and its rotation about z (rad), in the robot base frame.
struct TablePlacement {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double yaw = 0.0;
};

// A TCP in the table frame: the pads' centre (m) and the jaw axis' angle from table x (rad).
struct TableTcp {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double jaw_yaw = 0.0;
};

// The base-frame transform of a table-frame TCP, and the same as the controller's pose vector
// (x, y, z, rotation vector).
Eigen::Isometry3d tcp_transform(const TablePlacement& placement, const TableTcp& tcp);
drivers::ur::Vector6d tcp_pose(const TablePlacement& placement, const TableTcp& tcp);

// A base-frame TCP in the table frame. The jaw yaw is the heading of the tool's x axis in
// (-pi, pi]; a tilted tool's tilt is dropped (the world's hand only turns about the vertical).
TableTcp table_tcp(const TablePlacement& placement, const Eigen::Isometry3d& base_tcp);

}  // namespace pushmog::sim::cell
