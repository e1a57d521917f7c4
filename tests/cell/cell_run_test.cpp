// The run's loop and fault policy against the fake cell: every test is one scripted story, and
// each checks where the objects went, what the robot was told, and the report.
#include <gtest/gtest.h>

#include <sstream>

#include "fake_cell.hpp"
#include "pushmog/cell/cell_run.hpp"

namespace pushmog::cell {
namespace {

using testing::FakeArm;
using testing::FakeCamera;
using testing::FakeClock;
using testing::FakeCounter;
using testing::FakeGripper;
using testing::FakePlanner;
using testing::FakeTable;

nlohmann::json base_config() {
  return nlohmann::json::parse(R"({
    "planner": {"url": "http://127.0.0.1:1"},
    "robot": {"host": "127.0.0.1"},
    "gripper": {"device": "/dev/null"},
    "camera": {"source": "file:none.png"},
    "table": {"workspace": {"min": [0, 0], "max": [0.6, 0.4]}, "bin": [0.75, 0.2],
              "to_robot": {"translation": [-0.3, 0.2, 0.0], "rpy": [0, 0, 0]}},
    "home": {"position": [0.3, 0.2, 0.3]},
    "safety": {"workspace_box": {"min": [-0.5, 0.0, -0.01], "max": [0.6, 0.7, 0.6]}}
  })");
}

struct Story {
  explicit Story(int objects, const nlohmann::json& overrides = nlohmann::json::object())
      : config(parse_cell_config(merged(overrides))),
        frame(config.table.to_robot),
        table(FakeTable::grid(objects)),
        arm(clock, frame, config.home.position),
        gripper(table, arm, config.table.bin),
        planner(table),
        counter(table),
        report(out, clock.now()) {}

  static nlohmann::json merged(const nlohmann::json& overrides) {
    nlohmann::json c = base_config();
    c.merge_patch(overrides);
    return c;
  }

  RunSummary run() {
    CellRun cell(config, {arm, gripper, camera, planner, counter, clock}, report);
    return cell.run();
  }

  std::vector<nlohmann::json> lines() const {
    std::vector<nlohmann::json> out_lines;
    std::istringstream in(out.str());
    for (std::string line; std::getline(in, line);) out_lines.push_back(nlohmann::json::parse(line));
    return out_lines;
  }
  std::vector<nlohmann::json> events(const std::string& name) const {
    std::vector<nlohmann::json> found;
    for (const nlohmann::json& l : lines()) {
      if (l["event"] == name) found.push_back(l);
    }
    return found;
  }

  CellConfig config;
  TableFrame frame;
  FakeClock clock;
  FakeTable table;
  FakeArm arm;
  FakeGripper gripper;
  FakeCamera camera;
  FakePlanner planner;
  FakeCounter counter;
  std::ostringstream out;
  RunReport report;
};

void expect_all_accounted(const RunSummary& s) {
  EXPECT_EQ(s.objects_initial, s.transported + s.lost + s.on_table + s.in_gripper + s.unaccounted);
}

TEST(CellRun, ClearsTheTableInPairs) {
  for (const int n : {0, 1, 2, 5, 10}) {
    Story story(n);
    const RunSummary s = story.run();
    EXPECT_EQ(s.end, RunEnd::cleared) << n;
    EXPECT_EQ(s.transported, n);
    EXPECT_EQ(story.table.binned, n);
    EXPECT_EQ(s.trips, (n + 1) / 2);
    EXPECT_EQ(s.pushes, n / 2);
    EXPECT_EQ(s.on_table, 0);
    expect_all_accounted(s);
    if (n > 1) {
      EXPECT_GT(s.opt(), 1.0);
    }
    EXPECT_EQ(story.lines().back()["event"], "summary");
    EXPECT_EQ(story.events("trip").size(), static_cast<std::size_t>(s.trips));
    // One line per action, each before it is made: every move the arm received is in the report.
    std::size_t moves = 0;
    for (const nlohmann::json& a : story.events("action")) moves += a["action"] == "move" ? 1 : 0;
    EXPECT_EQ(moves, static_cast<std::size_t>(story.arm.moves));
    EXPECT_EQ(story.arm.stops, 0);
  }
}

TEST(CellRun, EveryMoveStaysInTheSafetyBox) {
  Story story(10);
  story.run();
  ASSERT_FALSE(story.arm.targets.empty());
  for (const Point3& p : story.arm.targets) EXPECT_TRUE(box_contains(story.config.safety.box, story.frame.to_base(p)));
}

TEST(CellRun, ATargetOutsideTheSafetyBoxIsNeverSentAndStopsTheRun) {
  // The bin (0.75 in the table, 0.45 in the base frame) is beyond this box.
  Story story(4, {{"safety", {{"workspace_box", {{"max", {0.4, 0.7, 0.6}}}}}}});
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_NE(s.reason.find("unsafe_target"), std::string::npos) << s.reason;
  for (const Point3& p : story.arm.targets) EXPECT_LT(story.frame.to_base(p)[0], 0.4);
  EXPECT_EQ(story.arm.stops, 1);
  expect_all_accounted(s);
}

TEST(CellRun, AProtectiveStopMidGraspWaitsForTheOperatorThenFinishesTheTrip) {
  Story story(4);
  // Moves: home, (push: above, lower, push, rise), (grasp: above, lower), lift = move 8.
  story.arm.fault_at_move[8] = FaultKind::protective_stop;
  story.arm.operator_clears_after_polls = 5;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::cleared);
  EXPECT_EQ(s.transported, 4);
  EXPECT_EQ(story.arm.unlocks, 0);  // no automatic unlock unless configured
  EXPECT_EQ(story.arm.program_restarts, 1);
  EXPECT_GE(story.arm.safety_polls, 5);
  EXPECT_EQ(s.faults, 1);
  ASSERT_EQ(story.events("fault").size(), 1u);
  EXPECT_EQ(story.events("fault")[0]["kind"], "protective_stop");
  EXPECT_EQ(story.events("fault")[0]["during"], "grasp: 5 lift");
  EXPECT_EQ(story.events("resumed").size(), 1u);
  expect_all_accounted(s);
}

