#include "pushmog/planner/policy.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "plan_invariants.hpp"
#include "scene_builders.hpp"

using namespace pushmog::planner;
using pushmog::testing::example_plan;
using pushmog::testing::example_scene;
using pushmog::testing::plan_violations;
using pushmog::testing::scene_of;
using pushmog::testing::square;

namespace {

PlanOptions with_policy(Policy p) {
  PlanOptions o;
  o.policy = p;
  return o;
}

}  // namespace

TEST(Policy, TheCheckerAcceptsTheHandWorkedExamplePlan) {
  const Scene s = example_scene();
  Plan p = example_plan();
  // Fill in what follows from the geometry: d* sums and the pose after the push.
  p.clusters[1].grasp_diameter = minimum_width(s.objects[2].polygon).width;
  auto& push = std::get<PushStep>(p.steps[0]);
  push.object_pose_after = {s.objects[1].polygon.centroid() + Vec2{-0.027, 0.0}, 0.0};
  p.clusters[0].grasp_diameter = minimum_width(s.objects[0].polygon).width + minimum_width(s.objects[1].polygon).width;
  EXPECT_NEAR(p.clusters[0].grasp_diameter, 0.062, 1e-12);
  EXPECT_NEAR(p.clusters[1].grasp_diameter, 0.030941, 1e-6);
  EXPECT_NEAR(push.object_pose_after.position.x, 0.237457, 1e-6);
  const auto bad = plan_violations(s, PlanOptions{}, p);
  EXPECT_TRUE(bad.empty()) << bad.front();
}

TEST(Policy, TheCheckerCatchesABrokenPlan) {
  const Scene s = example_scene();
  Plan p = example_plan();
  p.clusters[1].grasp_diameter = minimum_width(s.objects[2].polygon).width;
  auto& push = std::get<PushStep>(p.steps[0]);
  push.object_pose_after = {s.objects[1].polygon.centroid() + Vec2{-0.027, 0.0}, 0.0};
  push.start.y += 0.01;  // one pad now misses the flat back: not a fork push
  std::get<GraspStep>(p.steps[2]).objects = {0};  // a grasped twice, c never
  const auto bad = plan_violations(s, PlanOptions{}, p);
  EXPECT_GE(bad.size(), 3u);
}

TEST(Policy, PushMogOnTheExampleSceneMatchesTheHandWorkedPlan) {
  const Scene s = example_scene();
  const PlanOptions o = with_policy(Policy::push_mog);
  const Plan p = make_plan(s, o);
  const auto bad = plan_violations(s, o, p);
  ASSERT_TRUE(bad.empty()) << bad.front();
  ASSERT_EQ(p.clusters.size(), 2u);
  EXPECT_EQ(p.clusters[0].objects, (std::vector<int>{0, 1}));
  EXPECT_EQ(p.clusters[1].objects, (std::vector<int>{2}));
  ASSERT_EQ(p.steps.size(), 3u);
  const auto& push = std::get<PushStep>(p.steps[0]);
  EXPECT_EQ(push.object, 1);
  EXPECT_NEAR(push.start.x, 0.298, 1e-9);
  EXPECT_NEAR(push.end.x, 0.266, 1e-9);
  EXPECT_NEAR(push.object_pose_after.position.x, 0.237457, 1e-6);
  const auto& grasp = std::get<GraspStep>(p.steps[1]);
  EXPECT_EQ(grasp.objects, (std::vector<int>{0, 1}));
  EXPECT_EQ(grasp.expected_count, 2);
  EXPECT_NEAR(grasp.jaw_axis, 0.0, 1e-9);
  EXPECT_EQ(std::get<GraspStep>(p.steps[2]).objects, (std::vector<int>{2}));
  EXPECT_EQ(p.metrics.pushes, 1);
  EXPECT_EQ(p.metrics.trips, 2);
  EXPECT_DOUBLE_EQ(p.metrics.expected_opt, 1.5);
}

TEST(Policy, SogTakesOneObjectPerTripAndNeverPushes) {
  const Scene s = example_scene();
  const PlanOptions o = with_policy(Policy::sog);
  const Plan p = make_plan(s, o);
  EXPECT_TRUE(plan_violations(s, o, p).empty());
  EXPECT_EQ(p.metrics.trips, 3);
  EXPECT_EQ(p.metrics.pushes, 0);
  EXPECT_EQ(p.metrics.expected_opt, 1.0);
}

