// The whole simulated cell in-process on free loopback ports, driven by the project's own
// clients exactly as the real cell is: UrArm (RTDE + Dashboard + script port), RobotiqGripper
// over the pty, HttpCamera; every fault injected over the control endpoint's HTTP ends in the
// documented state and the client's typed error. Waits are bounded; ctest bounds each test.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "pushmog/sim/cell/modes_bridge.hpp"
#include "pushmog/sim/cell/simulated_cell.hpp"

// After the cell: httplib's headers must follow Eigen's.
#include <httplib.h>

#include "pushmog/drivers/camera/http_camera.hpp"
#include "pushmog/drivers/robotiq/gripper.hpp"
#include "pushmog/drivers/ur/dashboard_client.hpp"
#include "pushmog/drivers/ur/ur_arm.hpp"
#include "pushmog/planner/perception.hpp"
#include "scene_builders.hpp"

namespace pushmog {
namespace {

using namespace std::chrono_literals;
using drivers::ur::DashboardClient;
using drivers::ur::DashboardError;
using drivers::ur::RobotMode;
using drivers::ur::RuntimeState;
using drivers::ur::SafetyMode;
using drivers::ur::TcpPose;
using drivers::ur::UrArm;
using nlohmann::json;
using sim::cell::SimulatedCell;
using sim::cell::SimulatedCellOptions;
namespace rq = drivers::robotiq;
namespace cam = drivers::camera;

constexpr auto kHold = 1500ms;

SimulatedCellOptions test_options() {
  SimulatedCellOptions o;
  o.control_port = 0;
  o.protective_stop_hold = kHold;
  o.gripper_model.activation_time = 150ms;
  o.gripper_object_width_m = 0.030;
  o.scene = testing::example_scene();
  o.render.width = 640;
  o.render.height = 400;
  o.render.mm_per_pixel = 1.5;
  o.log = [](std::string_view) {};
  return o;
}

// Polls `condition` every 10 ms for up to `limit`.
bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds limit = 5s) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

double distance(const TcpPose& a, const TcpPose& b) {
  return std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) + std::pow(a[2] - b[2], 2));
}

TcpPose offset(TcpPose pose, double dx, double dy, double dz) {
  pose[0] += dx;
  pose[1] += dy;
  pose[2] += dz;
  return pose;
}

class CellTest : public ::testing::Test {
 protected:
  CellTest() : cell_(test_options()) {}

  drivers::ur::UrArmOptions arm_options() const {
    drivers::ur::UrArmOptions o;
    o.rtde_port = cell_.rtde_port();
    o.dashboard_port = cell_.dashboard_port();
    o.script_port = cell_.realtime_port();
    o.ready_timeout = 2000ms;
    o.reconnect_attempts = 2;
    o.reconnect_delay = 100ms;
    return o;
  }

  std::unique_ptr<DashboardClient> dashboard() const {
    auto client = std::make_unique<DashboardClient>(drivers::ur::DashboardConfig{"127.0.0.1", cell_.dashboard_port()});
    client->connect();
    return client;
  }

  // The control endpoint over HTTP: the status and the JSON answer.
  std::pair<int, json> control(const std::string& method, const std::string& path, const std::string& body = "") {
    httplib::Client client("127.0.0.1", cell_.control_port());
    client.set_connection_timeout(2, 0);
    client.set_read_timeout(5, 0);
    client.set_tcp_nodelay(true);
    httplib::Result result = method == "GET"      ? client.Get(path)
                             : method == "DELETE" ? client.Delete(path)
                                                  : client.Post(path, body, "application/json");
    if (!result) {
      ADD_FAILURE() << method << " " << path << ": no answer";
      return {0, json()};
    }
    return {result->status, json::parse(result->body, nullptr, false)};
  }
  int inject(const std::string& name, const std::string& body = "") { return control("POST", "/faults/" + name, body).first; }
  int clear(const std::string& name) { return control("DELETE", "/faults/" + name).first; }

  SimulatedCell cell_;
};