TEST(CellRun, AProtectiveStopWithTheStopPolicyEndsTheRunAndAccountsForTheTrip) {
  Story story(4, {{"safety", {{"on_safety_stop", "stop"}}}});
  story.arm.fault_at_move[8] = FaultKind::protective_stop;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_EQ(story.arm.stops, 1);
  EXPECT_EQ(story.arm.safety_polls, 0);
  // The pair is in the closed gripper: off the table, not in the bin.
  EXPECT_EQ(s.on_table, 2);
  EXPECT_EQ(s.in_gripper, 2);
  EXPECT_EQ(s.transported + s.lost, 0);
  expect_all_accounted(s);
}

TEST(CellRun, AutoUnlockUnlocksOnceTheHoldIsOver) {
  Story story(2, {{"safety", {{"auto_unlock", true}}}});
  story.arm.fault_at_move[3] = FaultKind::protective_stop;
  story.arm.refused_unlocks = 2;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::cleared);
  EXPECT_EQ(story.arm.unlocks, 3);
  EXPECT_EQ(story.events("waiting").size(), 1u);
  expect_all_accounted(s);
}

TEST(CellRun, AnEmergencyStopIsNeverUnlockedByTheController) {
  Story story(2, {{"safety", {{"auto_unlock", true}, {"operator_timeout_s", 3.0}, {"poll_interval_s", 0.5}}}});
  story.arm.fault_at_move[3] = FaultKind::emergency_stop;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_EQ(story.arm.unlocks, 0);
  EXPECT_GE(story.clock.slept, std::chrono::milliseconds(3000));
  EXPECT_EQ(story.events("gave_up").size(), 1u);
  expect_all_accounted(s);
}

TEST(CellRun, ALostConnectionIsReconnectedAndTheRunGoesOn) {
  Story story(4, {{"run", {{"arm_reconnects", 3}}}});
  story.arm.fault_at_move[4] = FaultKind::arm_connection;  // mid-push
  story.arm.failed_reconnects = 2;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::cleared);
  EXPECT_EQ(story.arm.reconnects, 3);
  EXPECT_EQ(story.events("reconnect_failed").size(), 2u);
  EXPECT_EQ(s.transported, 4);
  expect_all_accounted(s);
}

TEST(CellRun, AConnectionThatStaysLostIsASafeStopAfterTheBoundedAttempts) {
  Story story(4, {{"run", {{"arm_reconnects", 2}}}});
  story.arm.fault_at_move[4] = FaultKind::arm_connection;
  story.arm.failed_reconnects = 100;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_EQ(story.arm.reconnects, 2);
  EXPECT_EQ(story.arm.stops, 1);
  EXPECT_EQ(s.on_table, 4);  // the final image: nothing left the table
  expect_all_accounted(s);
}

TEST(CellRun, APlannerThatComesBackWithinTheRetriesIsWaitedFor) {
  Story story(4, {{"planner", {{"retries", 3}}}});
  story.planner.failures = {2, 3, 4};
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::cleared);
  EXPECT_EQ(story.events("fault").size(), 3u);
  EXPECT_EQ(s.faults, 3);
  expect_all_accounted(s);
}

