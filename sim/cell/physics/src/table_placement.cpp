#include "pushmog/sim/cell/table_placement.hpp"

#include <cmath>
#include <numbers>

#include "pushmog/sim/program/arm_kinematics.hpp"

namespace pushmog::sim::cell {

namespace {

Eigen::Matrix3d rz(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

Eigen::Vector3d origin(const TablePlacement& placement) { return {placement.x, placement.y, placement.z}; }

}  // namespace

Eigen::Isometry3d tcp_transform(const TablePlacement& placement, const TableTcp& tcp) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = origin(placement) + rz(placement.yaw) * Eigen::Vector3d(tcp.x, tcp.y, tcp.z);
  t.linear() = rz(placement.yaw + tcp.jaw_yaw) * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX());
  return t;
}

drivers::ur::Vector6d tcp_pose(const TablePlacement& placement, const TableTcp& tcp) {
  return program::transform_to_pose(tcp_transform(placement, tcp));
}

TableTcp table_tcp(const TablePlacement& placement, const Eigen::Isometry3d& base_tcp) {
  const Eigen::Vector3d p = rz(-placement.yaw) * (base_tcp.translation() - origin(placement));
  const Eigen::Vector3d jaw = base_tcp.linear().col(0);
  const double yaw = std::remainder(std::atan2(jaw.y(), jaw.x()) - placement.yaw, 2.0 * std::numbers::pi);
  return {p.x(), p.y(), p.z(), yaw == -std::numbers::pi ? std::numbers::pi : yaw};
}

}  // namespace pushmog::sim::cell
