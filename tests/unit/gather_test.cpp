// The gather policy's parts on hand-built tables: the pair's geometry along an axis (meeting
// point, extent, the chain rule's margin), the layout of one pair (push and grasp), the grasp of
// a pair as it lies, and the matching.
#include "pushmog/planner/gather.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "plan_invariants.hpp"
#include "pushmog/planner/clustering.hpp"
#include "pushmog/planner/fork_push.hpp"
#include "pushmog/planner/grasp_planner.hpp"
#include "pushmog/planner/policy.hpp"
#include "scene_builders.hpp"

using namespace pushmog::planner;
using pushmog::testing::plan_violations;
using pushmog::testing::scene_of;
using pushmog::testing::square;

namespace {

ConvexPolygon square_polygon(Vec2 center, double side, double turn = 0.0) {
  const auto spec = square("s", center, side);
  return ConvexPolygon::from_points(spec.polygon).rotated(turn, center);
}

// "s3": GCC 12 warns (-Wrestrict, a false positive) on a literal + std::to_string at -O2.
std::string named(char prefix, int k) { return std::string(1, prefix).append(std::to_string(k)); }

PlanOptions gather_options() {
  PlanOptions o;
  o.policy = Policy::gather;
  return o;
}

Scene row_of_six_squares() {
  std::vector<ObjectSpec> specs;
  for (int k = 0; k < 6; ++k) specs.push_back(square(named('s', k), {0.06 + 0.09 * k, 0.2}, 0.03));
  return scene_of(specs);
}

}  // namespace

TEST(PairGeometry, TwoSquaresFaceToFaceShareTheWholePadWidth) {
  const ConvexPolygon a = square_polygon({0.1, 0.1}, 0.03);
  const ConvexPolygon m = square_polygon({0.2, 0.1}, 0.03);
  const Gripper gripper;
  const PairGeometry g = pair_geometry(a, m, {1.0, 0.0}, 0.002, 0.0005, gripper);
  EXPECT_NEAR(g.meeting.x, 0.1 + 0.03 + 0.002, 1e-12);
  EXPECT_NEAR(g.meeting.y, 0.1, 1e-12);
  EXPECT_NEAR(g.extent, 0.062, 1e-12);
  // Both outer faces flush with the pads, the inner faces flush with each other: every line
  // along the axis within the pads' width carries the squeeze.
  EXPECT_NEAR(g.margin, gripper.pad_width, 1e-9);
}

TEST(PairGeometry, CornersLeaveOnlyTheContactBand) {
  const ConvexPolygon a = square_polygon({0.1, 0.1}, 0.03, std::numbers::pi / 4);
  const ConvexPolygon m = square_polygon({0.2, 0.1}, 0.03, std::numbers::pi / 4);
  const double band = 0.0005;
  const PairGeometry g = pair_geometry(a, m, {1.0, 0.0}, 0.0, band, Gripper{});
  // Corner to corner: each contact is the corner and the boundary within the band of it.
  EXPECT_GT(g.margin, 0.0);
  EXPECT_LT(g.margin, 4.0 * band);
  EXPECT_NEAR(g.extent, 2.0 * 0.03 * std::numbers::sqrt2, 1e-9);
}

TEST(PairGeometry, CornersOnOppositeSidesOfTheLineHaveNoCommonBand) {
  // The mover meets the anchor's face with a corner 8 mm to one side of the axis line and the far
  // pad with a corner 8 mm to the other: no one line carries the squeeze through both, and the
  // margin says how far apart the two contacts lie.
  const ConvexPolygon a = square_polygon({0.1, 0.1}, 0.03);
  const ConvexPolygon m = ConvexPolygon::from_points(
      std::vector<Vec2>{{0.185, 0.108}, {0.2, 0.088}, {0.215, 0.092}, {0.2, 0.112}});
  const PairGeometry g = pair_geometry(a, m, {1.0, 0.0}, 0.0, 0.0005, Gripper{});
  EXPECT_LT(g.margin, -0.014);
  EXPECT_GT(g.margin, -0.017);
}

