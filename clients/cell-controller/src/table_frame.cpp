#include "pushmog/cell/table_frame.hpp"

#include <cmath>
#include <numbers>

namespace pushmog::cell {

TableFrame::TableFrame(const TableToRobot& to_robot) {
  const auto& [roll, pitch, yaw] = to_robot.rpy;
  table_to_base_ = Eigen::Isometry3d::Identity();
  table_to_base_.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  table_to_base_.translation() = Eigen::Vector3d(to_robot.translation[0], to_robot.translation[1],
                                                 to_robot.translation[2]);
}

Vector6d TableFrame::tool_pose(const Point3& position, double jaw_yaw) const {
  const Eigen::Vector3d p = table_to_base_ * Eigen::Vector3d(position[0], position[1], position[2]);
  const Eigen::Matrix3d r = table_to_base_.linear() * Eigen::AngleAxisd(jaw_yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX());
  const Eigen::AngleAxisd aa(r);
  const Eigen::Vector3d v = aa.axis() * aa.angle();
  return {p.x(), p.y(), p.z(), v.x(), v.y(), v.z()};
}

ToolInTable TableFrame::to_table(const Vector6d& tcp_pose) const {
  const Eigen::Vector3d v(tcp_pose[3], tcp_pose[4], tcp_pose[5]);
  const double angle = v.norm();
  const Eigen::Matrix3d r_base =
      angle > 0.0 ? Eigen::AngleAxisd(angle, v / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d r_table = table_to_base_.linear().transpose() * r_base;
  const Eigen::Vector3d p = table_to_base_.inverse() * Eigen::Vector3d(tcp_pose[0], tcp_pose[1], tcp_pose[2]);
  // The tool's x axis in the table frame carries the jaw axis.
  return {{p.x(), p.y(), p.z()}, std::atan2(r_table(1, 0), r_table(0, 0))};
}

Point3 TableFrame::to_base(const Point3& position) const {
  const Eigen::Vector3d p = table_to_base_ * Eigen::Vector3d(position[0], position[1], position[2]);
  return {p.x(), p.y(), p.z()};
}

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
