// The api's shapes for the service routes: deadline_ms, the /v1/grasps request and the
// /v1/clusters and /v1/pushes answers.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "pushmog/api/errors.hpp"
#include "pushmog/api/grasps_request.hpp"
#include "pushmog/api/plan_json.hpp"
#include "pushmog/api/scene_json.hpp"
#include "pushmog/api/scene_request.hpp"
#include "scene_builders.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::json;
using Problems = std::vector<std::pair<std::string, std::string>>;

// The example scene (tests/data/scene-small.json): objects a, b, c.
Json example() {
  return Json::parse(R"({"objects": [
      {"id": "a", "polygon": [[0.185, 0.185], [0.215, 0.185], [0.215, 0.215], [0.185, 0.215]], "height": 0.03},
      {"id": "b", "polygon": [[0.25, 0.184], [0.282, 0.184], [0.282, 0.216], [0.25, 0.216], [0.244, 0.2]], "height": 0.025},
      {"id": "c", "polygon": [[0.44, 0.29], [0.465, 0.292], [0.47, 0.31], [0.452, 0.322], [0.436, 0.308]], "height": 0.035}]})");
}

template <typename Parse>
Problems problems_of(Parse&& parse) {
  try {
    parse();
  } catch (const ValidationError& invalid) {
    Problems problems;
    for (const FieldError& error : invalid.errors()) problems.emplace_back(error.pointer, error.message);
    return problems;
  }
  return {};
}

Problems scene_problems(const Json& request) {
  return problems_of([&] { parse_scene_request_text(request.dump()); });
}

Problems grasps_problems(const Json& request) {
  return problems_of([&] { parse_grasps_request_text(request.dump()); });
}