TEST(PairAxes, EveryAxisFitsTheOpeningAndTheBestComeFirst) {
  const PlanOptions o = gather_options();
  for (int k = 0; k < 24; ++k) {
    const ConvexPolygon a = square_polygon({0.1, 0.1}, 0.026 + 0.0002 * k, 0.13 * k);
    const ConvexPolygon m = square_polygon({0.16 + 0.004 * k, 0.12}, 0.028, -0.21 * k);
    const std::vector<PairGeometry> axes = pair_axes(a, m, o);
    ASSERT_FALSE(axes.empty()) << k;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      EXPECT_LE(axes[i].extent + 2.0 * o.gather.min_pad_clearance, o.gripper.max_opening + 1e-12);
      if (i > 0) {
        EXPECT_GE(axes[i - 1].margin, axes[i].margin);
      }
      // The meeting point lies on the axis line through the anchor's centroid.
      EXPECT_NEAR(cross(axes[i].direction, axes[i].meeting - a.centroid()), 0.0, 1e-12);
    }
    const auto shortest = shortest_gathering_push(a, m, o);
    ASSERT_TRUE(shortest) << k;
    EXPECT_GT(*shortest, 0.0);
  }
}

TEST(PairAxes, APairWiderThanTheOpeningHasNone) {
  const PlanOptions o = gather_options();
  const ConvexPolygon a = square_polygon({0.1, 0.1}, 0.045);
  const ConvexPolygon m = square_polygon({0.2, 0.1}, 0.045);
  EXPECT_TRUE(pair_axes(a, m, o).empty());
  EXPECT_FALSE(shortest_gathering_push(a, m, o));
}

TEST(LayOutPair, ThePushEndsAtTheMeetingPointAndTheWorldIsUnchanged) {
  const Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.3, 0.23}, 0.03)});
  World world(scene);
  const PlanOptions o = gather_options();
  const std::vector<double> d_star = minimum_grasp_diameters(scene);
  const auto layout = lay_out_pair(world, 0, 1, d_star, o);
  ASSERT_TRUE(layout);
  EXPECT_EQ(layout->anchor, 0);
  EXPECT_EQ(layout->mover, 1);
  ASSERT_EQ(layout->pushes.size(), 1u);
  EXPECT_NEAR(norm(layout->pushes.back().object_pose_after.position - layout->geometry.meeting), 0.0, 1e-9);
  EXPECT_GT(layout->seconds, o.gather.push_base_seconds);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(world.polygon(static_cast<int>(i)).vertices(), scene.objects[i].polygon.vertices());
  }
  // At the predicted poses the grasp passes the ISRR filters with both as targets.
  world.translate(1, layout->pushes.back().object_pose_after.position - world.polygon(1).centroid());
  const int both[] = {0, 1};
  const auto check = check_grasp(world, layout->grasp, both, d_star, o.gripper, o.grasp);
  ASSERT_TRUE(check);
  EXPECT_EQ(check->targets, std::vector<int>({0, 1}));
}

TEST(LayOutPair, AWallBetweenThemLeavesNoLayout) {
  std::vector<ObjectSpec> specs{square("a", {0.1, 0.2}, 0.03), square("b", {0.3, 0.2}, 0.03)};
  for (int k = 0; k < 9; ++k) specs.push_back(square(named('w', k), {0.2, 0.04 + 0.04 * k}, 0.035));
  const Scene scene = scene_of(specs);
  World world(scene);
  const std::vector<double> d_star = minimum_grasp_diameters(scene);
  EXPECT_FALSE(lay_out_pair(world, 0, 1, d_star, gather_options()));
  EXPECT_FALSE(lay_out_pair(world, 1, 0, d_star, gather_options()));
}

