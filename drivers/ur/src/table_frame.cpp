#include "pushmog/drivers/ur/table_frame.hpp"

#include <cmath>
#include <numbers>

namespace pushmog::drivers::ur {

TableFrame::TableFrame(const TablePose& pose) {
  const auto& [roll, pitch, yaw] = pose.rpy;
  table_to_base_ = Eigen::Isometry3d::Identity();
  table_to_base_.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  table_to_base_.translation() = Eigen::Vector3d(pose.translation[0], pose.translation[1], pose.translation[2]);
}

Eigen::Isometry3d TableFrame::tool_transform(const std::array<double, 3>& position, double jaw_yaw) const {
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  tool.translation() = table_to_base_ * Eigen::Vector3d(position[0], position[1], position[2]);
  tool.linear() = table_to_base_.linear() * Eigen::AngleAxisd(jaw_yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX());
  return tool;
}

Vector6d TableFrame::tool_pose(const std::array<double, 3>& position, double jaw_yaw) const {
  const Eigen::Isometry3d tool = tool_transform(position, jaw_yaw);
  const Eigen::AngleAxisd aa(tool.linear());
  const Eigen::Vector3d v = aa.axis() * aa.angle();
  const Eigen::Vector3d p = tool.translation();
  return {p.x(), p.y(), p.z(), v.x(), v.y(), v.z()};
}

ToolInTable TableFrame::to_table(const Eigen::Isometry3d& tool) const {
  const Eigen::Vector3d p = table_to_base_.inverse() * tool.translation();
  const Eigen::Vector3d jaw = table_to_base_.linear().transpose() * tool.linear().col(0);
  const double yaw = std::atan2(jaw.y(), jaw.x());
  return {{p.x(), p.y(), p.z()}, yaw == -std::numbers::pi ? std::numbers::pi : yaw};
}

ToolInTable TableFrame::to_table(const Vector6d& tcp_pose) const {
  const Eigen::Vector3d v(tcp_pose[3], tcp_pose[4], tcp_pose[5]);
  const double angle = v.norm();
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  if (angle > 0.0) tool.linear() = Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
  tool.translation() = Eigen::Vector3d(tcp_pose[0], tcp_pose[1], tcp_pose[2]);
  return to_table(tool);
}

std::array<double, 3> TableFrame::to_base(const std::array<double, 3>& position) const {
  const Eigen::Vector3d p = table_to_base_ * Eigen::Vector3d(position[0], position[1], position[2]);
  return {p.x(), p.y(), p.z()};
}

}  // namespace pushmog::drivers::ur
