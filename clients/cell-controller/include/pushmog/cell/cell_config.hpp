// The cell controller's configuration: where the planner, the robot, the gripper and the camera
// are, how the table sits in front of the robot, the heights and speeds of the paper's push and
// grasp steps, the safety box, and what to do when something fails. Read from one JSON file
// (clients/cell-controller/README.md documents every key; config/ has the real and the
// simulated cell's files). Every key but the four endpoints and the table has a default.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushmog/drivers/ur/table_frame.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::cell {

// Every bad key of a configuration, each as "JSON pointer: what is wrong".
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const noexcept { return problems_; }

 private:
  std::vector<std::string> problems_;
};

enum class PlanInput {
  image,       // the service perceives the camera's image (POST /v1/plan with the image)
  object_map,  // the controller perceives locally and posts the object map
};

enum class SafetyStopPolicy {
  wait,  // halt, report, and wait for the operator to clear the stop; then go on
  stop,  // halt, report, and end the run
};

struct PlannerConfig {
  std::string url = "http://127.0.0.1:8080";
  PlanInput input = PlanInput::image;
  std::string policy = "push-mog";
  // Sent with every plan request (gripper, options, deadline_ms, ...); the workspace, the bin
  // and the policy come from this file and may not be repeated here.
  nlohmann::json request = nlohmann::json::object();
  std::chrono::milliseconds connect_timeout{1000};
  std::chrono::milliseconds read_timeout{15000};
  int retries = 3;  // further attempts after the first, for a planner that does not answer
  std::chrono::milliseconds retry_delay{500};
  std::optional<std::string> bearer_token;
};

struct RobotConfig {
  std::string host = "127.0.0.1";
  std::uint16_t rtde_port = 30004;
  std::uint16_t dashboard_port = 29999;
  std::uint16_t script_port = 30003;
  std::chrono::milliseconds connect_timeout{2000};
};

struct GripperConfig {
  // A serial device (Modbus RTU) or tcp://host:port (a Modbus TCP gateway).
  std::string device;
  int slave_id = 9;
  std::uint8_t speed = 64;   // register values 0..255 for the paper's slow squeeze
  std::uint8_t force = 32;
  std::chrono::milliseconds motion_timeout{5000};
  // How long one Modbus request waits for its answer (the manual's gripper answers in a few ms).
  std::chrono::milliseconds response_timeout{200};
  // Register value and opening (m) at the two calibrated points (drivers/robotiq calibration).
  std::uint8_t open_position = 3;
  double open_opening = 0.085;
  std::uint8_t closed_position = 230;
  double closed_opening = 0.0;
};

struct CameraConfig {
  std::string source;  // a drivers/camera URI
  int retries = 3;
  std::chrono::milliseconds retry_delay{500};
};

// The table frame in the robot's base frame: a translation and roll, pitch, yaw (rad), so that
// p_base = Rz(yaw) Ry(pitch) Rx(roll) p_table + t.
using TableToRobot = drivers::ur::TablePose;

struct TableConfig {
  planner::Workspace workspace;
  planner::Vec2 bin{0.75, 0.2};
  TableToRobot to_robot;
};

// Heights of the TCP (the centre between the pad tips) above the table (m).
struct HeightConfig {
  double approach = 0.08;         // moves between steps, at least the tallest object + clearance
  double clearance = 0.02;        // above the tallest object seen, when that is higher
  double table_clearance = 0.002;  // the pad tips above the table when grasping, the lowest push
  double pad_height = 0.0375;      // the pads' contact face: a push centres it on the object
  double lift = 0.10;              // the paper's lift after closing
  double carry = 0.15;             // over the bin when releasing
};

struct Pose2 {
  std::array<double, 3> position{};  // table frame (m)
  double yaw = 0.0;                  // jaw axis in the table frame (rad)
};

struct SpeedConfig {
  double transit = 0.25;      // m/s between steps
  double approach = 0.10;     // m/s lowering to and rising from the table
  double push = 0.05;         // m/s along a push
  double acceleration = 1.0;  // m/s^2
};

struct WorkspaceBoxConfig {
  std::array<double, 3> min{};  // robot base frame (m)
  std::array<double, 3> max{};
};

struct SafetyConfig {
  WorkspaceBoxConfig box;
  SafetyStopPolicy on_safety_stop = SafetyStopPolicy::wait;
  bool auto_unlock = false;  // unlock a protective stop without the operator (never an e-stop)
  std::chrono::milliseconds operator_timeout{300000};
  std::chrono::milliseconds poll_interval{500};
};

struct RunConfig {
  int max_trips = 0;  // 0: three per object first seen
  // After a trip's pushes, image the table again and plan the grasp on what is seen (the bench's
  // closed loop); false grasps as planned, on the pushes' predicted poses (the paper's way).
  bool reobserve = true;
  // A trip's object is found again in the new image when a seen centroid lies within this of where
  // the pushes should have left it (m): below the centroid spacing of two touching objects of the
  // standard set (d* of 26 mm and more), above what a push in physics and perception add (a few mm).
  double match_tolerance = 0.02;
  // The group found again is fused with where the plan has it (planner::fuse_positions): the
  // camera's error from one image to the next (m, per coordinate; 0 plans on the image alone),
  // the error of a push's predicted position along the push, and the gate (a Mahalanobis
  // distance) beyond which an object has moved and is taken as seen.
  double camera_sigma = 0.001;
  double prediction_sigma = 0.001;
  double fusion_gate = 3.0;
  int arm_reconnects = 3;
  std::chrono::milliseconds reconnect_delay{1000};
  // A move may take this much longer than its trapezoid before it counts as stuck.
  std::chrono::milliseconds motion_timeout_margin{5000};
};

struct CellConfig {
  PlannerConfig planner;
  RobotConfig robot;
  GripperConfig gripper;
  CameraConfig camera;
  TableConfig table;
  HeightConfig heights;
  Pose2 home;  // where the arm waits while the camera looks
  SpeedConfig speeds;
  SafetyConfig safety;
  RunConfig run;
};

// Throws ConfigError listing every problem: unknown keys, wrong types, values out of range,
// missing endpoints, a planner URL or planning request the service would not take. Whether the
// moves stay in the safety box is checked move by move (the run stops, a dry run marks them).
CellConfig parse_cell_config(const nlohmann::json& json);
// Reads and parses the file; ConfigError also for a file that cannot be read or is not JSON.
CellConfig load_cell_config(const std::filesystem::path& path);

}  // namespace pushmog::cell