TEST(LayOutPair, AMoverThePadsCannotTakeTowardItsPartnerGoesThereInTwoPushes) {
  ConvexPolygon tri = ConvexPolygon::from_points(std::vector<Vec2>{{0.0, -0.02}, {0.03, 0.02}, {-0.012, 0.018}});
  tri = tri.rotated(std::numbers::pi / 6, tri.centroid()).translated(Vec2{0.3, 0.2} - tri.centroid());
  const PlanOptions o = gather_options();
  ASSERT_FALSE(fork_offset(tri, {-1.0, 0.0}, o.gripper, o.push)) << "the direct way must be closed for this test";
  const Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), {"t", tri.vertices(), 0.03}});
  World world(scene);
  const auto layout = lay_out_pair(world, 0, 1, minimum_grasp_diameters(scene), o);
  ASSERT_TRUE(layout);
  ASSERT_EQ(layout->pushes.size(), 2u);
  EXPECT_NEAR(norm(layout->pushes[1].object_pose_after.position - layout->geometry.meeting), 0.0, 1e-9);
  // Two pushes take longer than the trip the pair saves with the bench's times: the plan gathers
  // the pair the other way round, the square pushed once against the triangle. With pushes half
  // as dear the two pushes are worth it, and the plan makes them.
  const Plan dear = make_plan(scene, o);
  EXPECT_EQ(dear.metrics.trips, 1);
  EXPECT_EQ(dear.metrics.pushes, 1);
  EXPECT_EQ(std::get<PushStep>(dear.steps.front()).object, 0);
  PlanOptions cheap = o;
  cheap.gather.push_base_seconds = 3.0;
  const Plan plan = make_plan(scene, cheap);
  const auto bad = plan_violations(scene, cheap, plan);
  ASSERT_TRUE(bad.empty()) << bad.front();
  EXPECT_EQ(plan.metrics.pushes, 2);
  EXPECT_EQ(plan.metrics.trips, 1);
}

TEST(PairGrasp, TwoTouchingSquaresAreTakenAlongTheirLine) {
  const Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.2305, 0.2}, 0.03)});
  const World world(scene);
  const auto g = pair_grasp(world, 0, 1, minimum_grasp_diameters(scene), gather_options());
  ASSERT_TRUE(g);
  EXPECT_EQ(g->objects, std::vector<int>({0, 1}));
  EXPECT_EQ(g->expected_count, 2);
  // Along their line, within the first 1 mm step of centroid offset (robustness decides inside it).
  const Vec2 across = perp(unit_vector(g->jaw_axis));
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(std::abs(dot(world.polygon(i).centroid() - g->center, across)), 0.001);
  }
  EXPECT_LT(std::min(g->jaw_axis, std::numbers::pi - g->jaw_axis), 0.05);
}

TEST(PairGrasp, APairThatCannotBeCentredOnTheJawLineIsNotTaken) {
  // Side by side along y, too long together for any axis through both along x, and too far
  // apart across x for an axis along y to keep both centroids near the jaw line.
  const Scene scene = scene_of({{"a", {{0.1, 0.1}, {0.14, 0.1}, {0.14, 0.13}, {0.1, 0.13}}, 0.03},
                                {"b", {{0.125, 0.1305}, {0.165, 0.1305}, {0.165, 0.1605}, {0.125, 0.1605}}, 0.03}});
  const World world(scene);
  PlanOptions o = gather_options();
  o.gather.max_grasp_offset = 0.004;
  EXPECT_FALSE(pair_grasp(world, 0, 1, minimum_grasp_diameters(scene), o));
  o.gather.max_grasp_offset = 0.02;
  EXPECT_TRUE(pair_grasp(world, 0, 1, minimum_grasp_diameters(scene), o));
}

TEST(PairGrasp, APairGraspIsWorthItAboveAThirdChanceOfLiftingBoth) {
  EXPECT_FALSE(worth_a_pair_grasp(0.0));
  EXPECT_FALSE(worth_a_pair_grasp(0.33));
  EXPECT_TRUE(worth_a_pair_grasp(0.34));
  EXPECT_TRUE(worth_a_pair_grasp(0.97));
}

TEST(LayOutPair, TheLayoutCarriesTheLiftPredictorsChance) {
  const Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.3, 0.23}, 0.03)});
  World world(scene);
  const auto layout = lay_out_pair(world, 0, 1, minimum_grasp_diameters(scene), gather_options());
  ASSERT_TRUE(layout);
  // Two squares face to face with both centroids on the jaw line: the shipped model's best case.
  EXPECT_GT(layout->lift_probability, 0.9);
  EXPECT_LT(layout->lift_probability, 1.0);
}

