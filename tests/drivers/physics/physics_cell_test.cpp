// The simulated cell in physics: the arm's TCP drives the world's hand, the gripper's fingers
// are the world's pads, the camera shows the world, and objects end on the table, in the hand,
// in the bin or dropped. The arm is stepped by hand (the control program's 2 ms cycles), so
// nothing here depends on the wall clock but the gripper client's bounded waits.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "pushmog/drivers/robotiq/gripper.hpp"
#include "pushmog/drivers/ur/ur_arm.hpp"
#include "pushmog/planner/perception.hpp"
#include "pushmog/sim/cell/cell_layout.hpp"
#include "pushmog/sim/cell/physics_arm.hpp"
#include "pushmog/sim/cell/physics_gripper_backend.hpp"
#include "pushmog/sim/cell/physics_table.hpp"
#include "pushmog/sim/cell/simulated_cell.hpp"
#include "pushmog/sim/cell/world_frame_provider.hpp"
#include "pushmog/sim/robotiq/simulated_gripper.hpp"
#include "scene_builders.hpp"

namespace pushmog {
namespace {

using namespace std::chrono_literals;
using sim::cell::ObjectFate;
using sim::cell::PhysicsArm;
using sim::cell::PhysicsGripperBackend;
using sim::cell::PhysicsTable;
using sim::cell::TablePlacement;
using sim::cell::TableTcp;
namespace rq = drivers::robotiq;

constexpr double kCycle = 0.002;  // s, the e-Series control cycle
constexpr double kSpeed = 0.25;   // m/s
constexpr double kAcceleration = 1.2;

// Two 30 mm cubes-ish on the default 0.7 x 0.5 workspace; the bin at (0.85, 0.25).
planner::Scene two_objects() {
  return testing::scene_of({testing::square("a", {0.2, 0.2}, 0.03, 0.03), testing::square("b", {0.5, 0.3}, 0.03, 0.025)},
                           {{0.0, 0.0}, {0.7, 0.5}});
}

std::shared_ptr<PhysicsTable> table_of(const planner::Scene& scene) { return std::make_shared<PhysicsTable>(scene); }

sim::program::KinematicArmOptions arm_at_home(const TablePlacement& placement) {
  sim::program::KinematicArmOptions o;
  o.initial_q = sim::cell::home_joints(placement);
  return o;
}

// moveL to `tcp` and cycles until the arm rests, then `settle` seconds more.
void move_to(PhysicsArm& arm, const TableTcp& tcp, double settle = 0.05) {
  arm.move_l(sim::cell::tcp_pose(arm.placement(), tcp), kSpeed, kAcceleration);
  for (int k = 0; k < 100000 && arm.state().phase != sim::program::MotionPhase::rest; ++k) arm.step(kCycle);
  ASSERT_EQ(arm.state().phase, sim::program::MotionPhase::rest);
  ASSERT_FALSE(arm.take_fault());
  for (double t = 0.0; t < settle; t += kCycle) arm.step(kCycle);
}

double opening_of(PhysicsTable& table) { return table.hand().opening; }

// One finger stroke from where the pads are, as the gripper model asks it.
std::optional<double> stroke(PhysicsGripperBackend& backend, PhysicsTable& table, double to) {
  return backend.contact_opening({opening_of(table), to, 0.15, 1.0});
}

// Cycles that are not a whole number of timesteps: the world keeps the remainder, so its time
// stays within one timestep of the cycles' sum.
TEST(PhysicsTable, TheWorldsTimeFollowsTheDrivenTimeToATimestep) {
  auto table = table_of(two_objects());
  const double start = table->summary().time;
  const double timestep = table->options().params.timestep;
  for (int k = 0; k < 1000; ++k) table->drive_hand({0.35, 0.25, 0.30, 0.0}, 0.003);
  const double elapsed = table->summary().time - start;
  EXPECT_LE(elapsed, 3.0 + 1e-9);
  EXPECT_GT(elapsed, 3.0 - timestep);
}

TEST(PhysicsArm, StartsWithTheHandAtTheArmsTcp) {
  auto table = table_of(two_objects());
  PhysicsArm arm(table, sim::cell::kDefaultTablePlacement, arm_at_home(sim::cell::kDefaultTablePlacement));
  const sim::HandState hand = table->hand();
  EXPECT_NEAR(hand.position.x, sim::cell::kDefaultHome.x, 1e-6);
  EXPECT_NEAR(hand.position.y, sim::cell::kDefaultHome.y, 1e-6);
  EXPECT_NEAR(hand.position.z, sim::cell::kDefaultHome.z, 1e-6);
  EXPECT_NEAR(hand.yaw, 0.0, 1e-6);
}

// A table turned by a quarter turn in the base frame: the hand must still follow in table
// coordinates.
TEST(PhysicsArm, MoveLMovesTheHandToTheMatchingTablePoint) {
  const TablePlacement placement{-0.25, -0.35, 0.0, std::numbers::pi / 2};
  auto table = table_of(two_objects());
  PhysicsArm arm(table, placement, arm_at_home(placement));
  const double start_time = table->summary().time;
  const TableTcp target{0.30, 0.40, 0.15, 0.6};
  move_to(arm, target, 0.2);
  const sim::HandState hand = table->hand();
  EXPECT_NEAR(hand.position.x, target.x, 5e-4);
  EXPECT_NEAR(hand.position.y, target.y, 5e-4);
  EXPECT_NEAR(hand.position.z, target.z, 5e-4);
  EXPECT_NEAR(hand.yaw, target.jaw_yaw, 5e-3);
  // The world ran for as long as the arm did.
  const double cycles = std::round((table->summary().time - start_time) / kCycle);
  EXPECT_NEAR(table->summary().time - start_time, cycles * kCycle, 1e-9);
}

TEST(PhysicsArm, TheJawTurnsTheShortWayAcrossAHalfTurn) {
  auto table = table_of(two_objects());
  PhysicsArm arm(table, sim::cell::kDefaultTablePlacement, arm_at_home(sim::cell::kDefaultTablePlacement));
  move_to(arm, {0.35, 0.25, 0.30, 3.0});
  move_to(arm, {0.35, 0.25, 0.30, -3.0}, 0.2);  // 0.28 rad further on, across +-pi
  EXPECT_NEAR(table->hand().yaw, 2.0 * std::numbers::pi - 3.0, 5e-3);
}

class PhysicsGripper : public ::testing::Test {
 protected:
  PhysicsGripper() : table_(table_of(two_objects())) {
    sim::robotiq::SimulatedGripperOptions o;
    o.model.activation_time = 150ms;
    o.backend = std::make_shared<PhysicsGripperBackend>(table_);
    o.serve_rtu = false;
    gripper_sim_ = std::make_unique<sim::robotiq::SimulatedGripper>(o);
  }
  rq::RobotiqGripper client() { return rq::RobotiqGripper(rq::TcpLink{"127.0.0.1", gripper_sim_->tcp_port()}); }