TEST(DeadlineMs, IsOptionalAndReadInMilliseconds) {
  EXPECT_FALSE(parse_scene_request(example()).deadline.has_value());
  Json request = example();
  request["deadline_ms"] = 250;
  EXPECT_EQ(parse_scene_request(request).deadline, std::chrono::milliseconds(250));
  request["deadline_ms"] = 600'000;
  EXPECT_EQ(parse_scene_request(request).deadline, std::chrono::milliseconds(600'000));
}

TEST(DeadlineMs, OutOfRangeOrNotAnIntegerIsRefused) {
  const Problems refused{{"/deadline_ms", "must be an integer in [1, 600000] (milliseconds)"}};
  for (const Json& value : {Json(0), Json(-5), Json(600'001), Json(1.5), Json("100"), Json(nullptr)}) {
    Json request = example();
    request["deadline_ms"] = value;
    EXPECT_EQ(scene_problems(request), refused) << value.dump();
  }
}

TEST(DeadlineMs, LimitIsConfigurable) {
  Limits limits;
  limits.max_deadline_ms = 10;
  Json request = example();
  request["deadline_ms"] = 11;
  EXPECT_EQ(problems_of([&] { parse_scene_request(request, limits); }),
            (Problems{{"/deadline_ms", "must be an integer in [1, 10] (milliseconds)"}}));
}

TEST(DeadlineMs, RoundTripsThroughTheWireForm) {
  Json request = example();
  request["deadline_ms"] = 40;
  const SceneRequest read = parse_scene_request(request);
  EXPECT_EQ(scene_request_to_json(read).at("deadline_ms"), 40);
  EXPECT_EQ(parse_scene_request(Json::parse(scene_request_to_json(read).dump())).deadline, read.deadline);
  EXPECT_FALSE(scene_request_to_json(parse_scene_request(example())).contains("deadline_ms"));
}

TEST(GraspsRequest, ClusterIdsBecomeObjectIndices) {
  Json request = example();
  request["clusters"] = Json::parse(R"([["c"], ["b", "a"]])");
  request["deadline_ms"] = 100;
  const GraspsRequest read = parse_grasps_request(request);
  EXPECT_EQ(read.clusters, (std::vector<std::vector<int>>{{2}, {1, 0}}));
  EXPECT_EQ(read.scene.scene.objects.size(), 3u);
  EXPECT_EQ(read.scene.deadline, std::chrono::milliseconds(100));
}

TEST(GraspsRequest, ObjectsInNoClusterAreAllowed) {
  Json request = example();
  request["clusters"] = Json::parse(R"([["b"]])");
  EXPECT_EQ(parse_grasps_request(request).clusters, (std::vector<std::vector<int>>{{1}}));
}

TEST(GraspsRequest, ClustersAreRequiredAndMustBeArrays) {
  EXPECT_EQ(grasps_problems(example()), (Problems{{"/clusters", "required field missing"}}));
  Json request = example();
  request["clusters"] = "a";
  EXPECT_EQ(grasps_problems(request), (Problems{{"/clusters", "must be an array of arrays of object ids"}}));
  request["clusters"] = Json::parse(R"([["a"], "b", [], [3]])");
  EXPECT_EQ(grasps_problems(request), (Problems{{"/clusters/1", "must be an array of object ids"},
                                                {"/clusters/2", "must name at least one object"},
                                                {"/clusters/3/0", "must be an object id (a string)"}}));
}

TEST(GraspsRequest, UnknownAndRepeatedIdsAreNamed) {
  Json request = example();
  request["clusters"] = Json::parse(R"([["a", "b"], ["zz"], ["c", "a"], ["c"]])");
  EXPECT_EQ(grasps_problems(request), (Problems{{"/clusters/1/0", "unknown object id \"zz\""},
                                                {"/clusters/2/1", "object \"a\" is already at /clusters/0/0"},
                                                {"/clusters/3/0", "object \"c\" is already at /clusters/2/0"}}));
}

TEST(GraspsRequest, LongUnknownIdsAreNotEchoed) {
  Json request = example();
  request["clusters"] = Json::array({Json::array({std::string(10'000, 'x')})});
  EXPECT_EQ(grasps_problems(request), (Problems{{"/clusters/0/0", "longer than 256 bytes"}}));
}

TEST(GraspsRequest, SceneAndClusterProblemsComeTogether) {
  Json request = example();
  request["objects"][1]["height"] = 0;
  request["colour"] = "red";
  request["clusters"] = Json::parse(R"([["b"], ["q"]])");
  EXPECT_EQ(grasps_problems(request), (Problems{{"/colour", "unknown field"},
                                                {"/objects/1/height", "must be a positive number (metres)"},
                                                {"/clusters/1/0", "unknown object id \"q\""}}));
}

TEST(GraspsRequest, NoIdsToCheckAgainstWhenObjectsIsUnusable) {
  Json request = Json::parse(R"({"objects": 7, "clusters": [["a"]]})");
  EXPECT_EQ(grasps_problems(request), (Problems{{"/objects", "must be an array"}}));
}

TEST(GraspsRequest, ClustersFieldIsUnknownToThePlainSceneRequest) {
  Json request = example();
  request["clusters"] = Json::parse(R"([["a"]])");
  EXPECT_EQ(scene_problems(request), (Problems{{"/clusters", "unknown field"}}));
}

TEST(StageJson, ClustersAnswer) {
  const planner::Scene scene = testing::example_scene();
  const planner::Plan plan = testing::example_plan();
  const auto answer = clusters_to_json(scene, planner::Policy::mog, plan.clusters, 0.1234567);
  EXPECT_EQ(answer.dump(), R"({"policy":"mog","clusters":[{"id":0,"objects":["a","b"],"grasp_diameter":0.062},)"
                           R"({"id":1,"objects":["c"],"grasp_diameter":0.030941}],)"
                           R"("metrics":{"clusters":2,"planning_ms":0.123457}})");
}

TEST(StageJson, PushesAnswerHoldsThePushStepsAsThePlanWritesThem) {
  const planner::Scene scene = testing::example_scene();
  const planner::Plan plan = testing::example_plan();
  const auto answer = pushes_to_json(scene, planner::Policy::push_mog, plan, 0.5);
  const auto full = plan_to_json(scene, plan, {});
  EXPECT_EQ(answer.at("policy"), "push-mog");
  EXPECT_EQ(answer.at("clusters"), full.at("clusters"));
  ASSERT_EQ(answer.at("pushes").size(), 1u);
  EXPECT_EQ(answer.at("pushes").at(0), full.at("steps").at(0));
  EXPECT_EQ(answer.at("metrics").dump(), R"({"clusters":2,"pushes":1,"planning_ms":0.5})");
  std::vector<std::string> keys;
  for (const auto& [key, value] : answer.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"policy", "clusters", "pushes", "metrics"}));
}

}  // namespace
}  // namespace pushmog::api