TEST(CellRun, APlannerThatStaysDownStopsTheRunAndTheLastTripIsCountedLocally) {
  Story story(4, {{"planner", {{"retries", 2}}}});
  story.planner.failures = {2, 3, 4, 5, 6};
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_NE(s.reason.find("planner"), std::string::npos);
  EXPECT_EQ(s.trips, 1);
  EXPECT_EQ(s.transported, 2);
  EXPECT_EQ(s.on_table, 2);
  EXPECT_EQ(s.unaccounted, 0);
  expect_all_accounted(s);
}

TEST(CellRun, WithoutAnyImageTheLastTripIsReportedUnaccounted) {
  Story story(4, {{"planner", {{"retries", 0}}}});
  story.planner.failures = {2};
  story.counter.broken = true;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_EQ(s.unaccounted, 4);
  EXPECT_EQ(story.events("unaccounted").size(), 1u);
  expect_all_accounted(s);
}

TEST(CellRun, ACameraFailureIsRetried) {
  Story story(4, {{"camera", {{"retries", 2}}}});
  story.camera.failures = {2, 3};
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::cleared);
  expect_all_accounted(s);

  Story gone(4, {{"camera", {{"retries", 1}}}});
  gone.camera.failures = {1, 2, 3, 4, 5, 6};
  const RunSummary g = gone.run();
  EXPECT_EQ(g.end, RunEnd::stopped);
  EXPECT_NE(g.reason.find("camera"), std::string::npos);
  EXPECT_EQ(gone.arm.moves, 1);  // home, and nothing after
}

TEST(CellRun, APictureTheServiceCannotUseIsTakenAgain) {
  Story story(4, {{"camera", {{"retries", 2}}}});
  story.planner.unusable_pictures = {2};
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::cleared);
  EXPECT_EQ(story.camera.captures, story.planner.calls);
  EXPECT_EQ(story.events("fault").size(), 1u);
  EXPECT_EQ(story.events("fault")[0]["kind"], "camera");
  expect_all_accounted(s);
}

TEST(CellRun, AGripperFaultStopsTheRunWithItsReason) {
  Story story(4);
  story.gripper.fault_at_call = 4;  // open, push open, grasp open, close
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_NE(s.reason.find("automatic release"), std::string::npos) << s.reason;
  EXPECT_EQ(story.arm.stops, 1);
  expect_all_accounted(s);
}

TEST(CellRun, AGraspThatClosesOnNothingIsAnEmptyTripAndTheRunGoesOn) {
  Story story(2);
  story.gripper.empty_closes = 1;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::cleared);
  EXPECT_EQ(s.trips, 2);
  EXPECT_EQ(s.empty_grasps, 1);
  EXPECT_EQ(s.transported, 2);
  EXPECT_DOUBLE_EQ(s.opt(), 1.0);
  const auto trips = story.events("trip");
  ASSERT_EQ(trips.size(), 2u);
  EXPECT_EQ(trips[0]["transported"], 0);
  EXPECT_EQ(trips[0]["expected_count"], 2);
  expect_all_accounted(s);
}

TEST(CellRun, TheTripLimitEndsTheRun) {
  Story story(10, {{"run", {{"max_trips", 2}}}});
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::trip_limit);
  EXPECT_EQ(s.trips, 2);
  EXPECT_EQ(s.transported, 4);
  EXPECT_EQ(s.on_table, 6);
  expect_all_accounted(s);
}

TEST(CellRun, AnErrorThatIsNoCellFaultIsStillASafeStop) {
  Story story(4);
  story.planner.defect_at_call = 2;
  const RunSummary s = story.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_EQ(s.reason, "internal: a defect");
  EXPECT_EQ(story.arm.stops, 1);
  EXPECT_EQ(story.lines().back()["event"], "summary");
  expect_all_accounted(s);
}

TEST(CellRun, AStopRequestIsASafeStop) {
  Story story(4);
  const std::atomic<bool> stop{true};
  CellRun cell(story.config, {story.arm, story.gripper, story.camera, story.planner, story.counter, story.clock},
               story.report, &stop);
  const RunSummary s = cell.run();
  EXPECT_EQ(s.end, RunEnd::stopped);
  EXPECT_NE(s.reason.find("interrupted"), std::string::npos);
  EXPECT_EQ(story.arm.moves, 0);
  EXPECT_EQ(story.arm.stops, 1);
}

TEST(CellRun, MoveTimeoutsCoverTheMoveAndTheMargin) {
  Story story(2, {{"run", {{"motion_timeout_margin_s", 2.0}}}});
  story.run();
  ASSERT_FALSE(story.arm.timeouts.empty());
  for (const auto t : story.arm.timeouts) EXPECT_GE(t, std::chrono::milliseconds(2000));
}

}  // namespace
}  // namespace pushmog::cell