  std::shared_ptr<PhysicsTable> table_;
  std::unique_ptr<sim::robotiq::SimulatedGripper> gripper_sim_;
};

TEST_F(PhysicsGripper, ClosingOnAnObjectInTheWorldIsObjectWhileClosing) {
  table_->place_hand({0.2, 0.2, 0.002, 0.0});  // open jaws around object a
  rq::RobotiqGripper gripper = client();
  gripper.activate(2s);
  const rq::MotionOutcome closed = gripper.close(255, 255, 3s);
  EXPECT_EQ(closed.result, rq::MotionResult::object_while_closing);
  EXPECT_NEAR(gripper.opening(), 0.030, 0.0015);
  EXPECT_NEAR(table_->hand().opening, 0.030, 0.0015);
  EXPECT_EQ(gripper.open(255, 255, 3s).result, rq::MotionResult::reached);
  EXPECT_NEAR(table_->hand().opening, 0.085, 0.001);
}

// Held while the squeezing pads stay where they stopped on the object; pads found closer than
// that have lost it (the model then lets the fingers go on: gripper_model_test).
TEST_F(PhysicsGripper, HeldWhileThePadsStayOnTheObject) {
  table_->place_hand({0.2, 0.2, 0.002, 0.0});
  PhysicsGripperBackend backend(table_);
  const auto contact = backend.contact_opening({0.085, 0.0, 0.15, 1.0});
  ASSERT_TRUE(contact.has_value());
  table_->drive_hand({0.2, 0.2, 0.002, 0.0}, 0.5);  // half a second of squeezing
  EXPECT_TRUE(backend.still_holding(*contact));
  EXPECT_FALSE(backend.still_holding(*contact + 2 * PhysicsGripperBackend::kLostM));
}

TEST_F(PhysicsGripper, ClosingOnNothingReachesTheEnd) {
  table_->place_hand({0.35, 0.45, 0.002, 0.0});  // nothing there
  rq::RobotiqGripper gripper = client();
  gripper.activate(2s);
  EXPECT_EQ(gripper.close(255, 255, 3s).result, rq::MotionResult::reached);
  EXPECT_LT(table_->hand().opening, 0.001);
}

// The scripted trip of a cell controller, through the arm and the finger backend: above object
// a, down, close, lift 0.1 m, over `release`, open.
class ScriptedGrasp : public ::testing::Test {
 protected:
  ScriptedGrasp()
      : table_(table_of(two_objects())),
        arm_(table_, sim::cell::kDefaultTablePlacement, arm_at_home(sim::cell::kDefaultTablePlacement)),
        backend_(table_) {}