TEST(MatchPairs, TheFewestPartnersGoFirstSoThatNoEndIsStranded) {
  // A - B - C - D in a row, B and C closest: pairing them first (the shortest push) would leave
  // A and D alone, each out of the other's reach.
  const Scene scene = scene_of({square("A", {0.05, 0.2}, 0.03), square("B", {0.15, 0.2}, 0.03),
                                square("C", {0.21, 0.2}, 0.03), square("D", {0.31, 0.2}, 0.03)});
  const World world(scene);
  PlanOptions o = gather_options();
  o.gather.reach = 0.12;
  const std::vector<int> all{0, 1, 2, 3};
  const auto pairs = match_pairs(world, all, minimum_grasp_diameters(scene), {}, o);
  ASSERT_EQ(pairs.size(), 2u);
  std::vector<std::pair<int, int>> got;
  for (const PairChoice& p : pairs) got.emplace_back(std::min(p.anchor, p.mover), std::max(p.anchor, p.mover));
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<std::pair<int, int>>{{0, 1}, {2, 3}}));
  // An excluded pair is not offered: without A-B, only C-D or B-C remain, and one of them is taken.
  const std::pair<int, int> no_ab[] = {{0, 1}};
  const auto fewer = match_pairs(world, all, minimum_grasp_diameters(scene), no_ab, o);
  ASSERT_EQ(fewer.size(), 1u);
  EXPECT_NE(std::min(fewer[0].anchor, fewer[0].mover), 0);
}

TEST(MatchPairs, TouchingPairsNeedNoPush) {
  const Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.2315, 0.2}, 0.03)});
  const World world(scene);
  const std::vector<int> all{0, 1};
  const auto pairs = match_pairs(world, all, minimum_grasp_diameters(scene), {}, gather_options());
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_TRUE(pairs[0].in_place);
  EXPECT_EQ(pairs[0].seconds, 0.0);
}

TEST(GatherPolicy, ARowOfSquaresIsTakenInPairs) {
  const Scene scene = row_of_six_squares();
  const PlanOptions o = gather_options();
  const Plan plan = make_plan(scene, o);
  const auto bad = plan_violations(scene, o, plan);
  ASSERT_TRUE(bad.empty()) << bad.front();
  EXPECT_EQ(plan.metrics.trips, 3);
  EXPECT_EQ(plan.metrics.pushes, 3);
  EXPECT_DOUBLE_EQ(plan.metrics.expected_opt, 2.0);
  EXPECT_EQ(plan_clusters(scene, o).size(), 3u);
}

// Two objects of the standard set as a bench scene placed them (seed 11, scene 2, s10 and s18).
// Gathered with the first as anchor the mover needs two pushes, dearer than the trip they save;
// the other way round one push does: the plan is that push and one grasp of both, not two
// single grasps.
TEST(GatherPolicy, ThePairIsLaidOutTheOtherWayRoundWhenTheFirstWayIsNotWorthIt) {
  const Scene scene = scene_of(
      {{"s10", {{0.537470, 0.049877}, {0.579583, 0.061251}, {0.568428, 0.090452}, {0.537644, 0.088251}}, 0.0365},
       {"s18",
        {{0.636948, 0.069005}, {0.639515, 0.060131}, {0.660605, 0.050663}, {0.668245, 0.065691}, {0.653987, 0.084701},
         {0.640812, 0.075449}},
        0.0336}},
      {{0.0, 0.0}, {0.701, 0.501}});
  const PlanOptions o = gather_options();
  const std::vector<double> d_star = minimum_grasp_diameters(scene);
  World world(scene);
  const auto first_way = lay_out_pair(world, 0, 1, d_star, o);
  ASSERT_TRUE(first_way);
  EXPECT_EQ(first_way->pushes.size(), 2u);
  EXPECT_LE(first_way->lift_probability * o.gather.trip_seconds, first_way->seconds);
  const auto other_way = lay_out_pair(world, 1, 0, d_star, o);
  ASSERT_TRUE(other_way);
  EXPECT_EQ(other_way->pushes.size(), 1u);

  const Plan plan = make_plan(scene, o);
  const auto bad = plan_violations(scene, o, plan);
  ASSERT_TRUE(bad.empty()) << bad.front();
  EXPECT_EQ(plan.metrics.trips, 1);
  EXPECT_EQ(plan.metrics.pushes, 1);
  ASSERT_EQ(plan.steps.size(), 2u);
  EXPECT_EQ(std::get<PushStep>(plan.steps[0]).object, 0);
}

TEST(GatherPolicy, AnInterruptStopsIt) {
  const Scene scene = row_of_six_squares();
  EXPECT_THROW(make_plan(scene, gather_options(), [] { return true; }), PlanningInterrupted);
  EXPECT_THROW(plan_clusters(scene, gather_options(), [] { return true; }), PlanningInterrupted);
}
