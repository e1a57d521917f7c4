// The controller's pure parts: the configuration (the example files and every kind of mistake),
// the table frame, the jaw's yaw, the plan reader and the paper's push and grasp steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "pushmog/cell/cell_config.hpp"
#include "pushmog/cell/group_fusion.hpp"
#include "pushmog/cell/group_match.hpp"
#include "pushmog/cell/plan_view.hpp"
#include "pushmog/cell/table_frame.hpp"
#include "pushmog/cell/trip_actions.hpp"

namespace pushmog::cell {
namespace {

constexpr double kPi = std::numbers::pi;

nlohmann::json minimal() {
  return nlohmann::json::parse(R"({
    "planner": {"url": "http://127.0.0.1:8080"},
    "robot": {"host": "10.0.0.2"},
    "gripper": {"device": "/dev/ttyUSB0"},
    "camera": {"source": "v4l2:0"},
    "table": {"workspace": {"min": [0, 0], "max": [0.6, 0.4]}, "bin": [0.75, 0.2],
              "to_robot": {"translation": [-0.3, 0.2, 0.0]}},
    "home": {"position": [0.3, 0.2, 0.3]},
    "safety": {"workspace_box": {"min": [-0.5, 0.0, -0.01], "max": [0.6, 0.7, 0.6]}}
  })");
}

std::vector<std::string> problems_of(const nlohmann::json& config) {
  try {
    parse_cell_config(config);
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

bool mentions(const std::vector<std::string>& problems, const std::string& text) {
  for (const std::string& p : problems) {
    if (p.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(CellConfig, TheExampleFilesParse) {
  for (const char* name : {"sim-cell.json", "real-cell.json"}) {
    const CellConfig c = load_cell_config(std::string(PUSHMOG_CELL_CONFIG_DIR) + "/" + name);
    const TableFrame frame(c.table.to_robot);
    EXPECT_TRUE(box_contains(c.safety.box, frame.to_base(c.home.position))) << name;
    EXPECT_TRUE(box_contains(c.safety.box, frame.to_base({c.table.bin.x, c.table.bin.y, c.heights.carry}))) << name;
    for (const planner::Vec2 corner : {c.table.workspace.min, c.table.workspace.max}) {
      EXPECT_TRUE(box_contains(c.safety.box, frame.to_base({corner.x, corner.y, c.heights.table_clearance}))) << name;
    }
  }
}

TEST(CellConfig, DefaultsFillWhatIsNotGiven) {
  const CellConfig c = parse_cell_config(minimal());
  EXPECT_EQ(c.planner.input, PlanInput::image);
  EXPECT_EQ(c.safety.on_safety_stop, SafetyStopPolicy::wait);
  EXPECT_FALSE(c.safety.auto_unlock);
  EXPECT_EQ(c.robot.rtde_port, 30004);
  EXPECT_DOUBLE_EQ(c.table.to_robot.rpy[2], 0.0);
  EXPECT_EQ(c.planner.policy, "push-mog");
  EXPECT_TRUE(c.run.reobserve);
  EXPECT_DOUBLE_EQ(c.run.match_tolerance, 0.02);
  EXPECT_DOUBLE_EQ(c.run.camera_sigma, 0.001);
  EXPECT_DOUBLE_EQ(c.run.prediction_sigma, 0.001);
  EXPECT_DOUBLE_EQ(c.run.fusion_gate, 3.0);
}

TEST(CellConfig, EveryPolicyOfTheServiceIsTakenAndNoOther) {
  for (const char* policy : {"sog", "mog", "push-mog", "gather"}) {
    nlohmann::json c = minimal();
    c["planner"]["policy"] = policy;
    EXPECT_EQ(parse_cell_config(c).planner.policy, policy);
  }
  nlohmann::json c = minimal();
  c["planner"]["policy"] = "push_mog";
  EXPECT_EQ(problems_of(c),
            std::vector<std::string>{"/planner/policy: must be one of \"sog\", \"mog\", \"push-mog\", \"gather\""});
}

TEST(CellConfig, TheClosedLoopIsConfigured) {
  nlohmann::json c = minimal();
  c["run"] = {{"reobserve", false}, {"match_tolerance", 0.015}, {"camera_sigma", 0.0}, {"prediction_sigma", 0.002},
              {"fusion_gate", 2.5}};
  const CellConfig read = parse_cell_config(c);
  EXPECT_FALSE(read.run.reobserve);
  EXPECT_DOUBLE_EQ(read.run.match_tolerance, 0.015);
  EXPECT_DOUBLE_EQ(read.run.camera_sigma, 0.0);
  EXPECT_DOUBLE_EQ(read.run.prediction_sigma, 0.002);
  EXPECT_DOUBLE_EQ(read.run.fusion_gate, 2.5);
  c["run"] = {{"reobserve", "yes"}, {"match_tolerance", 0.0}, {"camera_sigma", -0.001}, {"fusion_gate", 0.0}};
  const auto problems = problems_of(c);
  EXPECT_TRUE(mentions(problems, "/run/camera_sigma: must be in")) << ::testing::PrintToString(problems);
  EXPECT_TRUE(mentions(problems, "/run/fusion_gate: must be in")) << ::testing::PrintToString(problems);
  EXPECT_TRUE(mentions(problems, "/run/reobserve: must be true or false")) << ::testing::PrintToString(problems);
  EXPECT_TRUE(mentions(problems, "/run/match_tolerance: must be in [0.001, 0.1]")) << ::testing::PrintToString(problems);
}

TEST(CellConfig, EveryMistakeIsNamedByItsPointer) {
  nlohmann::json c = minimal();
  c["planner"]["retires"] = 3;
  c["speeds"] = {{"push", -1.0}};
  c["gripper"]["speed"] = 300;
  c["safety"]["on_safety_stop"] = "ignore";
  c["table"]["workspace"]["max"] = {0.6};
  c.erase("camera");
  c["planner"]["request"] = {{"workspace", {{"min", {0, 0}}}}};
  const auto problems = problems_of(c);
  EXPECT_TRUE(mentions(problems, "/planner/retires: unknown key"));
  EXPECT_TRUE(mentions(problems, "/speeds/push: must be in"));
  EXPECT_TRUE(mentions(problems, "/gripper/speed: must be in [0, 255]"));
  EXPECT_TRUE(mentions(problems, "/safety/on_safety_stop: must be one of \"wait\", \"stop\""));
  EXPECT_TRUE(mentions(problems, "/table/workspace/max: must be an array of 2 numbers"));
  EXPECT_TRUE(mentions(problems, "/camera: is required"));
  EXPECT_TRUE(mentions(problems, "/planner/request/workspace"));
  EXPECT_EQ(problems.size(), 7u) << ::testing::PrintToString(problems);
}

TEST(CellConfig, APlannerUrlTheClientCannotUseIsRefused) {
  nlohmann::json c = minimal();
  c["planner"]["url"] = "ftp://planner:8080";
  EXPECT_TRUE(mentions(problems_of(c), "/planner/url: "));
}

TEST(CellConfig, AnInvertedBoxOrCalibrationIsRefused) {
  nlohmann::json c = minimal();
  c["safety"]["workspace_box"]["min"] = {0.7, 0.0, 0.0};
  c["gripper"]["calibration"] = {{"open_position", 240}};
  const auto problems = problems_of(c);
  EXPECT_TRUE(mentions(problems, "/safety/workspace_box: min must be below max"));
  EXPECT_TRUE(mentions(problems, "/gripper/calibration: open_position < closed_position"));
}

TEST(CellConfig, ThePlanningRequestIsCheckedAsTheServiceWillReadIt) {
  nlohmann::json c = minimal();
  c["planner"]["request"] = {{"gripper", {{"max_opening", -1.0}}}, {"calibration", {{"markers", "many"}}}};
  const auto problems = problems_of(c);
  EXPECT_TRUE(mentions(problems, "/planner/request/gripper/max_opening")) << ::testing::PrintToString(problems);
  EXPECT_TRUE(mentions(problems, "/planner/request/calibration/markers")) << ::testing::PrintToString(problems);
}

TEST(CellConfig, AFileThatIsNotJsonIsAConfigError) {
  EXPECT_THROW(load_cell_config("/nonexistent/cell.json"), ConfigError);
}

// ---- finding a trip's group in a new image

// "p" then the number appended, not "p" + ...: GCC 12 warns of a memcpy overlap that is not there.
std::string named(const char* prefix, std::size_t number) {
  std::string id = prefix;
  id += std::to_string(number);
  return id;
}

std::vector<SeenObject> seen_at(const std::vector<planner::Vec2>& centroids) {
  std::vector<SeenObject> seen;
  for (std::size_t i = 0; i < centroids.size(); ++i) seen.push_back({named("p", i + 1), centroids[i], 0.03});
  return seen;
}

// Seeded tables: objects at least 45 mm apart (more than twice the tolerance), seen again each
// within 9 mm of where it should be, some of them gone and others added far off: every object
// still there is found as itself, every one gone is missing.
TEST(MatchGroup, ObjectsNearWhereTheyShouldBeAreFoundAndTheGoneAreMissing) {
  constexpr double kTolerance = 0.02;
  std::mt19937 random(18);
  std::uniform_real_distribution<double> place(0.0, 0.6), jitter(-0.009 / std::sqrt(2.0), 0.009 / std::sqrt(2.0));
  std::bernoulli_distribution gone(0.2);
  for (int table = 0; table < 300; ++table) {
    std::vector<planner::Vec2> truth;
    while (truth.size() < 12) {
      const planner::Vec2 p{place(random), place(random)};
      if (std::all_of(truth.begin(), truth.end(), [&](planner::Vec2 q) { return planner::norm(p - q) >= 0.045; })) {
        truth.push_back(p);
      }
    }
    std::vector<PredictedObject> group;
    for (std::size_t i = 0; i < 4; ++i) group.push_back({named("o", i), truth[i], {}});
    std::vector<planner::Vec2> centroids;
    std::vector<std::string> expected_missing;
    std::vector<std::size_t> seen_index(truth.size(), 0);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (i < 4 && gone(random)) {
        expected_missing.push_back(group[i].id);
        continue;
      }
      seen_index[i] = centroids.size();
      centroids.push_back(truth[i] + planner::Vec2{jitter(random), jitter(random)});
    }
    std::shuffle(centroids.begin(), centroids.end(), random);  // perception's order is its own
    const std::vector<SeenObject> seen = seen_at(centroids);
    const GroupMatch match = match_group(group, seen, kTolerance);
    EXPECT_EQ(match.missing, expected_missing) << table;
    ASSERT_EQ(match.found.size() + match.missing.size(), group.size());
    for (const FoundObject& f : match.found) {
      const std::size_t i = static_cast<std::size_t>(std::stoi(f.id.substr(1)));
      const auto s = std::find_if(seen.begin(), seen.end(), [&](const SeenObject& o) { return o.id == f.seen_id; });
      ASSERT_NE(s, seen.end());
      EXPECT_LE(planner::norm(s->centroid - truth[i]), 0.009 + 1e-12) << table << " " << f.id;
      EXPECT_DOUBLE_EQ(f.distance, planner::norm(s->centroid - truth[i]));
    }
  }
}

TEST(MatchGroup, TheNearestPairsAreTakenFirstAndEachSeenObjectOnce) {
  // b lies 5 mm from where a seen object is, a 15 mm from it: b takes it, a is missing (taking
  // the group in order would have given it to a, and left b without).
  const GroupMatch match = match_group({{"a", {0.0, 0.0}, {}}, {"b", {0.02, 0.0}, {}}}, seen_at({{0.015, 0.0}}), 0.02);
  ASSERT_EQ(match.found.size(), 1u);
  EXPECT_EQ(match.found[0].id, "b");
  EXPECT_EQ(match.found[0].seen_id, "p1");
  EXPECT_NEAR(match.found[0].distance, 0.005, 1e-12);
  EXPECT_EQ(match.missing, std::vector<std::string>{"a"});
}

TEST(MatchGroup, NothingBeyondTheToleranceIsFound) {
  const GroupMatch match = match_group({{"a", {0.1, 0.1}, {}}}, seen_at({{0.1201, 0.1}}), 0.02);
  EXPECT_TRUE(match.found.empty());
  EXPECT_EQ(match.missing, std::vector<std::string>{"a"});
  EXPECT_EQ(match_group({{"a", {0.1, 0.1}, {}}}, seen_at({{0.1199, 0.1}}), 0.02).found.size(), 1u);
  EXPECT_THROW(match_group({}, {}, 0.0), std::invalid_argument);
}

TEST(TableFrame, ToolPosesGoThereAndBack) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const TableToRobot placement{{u(random), u(random), 0.2 * u(random)}, {0.1 * u(random), 0.1 * u(random), kPi * u(random)}};
    const TableFrame frame(placement);
    const Point3 p{u(random), u(random), std::abs(u(random))};
    const double yaw = kPi * u(random);
    const Vector6d pose = frame.tool_pose(p, yaw);
    const ToolInTable back = frame.to_table(pose);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(back.position[k], p[k], 1e-9);
    EXPECT_NEAR(std::remainder(back.jaw_yaw - yaw, 2 * kPi), 0.0, 1e-9);
    const Point3 base = frame.to_base(p);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(pose[k], base[k], 1e-12);
  }
}

TEST(TableFrame, TheToolPointsDownOnAFlatTable) {
  const TableFrame frame({{0.1, -0.2, 0.05}, {0.0, 0.0, 0.3}});
  const Vector6d pose = frame.tool_pose({0.0, 0.0, 0.1}, 0.0);
  const Eigen::Vector3d v(pose[3], pose[4], pose[5]);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  EXPECT_NEAR(r(2, 2), -1.0, 1e-12);                          // tool z down
  EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), 0.3, 1e-12);      // jaw axis along the table's x, turned by the table
  EXPECT_NEAR(pose[2], 0.15, 1e-12);
}

TEST(JawYaw, NearestIsTheSameAxisTheShortWayWithinAHalfTurnEitherSide) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double axis = 3 * kPi * u(random);
    const double current = kPi * u(random);
    const double yaw = nearest_jaw_yaw(axis, current);
    EXPECT_NEAR(std::remainder(yaw - axis, kPi), 0.0, 1e-9);
    EXPECT_LE(std::abs(yaw), kPi + 1e-12);
    EXPECT_LE(std::abs(yaw - current), kPi + 1e-9);
  }
  EXPECT_NEAR(nearest_jaw_yaw(kPi / 2 + 0.1, -kPi / 2), -kPi / 2 + 0.1, 1e-12);
}