  void pick_a_and_release_at(double x, double y) {
    move_to(arm_, {0.2, 0.2, 0.10, 0.0});
    move_to(arm_, {0.2, 0.2, 0.002, 0.0});
    const std::optional<double> contact = stroke(backend_, *table_, 0.0);
    ASSERT_TRUE(contact);
    EXPECT_NEAR(*contact, 0.030, 0.0015);
    move_to(arm_, {0.2, 0.2, 0.102, 0.0});
    EXPECT_EQ(table_->fate(0), ObjectFate::in_hand);
    move_to(arm_, {x, y, 0.15, 0.0});
    EXPECT_EQ(table_->fate(0), ObjectFate::in_hand);
    EXPECT_FALSE(stroke(backend_, *table_, 0.085));  // nothing stops opening pads
    move_to(arm_, {x, y, 0.30, 0.0}, 0.5);  // away, while whatever fell lands
  }

  // Objects the camera's picture shows, found by the perception the controller runs.
  std::size_t perceived(sim::cell::WorldFrameProvider& camera) {
    const auto frame = camera.frame();
    perception::CalibrationInput calibration;
    calibration.markers = perception::default_marker_layout(table_->workspace());
    perception::PerceptionOptions options;
    options.region = table_->workspace();
    return perception::perceive(frame->colour, nullptr, calibration, options).objects.size();
  }

  static sim::RenderSettings small_camera() {
    sim::RenderSettings r;
    r.width = 800;
    r.height = 600;
    r.mm_per_pixel = 1.5;
    return r;
  }

