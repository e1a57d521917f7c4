#include "pushmog/planner/fork_push.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "scene_builders.hpp"

using namespace pushmog::planner;
using pushmog::testing::example_scene;
using pushmog::testing::scene_of;
using pushmog::testing::square;

namespace {

constexpr double kGap = 0.0255, kThick = 0.008;

ConvexPolygon random_polygon(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int k = 3 + static_cast<int>(u(rng) * 6);
  std::vector<double> angles(k);
  for (double& a : angles) a = u(rng) * 2 * std::numbers::pi;
  std::sort(angles.begin(), angles.end());
  std::vector<Vec2> pts;
  const double r = 0.015 + 0.03 * u(rng);
  for (double a : angles) pts.push_back(Vec2{0.3, 0.2} + unit_vector(a) * (r * (0.7 + 0.3 * u(rng))));
  return convex_hull(pts);
}

}  // namespace

TEST(ForkPush, ExampleScenePushIsTheHandWorkedOne) {
  const Scene s = example_scene();
  const World world(s);
  const int group[] = {0};
  const PushResult r = plan_fork_push(world, 1, s.objects[0].polygon.centroid(), group, Gripper{}, PushParams{});
  ASSERT_EQ(r.outcome, PushOutcome::pushed);
  const PushStep& p = *r.step;
  EXPECT_NEAR(p.start.x, 0.298, 1e-9);
  EXPECT_NEAR(p.start.y, 0.2, 1e-9);
  EXPECT_NEAR(p.end.x, 0.266, 1e-9);
  EXPECT_NEAR(p.end.y, 0.2, 1e-9);
  EXPECT_NEAR(p.jaw_axis, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(p.jaw_opening, 0.0255, 1e-12);
  EXPECT_NEAR(p.contact_travel, 0.005, 1e-12);
  EXPECT_NEAR(p.object_travel, 0.027, 1e-9);
  EXPECT_NEAR(p.object_pose_after.position.x, 0.237457, 1e-6);
  EXPECT_NEAR(p.object_pose_after.position.y, 0.2, 1e-9);
  EXPECT_EQ(p.object_pose_after.yaw, 0.0);
}

TEST(ForkPush, VertexBetweenThePadsIsBalancedOffCentre) {
  // A triangle whose back is a vertex: the pads touch its two back edges at once, and for a
  // lopsided vertex only an offset centre makes both touch together.
  const ConvexPolygon tri = ConvexPolygon::from_points(std::vector<Vec2>{{0.0, 0.0}, {0.05, -0.02}, {0.05, 0.03}});
  const Vec2 push{1.0, 0.0};
  const auto s = balanced_lateral_offset(tri, push, kGap, kThick, 0.002, 1e-9);
  ASSERT_TRUE(s.has_value());
  const PadContacts c = pad_contacts(tri, push, *s, kGap, kThick);
  EXPECT_NEAR(c.left, c.right, 1e-9);
  EXPECT_LE(std::abs(*s), 0.5 * kGap - 0.002);
  EXPECT_GT(std::abs(*s), 1e-4);
}

TEST(ForkPush, ObjectNarrowerThanTheGapCannotBeForkPushed) {
  const ConvexPolygon thin = ConvexPolygon::rectangle({0.1, 0.1}, 0.0, 0.02, 0.01);  // 20 mm across
  EXPECT_FALSE(balanced_lateral_offset(thin, {1.0, 0.0}, kGap, kThick, 0.002, 1e-7).has_value());
}

TEST(ForkPush, BalancedOffsetsOnRandomPolygonsTouchWithBothPads) {
  std::mt19937_64 rng(11);
  int found = 0, none = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const ConvexPolygon p = random_polygon(rng);
    const Vec2 dir = unit_vector(std::uniform_real_distribution<double>(0, 2 * std::numbers::pi)(rng));
    const auto s = balanced_lateral_offset(p, dir, kGap, kThick, 0.002, 1e-9);
    // The imbalance right - left is monotone in the offset: check it on a fine scan, and that
    // no balanced point is missed where the scan sees it change sign. (One found is checked by
    // its contacts: it may lie closer to where a pad slides off an edge than the scan's step.)
    double previous = -std::numeric_limits<double>::infinity();
    bool negative = false, positive = false, zero = false;
    for (int k = 0; k <= 400; ++k) {
      const double off = -(0.5 * kGap - 0.002) + k * (kGap - 0.004) / 400;
      const PadContacts c = pad_contacts(p, dir, off, kGap, kThick);
      if (std::isinf(c.left) && std::isinf(c.right)) continue;
      const double h = c.right - c.left;
      EXPECT_GE(h, previous - 1e-12) << "trial " << trial;
      previous = h;
      if (std::isinf(h)) continue;  // one pad misses: its side jumps to infinity, past any balance
      negative |= h < -1e-9;
      positive |= h > 1e-9;
      zero |= std::abs(h) <= 1e-9;
    }
    if (s) {
      ++found;
      const PadContacts c = pad_contacts(p, dir, *s, kGap, kThick);
      EXPECT_NEAR(c.left, c.right, 1e-9) << "trial " << trial;
      EXPECT_TRUE(std::isfinite(c.left));
    } else {
      ++none;
      EXPECT_FALSE(zero) << "trial " << trial;
      EXPECT_FALSE(negative && positive) << "trial " << trial;
    }
  }
  std::cout << "balanced offsets: " << found << " found, " << none << " none\n";
  EXPECT_GT(found, 1000);
}