nlohmann::json sample_objects() {
  return nlohmann::json::parse(R"([
    {"id": "a", "polygon": [[0.185, 0.185], [0.215, 0.185], [0.215, 0.215], [0.185, 0.215]], "height": 0.03},
    {"id": "b", "polygon": [[0.25, 0.184], [0.282, 0.184], [0.282, 0.216], [0.25, 0.216]], "height": 0.05}])");
}

nlohmann::json sample_plan() {
  return nlohmann::json::parse(R"({"steps": [
    {"kind": "push", "cluster": 0, "object": "b", "start": [0.298, 0.2], "end": [0.266, 0.2],
     "jaw_axis": 1.570796, "jaw_opening": 0.0255, "object_pose_after": {"position": [0.237, 0.2], "yaw": 0.0}},
    {"kind": "grasp", "cluster": 0, "objects": ["a", "b"], "center": [0.22, 0.2], "jaw_axis": 0.0,
     "jaw_opening": 0.085, "expected_count": 2}],
    "metrics": {"clusters": 1, "expected_opt": 2.0, "planning_ms": 0.4}})");
}

TEST(PlanView, ReadsTheContractsStepsAndObjects) {
  const PlanView plan = read_plan(sample_plan(), sample_objects());
  ASSERT_EQ(plan.steps.size(), 2u);
  EXPECT_NEAR(plan.object("a").centroid.x, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(plan.tallest(), 0.05);
  EXPECT_EQ(plan.first_trip().size(), 2u);
  EXPECT_EQ(std::get<GraspMove>(plan.steps[1]).expected_count, 2);
}

TEST(PlanView, ABadAnswerNamesWhereItIsWrong) {
  nlohmann::json plan = sample_plan();
  plan["steps"][1]["objects"] = {"a", "z"};
  EXPECT_THROW(read_plan(plan, sample_objects()), PlanFormatError);
  plan = sample_plan();
  plan["steps"][0].erase("end");
  try {
    read_plan(plan, sample_objects());
    FAIL();
  } catch (const PlanFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/steps/0/end"), std::string::npos) << e.what();
  }
  plan = sample_plan();
  plan["steps"].erase(1);
  EXPECT_THROW(read_plan(plan, sample_objects()), PlanFormatError);  // objects but no grasp
}

TEST(TripActions, ThePapersFivePushStepsAndSixGraspSteps) {
  const CellConfig config = parse_cell_config(minimal());
  const PlanView plan = read_plan(sample_plan(), sample_objects());
  const double approach = approach_height(config, plan);
  EXPECT_DOUBLE_EQ(approach, std::max(config.heights.approach, 0.05 + config.heights.clearance));
  JawState jaw{0.0};
  const auto push = push_actions(config, std::get<PushMove>(plan.steps[0]), 0.05, approach, jaw);
  ASSERT_EQ(push.size(), 5u);
  EXPECT_EQ(push[0].kind, CellAction::Kind::open);
  EXPECT_DOUBLE_EQ(push[0].opening, 0.0255);
  // The pads' centre at the object's mid-height.
  EXPECT_NEAR(push[2].position[2] + 0.5 * config.heights.pad_height, 0.025, 1e-12);
  EXPECT_DOUBLE_EQ(push[3].position[0], 0.266);
  EXPECT_DOUBLE_EQ(push[3].speed, config.speeds.push);
  EXPECT_DOUBLE_EQ(push[4].position[2], approach);
  EXPECT_NEAR(std::abs(push[1].jaw_yaw), kPi / 2, 1e-6);

  const auto grasp = grasp_actions(config, std::get<GraspMove>(plan.steps[1]), approach, jaw);
  ASSERT_EQ(grasp.size(), 7u);
  EXPECT_EQ(grasp[1].kind, CellAction::Kind::open);
  EXPECT_DOUBLE_EQ(grasp[2].position[2], config.heights.table_clearance);
  EXPECT_EQ(grasp[3].kind, CellAction::Kind::close);
  EXPECT_DOUBLE_EQ(grasp[4].position[2], config.heights.lift);
  EXPECT_DOUBLE_EQ(grasp[5].position[0], config.table.bin.x);
  EXPECT_DOUBLE_EQ(grasp[5].position[2], config.heights.carry);
  EXPECT_EQ(grasp[6].kind, CellAction::Kind::release);
  // A low object lowers the pads to the table clearance, never below.
  const auto low = push_actions(config, std::get<PushMove>(plan.steps[0]), 0.01, approach, jaw);
  EXPECT_DOUBLE_EQ(low[2].position[2], config.heights.table_clearance);
}

TEST(TripActions, APlansActionsAreEveryTripAndHomeAfterEach) {
  const CellConfig config = parse_cell_config(minimal());
  const PlanView plan = read_plan(sample_plan(), sample_objects());
  JawState jaw{0.0};
  const auto actions = plan_actions(config, plan, jaw);
  ASSERT_EQ(actions.size(), 5u + 7u + 1u);
  EXPECT_EQ(actions.back().label, "home");
  const TableFrame frame(config.table.to_robot);
  const auto j = action_json(actions[3], frame);
  EXPECT_EQ(j["action"], "move");
  EXPECT_EQ(j["tcp_pose"].size(), 6u);
}

}  // namespace