TEST(Policy, MogGraspsWhatAlreadyTouchesButDoesNotPush) {
  const Scene s = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.232, 0.2}, 0.03),
                            square("c", {0.4, 0.2}, 0.03), square("d", {0.47, 0.2}, 0.03)});
  const PlanOptions o = with_policy(Policy::mog);
  const Plan p = make_plan(s, o);
  EXPECT_TRUE(plan_violations(s, o, p).empty());
  EXPECT_EQ(p.metrics.pushes, 0);
  EXPECT_EQ(p.metrics.trips, 3);  // a+b together, c and d apart
  const Plan pm = make_plan(s, with_policy(Policy::push_mog));
  EXPECT_TRUE(plan_violations(s, with_policy(Policy::push_mog), pm).empty());
  EXPECT_EQ(pm.metrics.pushes, 1);
  EXPECT_EQ(pm.metrics.trips, 2);  // d pushed to c
}

TEST(Policy, EmptySceneGivesAnEmptyPlan) {
  const Scene s = scene_of({});
  const Plan p = make_plan(s, PlanOptions{});
  EXPECT_TRUE(p.steps.empty());
  EXPECT_EQ(p.metrics.trips, 0);
  EXPECT_EQ(p.metrics.expected_opt, 0.0);
}

TEST(Policy, ObjectTooWideForTheGripperIsReportedInfeasible) {
  const Scene s = scene_of({square("big", {0.2, 0.2}, 0.1)});
  const Plan p = make_plan(s, PlanOptions{});
  ASSERT_EQ(p.steps.size(), 1u);
  EXPECT_FALSE(std::get<GraspStep>(p.steps[0]).feasible);
  EXPECT_EQ(p.metrics.infeasible_grasps, 1);
}

TEST(Policy, BadOptionsNameTheField) {
  PlanOptions o;
  o.clustering.cut_height = -1;
  try {
    make_plan(example_scene(), o);
    FAIL() << "accepted a negative cut height";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cut_height"), std::string::npos);
  }
}

TEST(Policy, PredictedScenesFollowTheSteps) {
  const Scene s = example_scene();
  const Plan p = make_plan(s, PlanOptions{});
  const PredictedScenes ps = predict_scenes(s, p);
  ASSERT_EQ(ps.poses.size(), p.steps.size());
  EXPECT_NEAR(ps.poses[0][1].position.x, 0.237457, 1e-6);
  EXPECT_FALSE(ps.removed[0][0]);
  EXPECT_TRUE(ps.removed[1][0] && ps.removed[1][1] && !ps.removed[1][2]);
  EXPECT_TRUE(ps.removed[2][2]);
}

