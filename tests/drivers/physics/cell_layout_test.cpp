// The cell's default layout and TCP convention: the table-frame <-> base-frame mapping the
// controller shares, the home's joints, and that the UR5 reaches the whole default workspace
// and the bin along straight lines (walked as KinematicArm checks a moveL: the sim's inverse
// kinematics every 5 mm, seeded with the previous step, no joint jumping, within the limits).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <vector>

#include "pushmog/sim/cell/cell_layout.hpp"
#include "pushmog/sim/cell/table_placement.hpp"
#include "pushmog/sim/program/arm_kinematics.hpp"

namespace pushmog {
namespace {

using sim::cell::kDefaultHome;
using sim::cell::kDefaultTablePlacement;
using sim::cell::TablePlacement;
using sim::cell::TableTcp;
using sim::program::ArmKinematics;
using sim::program::Vector6d;

constexpr double kPi = std::numbers::pi;

Eigen::Matrix3d expected_rotation(double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(TablePlacement, TcpIsRzOfTableAndJawYawTimesRxPi) {
  const TablePlacement placement{0.1, -0.2, 0.05, 0.4};
  const TableTcp tcp{0.3, 0.1, 0.02, -0.7};
  const Eigen::Isometry3d t = sim::cell::tcp_transform(placement, tcp);
  EXPECT_TRUE(t.linear().isApprox(expected_rotation(0.4 - 0.7), 1e-12));
  EXPECT_NEAR(t.linear()(2, 2), -1.0, 1e-12);  // the tool points down
  const Eigen::Vector3d p(0.1 + std::cos(0.4) * 0.3 - std::sin(0.4) * 0.1,
                          -0.2 + std::sin(0.4) * 0.3 + std::cos(0.4) * 0.1, 0.07);
  EXPECT_TRUE(t.translation().isApprox(p, 1e-12));

  const TableTcp back = sim::cell::table_tcp(placement, sim::program::pose_to_transform(sim::cell::tcp_pose(placement, tcp)));
  EXPECT_NEAR(back.x, tcp.x, 1e-9);
  EXPECT_NEAR(back.y, tcp.y, 1e-9);
  EXPECT_NEAR(back.z, tcp.z, 1e-9);
  EXPECT_NEAR(back.jaw_yaw, tcp.jaw_yaw, 1e-9);
}

TEST(TablePlacement, JawYawComesBackWithinAHalfTurn) {
  const TableTcp back =
      sim::cell::table_tcp(kDefaultTablePlacement, sim::cell::tcp_transform(kDefaultTablePlacement, {0.2, 0.2, 0.1, 4.0}));
  EXPECT_NEAR(back.jaw_yaw, 4.0 - 2.0 * kPi, 1e-9);
}

TEST(CellLayout, HomeJointsPutTheTcpAtTheHome) {
  const Vector6d q = sim::cell::home_joints();
  const Eigen::Isometry3d at = ArmKinematics().forward(q);
  const Eigen::Isometry3d want = sim::cell::tcp_transform(kDefaultTablePlacement, kDefaultHome);
  EXPECT_LT((at.translation() - want.translation()).norm(), 1e-6);
  EXPECT_TRUE(at.linear().isApprox(want.linear(), 1e-6));
  EXPECT_GT(q[2], 0.0);  // elbow up
}

// Walks the straight line from `from` to `to` as KinematicArm's moveL check does; the joints at
// its end, or nothing where it cannot be followed.
std::optional<Vector6d> walk(const ArmKinematics& kinematics, Vector6d q, const Eigen::Isometry3d& from,
                             const Eigen::Isometry3d& to) {
  const Eigen::Vector3d delta = to.translation() - from.translation();
  const Eigen::Quaterniond r0(from.linear()), r1(to.linear());
  const int steps = std::max(1, static_cast<int>(std::ceil(std::max(delta.norm() / 0.005, r0.angularDistance(r1) / 0.02))));
  sim::program::IkOptions options;
  options.max_iterations = 100;
  for (int k = 1; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = from.translation() + f * delta;
    pose.linear() = r0.slerp(f, r1).toRotationMatrix();
    const sim::program::IkSolution s = kinematics.inverse(pose, q, options);
    if (!s.converged) return std::nullopt;
    for (std::size_t i = 0; i < 6; ++i) {
      if (std::abs(s.q[i] - q[i]) > 0.5 || std::abs(s.q[i]) > 2.0 * kPi) return std::nullopt;
    }
    q = s.q;
  }
  return q;
}

TEST(CellLayout, TheArmReachesTheWorkspaceAndTheBinAlongStraightLines) {
  const ArmKinematics kinematics;
  const auto pose = [](double x, double y, double z, double yaw) {
    return sim::cell::tcp_transform(kDefaultTablePlacement, {x, y, z, yaw});
  };
  const Eigen::Isometry3d home = pose(kDefaultHome.x, kDefaultHome.y, kDefaultHome.z, kDefaultHome.jaw_yaw);
  const Eigen::Isometry3d bin = pose(0.85, 0.25, 0.15, 0.0);
  const Vector6d home_q = sim::cell::home_joints();
  int points = 0;
  for (const double yaw : {0.0, kPi / 2, -kPi / 2}) {
    for (int i = 0; i <= 7; ++i) {
      for (int j = 0; j <= 5; ++j) {
        const double x = 0.1 * i, y = 0.1 * j;
        char where[64];
        std::snprintf(where, sizeof where, "(%.2f, %.2f) jaw yaw %.2f", x, y, yaw);
        // Home, down through every height to the lowest, over to the bin and home again.
        std::optional<Vector6d> q = walk(kinematics, home_q, home, pose(x, y, 0.35, yaw));
        ASSERT_TRUE(q) << "home to above " << where;
        q = walk(kinematics, *q, pose(x, y, 0.35, yaw), pose(x, y, 0.002, yaw));
        ASSERT_TRUE(q) << "down at " << where;
        q = walk(kinematics, *q, pose(x, y, 0.002, yaw), bin);
        ASSERT_TRUE(q) << "to the bin from " << where;
        ASSERT_TRUE(walk(kinematics, *q, bin, home)) << "home from the bin after " << where;
        // Corner to opposite corner along the table, low: the longest lines a push or a carry makes.
        q = walk(kinematics, home_q, home, pose(x, y, 0.002, yaw));
        ASSERT_TRUE(q) << "home straight down to " << where;
        ASSERT_TRUE(walk(kinematics, *q, pose(x, y, 0.002, yaw), pose(0.7 - x, 0.5 - y, 0.002, yaw)))
            << "across the table from " << where;
        ++points;
      }
    }
  }
  EXPECT_EQ(points, 3 * 8 * 6);
}

}  // namespace
}  // namespace pushmog