TEST(ModesBridge, SafetyBitsAreTheControllersOwn) {
  using sim::cell::safety_status_bits_for;
  EXPECT_EQ(safety_status_bits_for(SafetyMode::Normal), 1u << 0);
  EXPECT_TRUE(safety_status_bits_for(SafetyMode::ProtectiveStop) & (1u << 2));
  EXPECT_FALSE(safety_status_bits_for(SafetyMode::ProtectiveStop) & (1u << 0));
  EXPECT_EQ(safety_status_bits_for(SafetyMode::RobotEmergencyStop) & 0xE0u, (1u << 6) | (1u << 7));
  EXPECT_EQ(safety_status_bits_for(SafetyMode::SystemEmergencyStop) & 0xE0u, (1u << 5) | (1u << 7));
  EXPECT_TRUE(sim::cell::powered(RobotMode::Running));
  EXPECT_FALSE(sim::cell::powered(RobotMode::PowerOff));
}

TEST(FaultSpec, Parses) {
  using sim::cell::parse_fault_spec;
  const auto a = parse_fault_spec("protective-stop@2.5s");
  EXPECT_EQ(a.name, "protective-stop");
  EXPECT_EQ(a.delay, 2500ms);
  const auto b = parse_fault_spec("gripper-fault=0x0E");
  EXPECT_EQ(b.params.at("code"), 14);
  EXPECT_EQ(b.delay, 0ms);
  EXPECT_EQ(parse_fault_spec("rtde-slow=300ms@1").params.at("ms"), 300);
  EXPECT_EQ(parse_fault_spec("emergency-stop=system").params.at("system"), true);
  EXPECT_THROW(parse_fault_spec("no-such-fault"), std::invalid_argument);
  EXPECT_THROW(parse_fault_spec("rtde-stall=3"), std::invalid_argument);
  EXPECT_THROW(parse_fault_spec("rtde-drop@soon"), std::invalid_argument);
}

TEST_F(CellTest, ArmMovesThroughPosesAndBothStoriesAgree) {
  UrArm arm(arm_options());
  const auto dash = dashboard();
  EXPECT_EQ(dash->robot_mode(), RobotMode::Running);
  EXPECT_EQ(dash->safety_mode(), SafetyMode::Normal);
  EXPECT_TRUE(eventually([&] { return dash->running(); }));
  EXPECT_EQ(arm.runtime_state(), RuntimeState::Playing);
  EXPECT_EQ(arm.robot_mode(), RobotMode::Running);
  const TcpPose home = arm.tcp_pose();
  for (const TcpPose& target : {offset(home, 0.05, 0.0, 0.0), offset(home, 0.05, 0.05, -0.03),
                                offset(home, -0.04, 0.05, 0.02), home}) {
    arm.move_l(target, 0.25, 1.2, 10s);
    EXPECT_LT(distance(arm.tcp_pose(), target), 0.001);
  }
  drivers::ur::JointPositions q = arm.joint_positions();
  q[0] += 0.2;
  arm.move_j(q, 1.0, 2.0, 10s);
  EXPECT_NEAR(arm.joint_positions()[0], q[0], 1e-3);
}

TEST_F(CellTest, TheSecondaryScriptPortRunsTheSameProgram) {
  drivers::ur::UrArmOptions options = arm_options();
  options.script_port = cell_.secondary_port();
  UrArm arm(options);
  const TcpPose home = arm.tcp_pose();
  arm.move_l(offset(home, 0.02, 0.0, 0.0), 0.25, 1.2, 10s);
  EXPECT_LT(distance(arm.tcp_pose(), offset(home, 0.02, 0.0, 0.0)), 0.001);
}

TEST_F(CellTest, DashboardStopStopsTheProgramAndItCanBeSentAgain) {
  UrArm arm(arm_options());
  const auto dash = dashboard();
  ASSERT_TRUE(eventually([&] { return dash->running(); }));
  dash->stop();
  EXPECT_TRUE(eventually([&] { return !cell_.emulator()->program_running(); }));
  EXPECT_TRUE(eventually([&] { return arm.runtime_state() != RuntimeState::Playing; }));
  EXPECT_FALSE(dash->running());
  const TcpPose home = arm.tcp_pose();
  EXPECT_THROW(arm.move_l(offset(home, 0.02, 0.0, 0.0), 0.25, 1.2, 5s), drivers::ur::ProgramNotRunning);
  arm.restart_program();
  EXPECT_TRUE(eventually([&] { return dash->running(); }));
  arm.move_l(offset(home, 0.02, 0.0, 0.0), 0.25, 1.2, 10s);
  EXPECT_LT(distance(arm.tcp_pose(), offset(home, 0.02, 0.0, 0.0)), 0.001);
}