TEST(ForkPush, StopsShortOfAnObstacleInTheWay) {
  // b is pushed toward a along -x, but c sits in the path first.
  const Scene s = scene_of({square("a", {0.1, 0.2}, 0.03), square("b", {0.3, 0.2}, 0.03),
                            square("c", {0.2, 0.2}, 0.03)});
  const World world(s);
  const int group[] = {0};
  const PushResult r = plan_fork_push(world, 1, s.objects[0].polygon.centroid(), group, Gripper{}, PushParams{});
  ASSERT_EQ(r.outcome, PushOutcome::pushed);
  // b's left face at 0.285 stops 2 mm short of c's right face at 0.215.
  EXPECT_NEAR(r.step->object_travel, 0.285 - 0.215 - 0.002, 1e-9);
}

TEST(ForkPush, BlockedWhenThePadsWouldLandOnANeighbour) {
  // Something right behind b leaves no room for the pads.
  const Scene s = scene_of({square("a", {0.1, 0.2}, 0.03), square("b", {0.2, 0.2}, 0.03),
                            square("c", {0.232, 0.2}, 0.03)});
  const World world(s);
  const int group[] = {0};
  PushParams straight;
  straight.direction_steps = 0;
  EXPECT_EQ(plan_fork_push(world, 1, s.objects[0].polygon.centroid(), group, Gripper{}, straight).outcome,
            PushOutcome::blocked);
}

TEST(ForkPush, AlreadyTouchingTheGroupNeedsNoPush) {
  const Scene s = scene_of({square("a", {0.1, 0.2}, 0.03), square("b", {0.1325, 0.2}, 0.03)});
  const World world(s);
  const int group[] = {0};
  EXPECT_EQ(plan_fork_push(world, 1, s.objects[0].polygon.centroid(), group, Gripper{}, PushParams{}).outcome,
            PushOutcome::already_close);
}

TEST(ForkPush, NeverPushesOutOfTheWorkspace) {
  // The target lies beyond the workspace edge: the push must stop at the edge.
  const Scene s = scene_of({square("a", {0.1, 0.2}, 0.03)}, {{0.0, 0.0}, {0.6, 0.4}});
  const World world(s);
  const int group[] = {0};
  const PushResult r = plan_fork_push(world, 0, {-0.2, 0.2}, group, Gripper{}, PushParams{});
  ASSERT_EQ(r.outcome, PushOutcome::pushed);
  EXPECT_NEAR(r.step->object_travel, 0.085, 1e-9);
}