namespace {

nlohmann::json square_object(const std::string& id, planner::Vec2 c, double side) {
  const double h = side / 2;
  return {{"id", id},
          {"polygon", {{c.x - h, c.y - h}, {c.x + h, c.y - h}, {c.x + h, c.y + h}, {c.x - h, c.y + h}}},
          {"height", 0.03}};
}

planner::Vec2 centroid_of(const nlohmann::json& object) {
  planner::Vec2 sum{0.0, 0.0};
  for (const nlohmann::json& v : object["polygon"]) sum += planner::Vec2{v[0].get<double>(), v[1].get<double>()};
  return sum / static_cast<double>(object["polygon"].size());
}

}  // namespace

TEST(GroupFusion, TheGroupMovesTowardWhereThePlanHasItAndTheRestStaysAsSeen) {
  // a was pushed along +x (its prediction 3 mm right of where it is seen), b was not (the plan's
  // image saw it 2 mm lower), c drifted 2 cm along its push, d is not in the group.
  nlohmann::json objects = nlohmann::json::array({square_object("p1", {0.10, 0.10}, 0.03), square_object("p2", {0.20, 0.10}, 0.03),
                                                  square_object("p3", {0.30, 0.10}, 0.03), square_object("p4", {0.40, 0.10}, 0.03)});
  const std::vector<PredictedObject> group{{"a", {0.103, 0.10}, {0.05, 0.0}}, {"b", {0.20, 0.098}, {}}, {"c", {0.32, 0.10}, {0.05, 0.0}}};
  const GroupMatch match = match_group(group, read_objects(objects), 0.025);
  ASSERT_EQ(match.found.size(), 3u);
  const GroupFusion fusion = fuse_group(objects, match, group, {0.003, 3.0}, 0.001);
  EXPECT_EQ(fusion.fused, 2);
  EXPECT_EQ(fusion.drifted, 1);
  // Gains 0.003^2 / (0.003^2 + sigma^2): 0.9 along a push, 0.5 for an earlier image.
  EXPECT_NEAR(centroid_of(objects[0]).x, 0.10 + 0.9 * 0.003, 1e-12);
  EXPECT_NEAR(centroid_of(objects[1]).y, 0.10 - 0.5 * 0.002, 1e-12);
  EXPECT_NEAR(centroid_of(objects[2]).x, 0.30, 1e-12);
  EXPECT_NEAR(centroid_of(objects[3]).x, 0.40, 1e-12);
  EXPECT_EQ(objects[0]["id"], "p1");
  EXPECT_EQ(objects[0]["height"], 0.03);
}

TEST(GroupFusion, AnExactCameraLeavesTheImageAsItIs) {
  nlohmann::json objects = nlohmann::json::array({square_object("p1", {0.10, 0.10}, 0.03)});
  const nlohmann::json before = objects;
  const std::vector<PredictedObject> group{{"a", {0.103, 0.10}, {0.05, 0.0}}};
  const GroupFusion fusion = fuse_group(objects, match_group(group, read_objects(objects), 0.02), group, {0.0, 3.0}, 0.001);
  EXPECT_EQ(fusion.fused, 0);
  EXPECT_EQ(objects, before);
}

TEST(GroupFusion, AnObjectWithoutAPolygonIsNamed) {
  nlohmann::json objects = nlohmann::json::array({square_object("p1", {0.10, 0.10}, 0.03), {{"id", "p2"}}});
  try {
    fuse_group(objects, {}, {}, {0.003, 3.0}, 0.001);
    FAIL() << "no error";
  } catch (const PlanFormatError& e) {
    EXPECT_STREQ(e.what(), "/objects/1/polygon: missing");
  }
}

}  // namespace pushmog::cell