TEST_F(CellTest, GripperOverThePtyActivatesClosesOnAnObjectAndOpens) {
  ASSERT_FALSE(cell_.gripper_pty().empty());
  rq::RobotiqGripper gripper(rq::SerialLink{cell_.gripper_pty()});
  gripper.activate(2s);
  const rq::MotionOutcome closed = gripper.close(255, 255, 3s);
  EXPECT_EQ(closed.result, rq::MotionResult::object_while_closing);
  EXPECT_EQ(closed.status.state.object, rq::ObjectStatus::contact_while_closing);  // gOBJ 2
  EXPECT_NEAR(gripper.opening(), 0.030, 0.001);
  EXPECT_EQ(gripper.open(255, 255, 3s).result, rq::MotionResult::reached);
}

TEST_F(CellTest, GripperOverModbusTcp) {
  rq::RobotiqGripper gripper(rq::TcpLink{"127.0.0.1", cell_.gripper_tcp_port()});
  gripper.activate(2s);
  EXPECT_EQ(gripper.close(255, 255, 3s).result, rq::MotionResult::object_while_closing);
}

TEST_F(CellTest, CameraSnapshotCalibrates) {
  cam::HttpCamera camera(cell_.camera_url("/snapshot.png"));
  const cam::Frame frame = camera.capture();
  EXPECT_EQ(frame.colour.width, 640);
  const perception::Calibration calibration = perception::calibrate(frame.colour, {});
  EXPECT_EQ(calibration.marker_ids, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_LT(calibration.reprojection_error_px, 1.0);
}

TEST_F(CellTest, ControlEndpointListsFaultsAndState) {
  const auto [status, faults] = control("GET", "/faults");
  ASSERT_EQ(status, 200);
  EXPECT_TRUE(faults.at("active").empty());
  EXPECT_EQ(faults.at("known").size(), SimulatedCell::fault_names().size());
  const auto [state_status, state] = control("GET", "/state");
  ASSERT_EQ(state_status, 200);
  EXPECT_EQ(state.at("modes").at("robot_mode"), "RUNNING");
  EXPECT_EQ(state.at("controller").at("safety_status_bits"), 1);
  EXPECT_EQ(state.at("services").at("rtde"), "127.0.0.1:" + std::to_string(cell_.rtde_port()));
  EXPECT_EQ(inject("no-such-fault"), 404);
  EXPECT_EQ(inject("rtde-slow", "{not json"), 400);
  EXPECT_EQ(inject("rtde-slow", R"({"ms": -5})"), 400);
  EXPECT_EQ(inject("gripper-fault", R"({"code": 1})"), 400);
  EXPECT_EQ(control("GET", "/nothing").first, 404);
  EXPECT_EQ(inject("camera-slow", R"({"ms": 20})"), 200);
  EXPECT_EQ(control("GET", "/faults").second.at("active").at("camera-slow").at("ms"), 20);
  EXPECT_EQ(clear("camera-slow"), 200);
  EXPECT_TRUE(control("GET", "/faults").second.at("active").empty());
}

TEST_F(CellTest, ProtectiveStopMidMoveHaltsUntilUnlockedAfterTheHold) {
  UrArm arm(arm_options());
  const auto dash = dashboard();
  const TcpPose home = arm.tcp_pose();
  const TcpPose far = offset(home, 0.2, 0.0, 0.0);
  const auto move = arm.move_l_async(far, 0.05, 0.5);
  ASSERT_TRUE(eventually([&] { return distance(arm.tcp_pose(), home) > 0.002; }));
  ASSERT_EQ(inject("protective-stop"), 200);
  EXPECT_THROW(arm.wait(move, 10s), drivers::ur::ProtectiveStopped);
  // One story: the Dashboard and the RTDE stream.
  EXPECT_EQ(dash->safety_mode(), SafetyMode::ProtectiveStop);
  EXPECT_EQ(arm.safety_mode(), SafetyMode::ProtectiveStop);
  EXPECT_TRUE(cell_.controller_state()->snapshot().safety_status_bits & (1u << 2));
  EXPECT_EQ(control("GET", "/state").second.at("modes").at("safety_mode"), "PROTECTIVE_STOP");
  // Halted where the stop caught it.
  const TcpPose stopped = arm.tcp_pose();
  EXPECT_GT(distance(stopped, far), 0.05);
  std::this_thread::sleep_for(100ms);
  EXPECT_LT(distance(arm.tcp_pose(), stopped), 1e-6);
  // Within the hold the controller refuses the unlock, through the Dashboard and the endpoint.
  EXPECT_THROW(arm.unlock_protective_stop(), DashboardError);
  EXPECT_EQ(clear("protective-stop"), 409);
  EXPECT_TRUE(eventually(
      [&] {
        try {
          arm.unlock_protective_stop();  // the Dashboard unlock, then the program again
          return true;
        } catch (const DashboardError&) {
          return false;
        }
      },
      kHold + 5s));
  EXPECT_EQ(dash->safety_mode(), SafetyMode::Normal);
  EXPECT_EQ(arm.safety_mode(), SafetyMode::Normal);
  EXPECT_TRUE(eventually([&] { return dash->running(); }));
  arm.move_l(home, 0.25, 1.2, 10s);
  EXPECT_LT(distance(arm.tcp_pose(), home), 0.001);
}

TEST_F(CellTest, EmergencyStopIsNotUnlockable) {
  UrArm arm(arm_options());
  const auto dash = dashboard();
  const TcpPose home = arm.tcp_pose();
  ASSERT_EQ(inject("emergency-stop"), 200);
  EXPECT_THROW(arm.move_l(offset(home, 0.02, 0.0, 0.0), 0.1, 1.0, 5s), drivers::ur::EmergencyStopped);
  EXPECT_EQ(dash->safety_mode(), SafetyMode::RobotEmergencyStop);
  EXPECT_EQ(arm.safety_mode(), SafetyMode::RobotEmergencyStop);
  EXPECT_EQ(dash->robot_mode(), RobotMode::PowerOff);
  EXPECT_THROW(dash->unlock_protective_stop(), DashboardError);
  EXPECT_THROW(dash->power_on(), DashboardError);
  // Released: safety normal but powered off; power on and brake release, then the program.
  ASSERT_EQ(clear("emergency-stop"), 200);
  EXPECT_EQ(dash->safety_mode(), SafetyMode::Normal);
  dash->power_on();
  dash->brake_release();
  dash->wait_for_robot_mode(RobotMode::Running, 5s);
  EXPECT_TRUE(eventually([&] { return arm.robot_mode() == RobotMode::Running; }));
  arm.restart_program();
  arm.move_l(offset(home, 0.02, 0.0, 0.0), 0.25, 1.2, 10s);
  EXPECT_LT(distance(arm.tcp_pose(), offset(home, 0.02, 0.0, 0.0)), 0.001);
}

TEST_F(CellTest, RtdeDropIsALostConnectionAndReconnectWorks) {
  UrArm arm(arm_options());
  const TcpPose home = arm.tcp_pose();
  ASSERT_EQ(inject("rtde-drop"), 200);
  EXPECT_THROW(arm.tcp_pose(), drivers::ur::ArmConnectionLost);
  arm.reconnect();
  arm.move_l(offset(home, 0.03, 0.0, 0.0), 0.25, 1.2, 10s);
  EXPECT_LT(distance(arm.tcp_pose(), offset(home, 0.03, 0.0, 0.0)), 0.001);
}

TEST_F(CellTest, RtdeStallIsALostConnectionUntilCleared) {
  drivers::ur::UrArmOptions options = arm_options();
  options.ready_timeout = 500ms;
  UrArm arm(options);
  ASSERT_EQ(inject("rtde-stall"), 200);
  EXPECT_THROW(arm.tcp_pose(), drivers::ur::ArmConnectionLost);
  ASSERT_EQ(clear("rtde-stall"), 200);
  EXPECT_NO_THROW(arm.tcp_pose());
}

TEST_F(CellTest, SlowRtdeRepliesWithinTheTimeoutStillConnect) {
  ASSERT_EQ(inject("rtde-slow", R"({"ms": 300})"), 200);
  UrArm arm(arm_options());
  const TcpPose home = arm.tcp_pose();
  arm.move_l(offset(home, 0.02, 0.0, 0.0), 0.25, 1.2, 10s);
  EXPECT_LT(distance(arm.tcp_pose(), offset(home, 0.02, 0.0, 0.0)), 0.001);
  ASSERT_EQ(clear("rtde-slow"), 200);
}

TEST_F(CellTest, SlowGripperIsATimeoutOnlyBeyondTheClientsTimeout) {
  rq::GripperOptions options;
  options.response_timeout = 200ms;
  rq::RobotiqGripper gripper(rq::SerialLink{cell_.gripper_pty()}, options);
  gripper.activate(2s);
  ASSERT_EQ(inject("gripper-slow", R"({"ms": 50})"), 200);
  EXPECT_NO_THROW((void)gripper.status());
  ASSERT_EQ(inject("gripper-slow", R"({"ms": 600})"), 200);
  EXPECT_THROW((void)gripper.status(), rq::ResponseTimeout);
  ASSERT_EQ(clear("gripper-slow"), 200);
  EXPECT_TRUE(eventually([&] {
    try {
      (void)gripper.status();
      return true;
    } catch (const rq::CommunicationError&) {
      return false;
    }
  }));
}

TEST_F(CellTest, GripperFaultIsTheTypedFault) {
  rq::RobotiqGripper gripper(rq::SerialLink{cell_.gripper_pty()});
  gripper.activate(2s);
  ASSERT_EQ(inject("gripper-fault", R"({"code": 14})"), 200);
  try {
    gripper.move_to_position(200);
    (void)gripper.wait_for_motion(1s);
    ADD_FAILURE() << "no GripperFault";
  } catch (const rq::GripperFault& fault) {
    EXPECT_EQ(fault.code(), rq::FaultCode::over_current);
    EXPECT_TRUE(fault.needs_reset());
  }
  ASSERT_EQ(clear("gripper-fault"), 200);
  gripper.activate(2s);
  EXPECT_EQ(gripper.status().fault, rq::FaultCode::none);
}

TEST_F(CellTest, SilentGripperIsAResponseTimeoutAndRecovers) {
  rq::RobotiqGripper gripper(rq::SerialLink{cell_.gripper_pty()});
  gripper.activate(2s);
  ASSERT_EQ(inject("gripper-silent"), 200);
  EXPECT_THROW((void)gripper.status(), rq::ResponseTimeout);
  ASSERT_EQ(clear("gripper-silent"), 200);
  EXPECT_TRUE(eventually([&] {
    try {
      (void)gripper.status();
      return true;
    } catch (const rq::CommunicationError&) {
      return false;
    }
  }));
}

TEST_F(CellTest, CameraFaultsAreTheTypedReasons) {
  cam::HttpCameraOptions options;
  options.read_timeout = 500ms;
  cam::HttpCamera camera(cell_.camera_url("/snapshot.png"), options);
  const auto reason = [&]() -> std::optional<cam::CameraError::Reason> {
    try {
      (void)camera.capture();
    } catch (const cam::CameraError& e) {
      return e.reason();
    }
    return std::nullopt;
  };
  ASSERT_EQ(inject("camera-fail"), 200);
  EXPECT_EQ(reason(), cam::CameraError::Reason::unavailable);
  ASSERT_EQ(inject("camera-hang"), 200);  // replaces camera-fail
  EXPECT_EQ(reason(), cam::CameraError::Reason::timeout);
  ASSERT_EQ(inject("camera-corrupt"), 200);
  EXPECT_EQ(reason(), cam::CameraError::Reason::bad_frame);
  EXPECT_EQ(control("GET", "/faults").second.at("active").size(), 1u);
  ASSERT_EQ(clear("camera-corrupt"), 200);
  EXPECT_EQ(reason(), std::nullopt);
}

TEST(SimulatedCell, StopsPromptlyWithAHangingCameraRequest) {
  auto cell = std::make_unique<SimulatedCell>(test_options());
  cell->inject_fault("camera-hang");
  std::thread client([url = cell->camera_url()] {
    cam::HttpCamera camera(url, cam::HttpCameraOptions{});
    try {
      (void)camera.capture();
    } catch (const cam::CameraError&) {
    }
  });
  std::this_thread::sleep_for(100ms);
  cell->stop();
  client.join();
  cell.reset();
  SUCCEED();
}

}  // namespace
}  // namespace pushmog
