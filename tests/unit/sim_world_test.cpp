// The physics world executing plan steps: small hand-made tables, each a few seconds of
// simulation at most.
#include <gtest/gtest.h>

#include <cmath>

#include "pushmog/planner/policy.hpp"
#include "pushmog/sim/actions.hpp"
#include "pushmog/sim/observer.hpp"
#include "pushmog/sim/sim_world.hpp"
#include "scene_builders.hpp"

namespace {

using namespace pushmog;
using pushmog::testing::scene_of;
using pushmog::testing::square;

planner::PlanOptions options_for(planner::Policy policy) {
  planner::PlanOptions options;
  options.policy = policy;
  return options;
}

TEST(SimWorld, ObjectsAtRestStayWhereTheyWerePut) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.4, 0.25}, 0.035, 0.02)});
  sim::SimWorld world(scene, {}, {});
  const sim::BodyPose before = world.object_pose(0);
  world.wait(2.0);
  const sim::BodyPose after = world.object_pose(0);
  EXPECT_NEAR(after.position.x, 0.2, 1e-4);
  EXPECT_NEAR(after.position.y, 0.2, 1e-4);
  EXPECT_NEAR(std::hypot(after.position.x - before.position.x, after.position.y - before.position.y), 0.0, 1e-5);
  EXPECT_LT(after.tilt(), 1e-3);
}

TEST(SimWorld, ObservationGivesTheFootprintsBackWithTheirIds) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.4, 0.25}, 0.035, 0.02)});
  sim::SimWorld world(scene, {}, {});
  sim::Observer observer({}, 1);
  const sim::Observation seen = observer.observe(world);
  ASSERT_EQ(seen.scene.objects.size(), 2u);
  EXPECT_EQ(seen.scene.objects[1].id, "b");
  EXPECT_EQ(seen.scene.objects[0].polygon.size(), 4u);
  EXPECT_NEAR(seen.scene.objects[0].polygon.area(), 0.03 * 0.03, 1e-6);
  EXPECT_NEAR(seen.scene.objects[1].height, 0.02, 1e-4);
  EXPECT_EQ(seen.overlaps_resolved, 0);
}

TEST(SimWorld, OneObjectIsLiftedAlone) {
  const planner::Scene scene = scene_of({square("a", {0.3, 0.2}, 0.03)});
  sim::SimWorld world(scene, {}, {});
  sim::Observer observer({}, 1);
  const sim::Observation seen = observer.observe(world);
  const planner::Plan plan = planner::make_plan(seen.scene, options_for(planner::Policy::sog));
  ASSERT_EQ(plan.steps.size(), 1u);
  const sim::GraspReport report =
      sim::execute_grasp(world, seen, std::get<planner::GraspStep>(plan.steps[0]));
  EXPECT_EQ(report.lifted, (std::vector<std::size_t>{0}));
  EXPECT_FALSE(world.on_table(0));
  EXPECT_TRUE(observer.observe(world).scene.objects.empty());
}

TEST(SimWorld, PadsClosingOnNothingLiftNothing) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03)});
  sim::SimWorld world(scene, {}, {});
  sim::Observer observer({}, 1);
  const sim::Observation seen = observer.observe(world);
  planner::GraspStep empty_table;
  empty_table.objects = {0};
  empty_table.center = {0.45, 0.3};
  empty_table.jaw_opening = 0.085;
  empty_table.expected_count = 1;
  const sim::GraspReport report = sim::execute_grasp(world, seen, empty_table);
  EXPECT_TRUE(report.lifted.empty());
  EXPECT_TRUE(report.disturbed.empty());
  EXPECT_TRUE(world.on_table(0));
}

// Three squares close together: the planner pushes c toward a past b's corner, a path it says
// is clear; in physics nothing but the pushed object moves more than 1 mm.
TEST(SimWorld, APushThePlannerSaysIsClearDisturbsNothing) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.26, 0.2}, 0.03),
                                         square("c", {0.235, 0.245}, 0.025, 0.02)});
  sim::SimWorld world(scene, {}, {});
  sim::Observer observer({}, 1);
  const sim::Observation seen = observer.observe(world);
  const planner::Plan plan = planner::make_plan(seen.scene, options_for(planner::Policy::push_mog));
  int pushes = 0;
  for (const planner::Step& step : plan.steps) {
    const auto* push = std::get_if<planner::PushStep>(&step);
    if (!push) break;
    ++pushes;
    sim::DisturbanceThresholds strict;
    strict.displacement = 0.001;
    const sim::PushReport report = sim::execute_push(world, seen, *push, strict);
    EXPECT_TRUE(report.disturbed.empty()) << "push of " << world.object_id(report.object) << " moved "
                                          << world.object_id(report.disturbed.front().object);
    EXPECT_LT(planner::norm(report.displacement - report.predicted_displacement), 0.002);
  }
  EXPECT_GE(pushes, 1);
}

}  // namespace