  std::shared_ptr<PhysicsTable> table_;
  PhysicsArm arm_;
  PhysicsGripperBackend backend_;
};

TEST_F(ScriptedGrasp, AnObjectReleasedOverTheBinEndsInTheBinAndLeavesThePicture) {
  sim::cell::WorldFrameProvider camera(table_, small_camera());
  EXPECT_EQ(perceived(camera), 2u);
  pick_a_and_release_at(0.85, 0.25);
  EXPECT_EQ(table_->fate(0), ObjectFate::in_bin);
  EXPECT_EQ(table_->fate(1), ObjectFate::on_table);
  const sim::cell::WorldSummary summary = table_->summary();
  EXPECT_NEAR(summary.objects[0].position.x, 0.85, 0.02);
  EXPECT_EQ(summary.counts()[static_cast<std::size_t>(ObjectFate::in_bin)], 1);
  EXPECT_EQ(table_->observe().scene.objects.size(), 1u);
  EXPECT_EQ(perceived(camera), 1u);
  EXPECT_EQ(sim::cell::summary_json(summary)["objects"]["a"]["fate"], "in_bin");
}

TEST_F(ScriptedGrasp, AnObjectReleasedBesideTheTableIsDropped) {
  pick_a_and_release_at(-0.08, 0.25);
  EXPECT_EQ(table_->fate(0), ObjectFate::dropped);
  EXPECT_EQ(table_->fate(1), ObjectFate::on_table);
}

TEST(WorldFrameProvider, AStillWorldGivesTheSameFrame) {
  auto table = table_of(two_objects());
  sim::RenderSettings small;
  small.width = 320;
  small.height = 200;
  small.mm_per_pixel = 3.0;
  sim::cell::WorldFrameProvider camera(table, small);
  const auto first = camera.frame();
  EXPECT_EQ(camera.frame(), first);
  table->drive_hand({0.35, 0.25, 0.30, 0.0}, kCycle);
  EXPECT_NE(camera.frame(), first);
}

TEST(SimulatedCellPhysics, TheArmStartsAtHomeAndTheStateHasTheWorld) {
  sim::cell::SimulatedCellOptions o;
  o.scene = two_objects();
  o.physics = sim::cell::SimulatedCellPhysics{};
  o.render.width = 320;
  o.render.height = 200;
  o.render.mm_per_pixel = 3.0;
  o.log = [](std::string_view) {};
  sim::cell::SimulatedCell cell(o);
  ASSERT_TRUE(cell.physics());
  const sim::HandState hand = cell.physics()->hand();
  EXPECT_NEAR(hand.position.z, sim::cell::kDefaultHome.z, 1e-3);
  const nlohmann::json state = cell.state();
  ASSERT_TRUE(state.contains("world"));
  EXPECT_EQ(state["world"]["counts"]["on_table"], 2);
  EXPECT_EQ(state["world"]["objects"]["b"]["fate"], "on_table");
  const auto& tcp = state["controller"]["actual_tcp_pose"];
  const Eigen::Vector3d home = sim::cell::tcp_transform(sim::cell::kDefaultTablePlacement, sim::cell::kDefaultHome).translation();
  EXPECT_NEAR(tcp[0].get<double>(), home.x(), 1e-6);
  EXPECT_NEAR(tcp[1].get<double>(), home.y(), 1e-6);
  EXPECT_NEAR(tcp[2].get<double>(), home.z(), 1e-6);
}

TEST(SimulatedCellPhysics, AFixedGripperObjectIsRefused) {
  sim::cell::SimulatedCellOptions o;
  o.scene = two_objects();
  o.physics = sim::cell::SimulatedCellPhysics{};
  o.gripper_object_width_m = 0.03;
  o.log = [](std::string_view) {};
  EXPECT_THROW(sim::cell::SimulatedCell{o}, std::invalid_argument);
}

// The whole loop a cell controller closes, in-process: UrArm over RTDE and the script port,
// RobotiqGripper over the pty, the world deciding what happens.
TEST(SimulatedCellPhysics, AControllerOverRtdeAndModbusPutsAnObjectInTheBin) {
  sim::cell::SimulatedCellOptions o;
  o.scene = two_objects();
  o.physics = sim::cell::SimulatedCellPhysics{};
  o.time_scale = 4.0;
  o.gripper_model.activation_time = 150ms;
  o.render.width = 320;
  o.render.height = 200;
  o.render.mm_per_pixel = 3.0;
  o.log = [](std::string_view) {};
  sim::cell::SimulatedCell cell(o);
  drivers::ur::UrArmOptions arm_options;
  arm_options.rtde_port = cell.rtde_port();
  arm_options.dashboard_port = cell.dashboard_port();
  arm_options.script_port = cell.realtime_port();
  drivers::ur::UrArm arm(arm_options);
  rq::RobotiqGripper gripper(rq::SerialLink{cell.gripper_pty()});
  gripper.activate(2s);
  const auto to = [&](const TableTcp& tcp) {
    arm.move_l(sim::cell::tcp_pose(sim::cell::kDefaultTablePlacement, tcp), kSpeed, kAcceleration, 10s);
  };
  to({0.2, 0.2, 0.10, 0.0});
  to({0.2, 0.2, 0.002, 0.0});
  EXPECT_EQ(gripper.close(255, 255, 3s).result, rq::MotionResult::object_while_closing);
  EXPECT_NEAR(gripper.opening(), 0.030, 0.0015);
  to({0.2, 0.2, 0.102, 0.0});
  EXPECT_EQ(cell.physics()->fate(0), ObjectFate::in_hand);
  to({0.85, 0.25, 0.15, 0.0});
  EXPECT_EQ(gripper.open(255, 255, 3s).result, rq::MotionResult::reached);
  bool in_bin = false;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!in_bin && std::chrono::steady_clock::now() < deadline) {
    in_bin = cell.state()["world"]["objects"]["a"]["fate"] == "in_bin";
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(in_bin);
  EXPECT_EQ(cell.physics()->fate(1), ObjectFate::on_table);
}

}  // namespace
}  // namespace pushmog
