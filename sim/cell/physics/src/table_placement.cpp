#include "pushmog/sim/cell/table_placement.hpp"

#include "pushmog/drivers/ur/table_frame.hpp"

namespace pushmog::sim::cell {

namespace {

drivers::ur::TableFrame frame(const TablePlacement& placement) {
  return drivers::ur::TableFrame({{placement.x, placement.y, placement.z}, {0.0, 0.0, placement.yaw}});
}

}  // namespace

Eigen::Isometry3d tcp_transform(const TablePlacement& placement, const TableTcp& tcp) {
  return frame(placement).tool_transform({tcp.x, tcp.y, tcp.z}, tcp.jaw_yaw);
}

drivers::ur::Vector6d tcp_pose(const TablePlacement& placement, const TableTcp& tcp) {
  return frame(placement).tool_pose({tcp.x, tcp.y, tcp.z}, tcp.jaw_yaw);
}

TableTcp table_tcp(const TablePlacement& placement, const Eigen::Isometry3d& base_tcp) {
  const drivers::ur::ToolInTable tool = frame(placement).to_table(base_tcp);
  return {tool.position[0], tool.position[1], tool.position[2], tool.jaw_yaw};
}

}  // namespace pushmog::sim::cell