TEST(Scene, InvalidPolygonsAreRejectedNamingTheObjectAndReason) {
  struct Case {
    std::vector<Vec2> polygon;
    const char* reason;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases{
      {{{0.1, 0.1}, {0.2, 0.1}, {0.15, 0.12}, {0.2, 0.2}, {0.1, 0.2}}, "not convex"},
      {{{0.1, 0.1}, {0.2, 0.2}, {0.2, 0.1}, {0.1, 0.2}}, "self-intersecting"},
      {{{0.1, 0.1}, {0.2, 0.1}}, "fewer than 3"},
      {{{0.1, 0.1}, {0.2, nan}, {0.2, 0.2}}, "not a finite number"},
  };
  for (const Case& c : cases) {
    try {
      build_scene({{"ok", {{0.3, 0.3}, {0.32, 0.3}, {0.32, 0.32}}, 0.02}, {"bad", c.polygon, 0.02}},
                  {{0, 0}, {0.6, 0.4}}, {0.7, 0.2});
      FAIL() << c.reason;
    } catch (const InvalidScene& e) {
      ASSERT_EQ(e.defects().size(), 1u) << c.reason;
      EXPECT_EQ(e.defects()[0].object_index, 1);
      EXPECT_EQ(e.defects()[0].object_id, "bad");
      EXPECT_NE(e.defects()[0].message.find(c.reason), std::string::npos) << e.defects()[0].message;
      EXPECT_NE(std::string(e.what()).find("bad"), std::string::npos);
    }
  }
}

TEST(Scene, OverlapsDuplicatesAndStrayObjectsAreAllReported) {
  try {
    build_scene({square("a", {0.1, 0.1}, 0.03), square("b", {0.11, 0.1}, 0.03), square("a", {0.3, 0.3}, 0.03),
                 square("far", {0.9, 0.1}, 0.03)},
                {{0, 0}, {0.6, 0.4}}, {0.7, 0.2});
    FAIL();
  } catch (const InvalidScene& e) {
    std::string all;
    for (const auto& d : e.defects()) all += d.field + ": " + d.message + "\n";
    EXPECT_NE(all.find("id: duplicate of object 0"), std::string::npos) << all;
    EXPECT_NE(all.find("outside the workspace"), std::string::npos) << all;
  }
  try {
    build_scene({square("a", {0.1, 0.1}, 0.03), square("b", {0.11, 0.1}, 0.03)}, {{0, 0}, {0.6, 0.4}}, {0.7, 0.2});
    FAIL();
  } catch (const InvalidScene& e) {
    ASSERT_EQ(e.defects().size(), 1u);
    EXPECT_EQ(e.defects()[0].object_id, "b");
    EXPECT_NE(e.defects()[0].message.find("overlaps object 'a'"), std::string::npos);
  }
}

TEST(Policy, PlanClustersAreTheClustersThePlanWorksThrough) {
  const Scene s = example_scene();
  const auto clusters = plan_clusters(s, PlanOptions{});
  const Plan p = make_plan(s, PlanOptions{});
  ASSERT_EQ(clusters.size(), p.clusters.size());
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    EXPECT_EQ(clusters[k].id, p.clusters[k].id);
    EXPECT_EQ(clusters[k].objects, p.clusters[k].objects);
    EXPECT_EQ(clusters[k].grasp_diameter, p.clusters[k].grasp_diameter);
  }
  EXPECT_EQ(plan_clusters(s, with_policy(Policy::sog)).size(), 3u);
}

TEST(Policy, PlanGraspsTakesTheGivenClustersWithoutPushing) {
  const Scene s = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.232, 0.2}, 0.03),
                            square("c", {0.4, 0.2}, 0.03)});
  const Plan p = plan_grasps(s, {{1, 0}, {2}}, PlanOptions{});
  EXPECT_TRUE(plan_violations(s, PlanOptions{}, p).empty());
  EXPECT_EQ(p.metrics.pushes, 0);
  ASSERT_EQ(p.steps.size(), 2u);
  EXPECT_EQ(std::get<GraspStep>(p.steps[0]).objects, (std::vector<int>{0, 1}));
  // Objects left out of every cluster stay on the table, and the grasps keep clear of them.
  const Plan partial = plan_grasps(s, {{2}}, PlanOptions{});
  EXPECT_EQ(partial.metrics.trips, 1);
  EXPECT_THROW(plan_grasps(s, {{0}, {0}}, PlanOptions{}), std::invalid_argument);
  EXPECT_THROW(plan_grasps(s, {{}}, PlanOptions{}), std::invalid_argument);
  EXPECT_THROW(plan_grasps(s, {{7}}, PlanOptions{}), std::invalid_argument);
}

TEST(Policy, AnInterruptStopsPlanningBetweenClusters) {
  const Scene s = example_scene();
  int polls = 0;
  EXPECT_THROW(make_plan(s, PlanOptions{}, [&] { return ++polls > 1; }), PlanningInterrupted);
  EXPECT_EQ(polls, 2);
  EXPECT_NO_THROW(make_plan(s, PlanOptions{}, [] { return false; }));
}

TEST(Policy, AnInterruptStopsTheGraspSearchOfASingleCluster) {
  // One object, one cluster: polled before it and before the deferred objects, and every other
  // time from within its grasp search (which holds 1,000 samples per candidate here).
  const Scene s = scene_of({square("a", {0.2, 0.2}, 0.03)});
  PlanOptions o;
  o.grasp.robustness_samples = 1000;
  int polls = 0;
  const Plan whole = make_plan(s, o, [&] {
    ++polls;
    return false;
  });
  EXPECT_EQ(whole.metrics.trips, 1);
  ASSERT_GE(polls, 4);
  int calls = 0;
  EXPECT_THROW(make_plan(s, o, [&] { return ++calls == 3; }), PlanningInterrupted);
  EXPECT_EQ(calls, 3);
}
