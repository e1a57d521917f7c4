// The whole simulated cell in one object (the pushmog-sim process, or a test's fixture): the UR
// controller (RTDE server, Dashboard server, both script ports, the emulated control program
// on a kinematic UR5), the Robotiq 2F-85 (Modbus RTU on a pty, Modbus TCP), the camera's
// snapshot endpoint, the bridge that keeps the Dashboard's and RTDE's stories one, and an
// optional HTTP control endpoint for fault injection (fault_endpoint.hpp). Loopback only.
// With the physics block set, the MuJoCo world (physics_table.hpp) stands behind the arm's tool,
// the fingers and the camera: what the controller does moves real simulated objects.
//
// Fault names (the control endpoint's and --fault's; sim/README.md documents each):
//   rtde-drop, rtde-stall, rtde-slow {ms}, rtde-fieldbus, protective-stop, emergency-stop
//   {system}, dashboard-stall, dashboard-drop, gripper-fault {code}, gripper-silent,
//   gripper-slow {ms}, camera-fail, camera-hang, camera-corrupt, camera-slow {ms}.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushmog/drivers/ur/rtde_packages.hpp"
#include "pushmog/planner/scene.hpp"
#include "pushmog/planner/scene_generator.hpp"
#include "pushmog/sim/cell/cell_layout.hpp"
#include "pushmog/sim/cell/controller_modes.hpp"
#include "pushmog/sim/cell/dashboard_server.hpp"
#include "pushmog/sim/cell/frame_provider.hpp"
#include "pushmog/sim/cell/physics_table.hpp"
#include "pushmog/sim/cell/table_placement.hpp"
#include "pushmog/sim/cell/snapshot_endpoint.hpp"
#include "pushmog/sim/program/control_program_emulator.hpp"
#include "pushmog/sim/program/arm_backend.hpp"
#include "pushmog/sim/program/kinematic_arm.hpp"
#include "pushmog/sim/program/script_port_server.hpp"
#include "pushmog/sim/robotiq/simulated_gripper.hpp"
#include "pushmog/sim/physics_params.hpp"
#include "pushmog/sim/scene_renderer.hpp"
#include "pushmog/sim/ur/controller_state.hpp"
#include "pushmog/sim/ur/rtde_server.hpp"

namespace pushmog::sim::cell {

class ModesBridge;
class ControlEndpoint;

// An unknown fault name (the control endpoint answers 404).
class UnknownFault : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};
// The fault cannot be changed now, as the controller refuses (unlocking a protective stop
// within its hold): 409.
class FaultRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// Bad parameters for a known fault (std::invalid_argument otherwise): 400.

// The real controller's ports, for pushmog-sim's defaults; 0 everywhere is the tests' choice
// (the operating system picks free ones).
namespace default_ports {
inline constexpr std::uint16_t kRtde = 30004;
inline constexpr std::uint16_t kDashboard = 29999;
inline constexpr std::uint16_t kSecondary = 30002;
inline constexpr std::uint16_t kRealtime = 30003;
inline constexpr std::uint16_t kModbusTcp = 5020;  // a gateway's 502 needs privileges
inline constexpr std::uint16_t kCamera = 8081;
inline constexpr std::uint16_t kControl = 8090;
}  // namespace default_ports

// The physics world behind the cell (issue 7): built from the cell's scene.
struct SimulatedCellPhysics {
  PhysicsParams params;
  planner::Gripper gripper;
  TablePlacement table = kDefaultTablePlacement;
  // The arm starts at rest with its TCP here (table frame); its joints come from the inverse
  // kinematics (home_joints), in place of SimulatedCellOptions::arm's initial_q.
  TableTcp home = kDefaultHome;
  double bin_half_size = 0.1;  // PhysicsTableOptions::bin_half_size
};

struct SimulatedCellOptions {
  std::string host = "127.0.0.1";
  std::uint16_t rtde_port = 0;
  std::uint16_t dashboard_port = 0;
  std::uint16_t secondary_port = 0;  // script port 30002
  std::uint16_t realtime_port = 0;   // script port 30003
  std::uint16_t gripper_tcp_port = 0;
  std::uint16_t camera_port = 0;
  // The fault control endpoint; nothing when not set.
  std::optional<std::uint16_t> control_port;

  // 5.x: e-Series (500 Hz); 3.x: CB3 (125 Hz). The Dashboard reports the same version.
  drivers::ur::RtdeControllerVersion controller_version{5, 12, 2, 0};
  // Simulated seconds per wall-clock second for the arm, the control program and the gripper's
  // fingers (the Dashboard's protective-stop hold and the camera stay on the wall's clock).
  double time_scale = 1.0;
  std::chrono::milliseconds protective_stop_hold{5000};
  // Start powered on with the brakes released (robot mode RUNNING), as a cell ready to work;
  // false: POWER_OFF, the Dashboard's power on and brake release first.
  bool start_running = true;
  program::KinematicArmOptions arm;

  int gripper_slave_id = 9;
  robotiq::GripperModelOptions gripper_model;
  // A rigid object of this width between the pads (closing stops on it, gOBJ 2); none: empty.
  // Not with physics, whose pads meet the world's objects.
  std::optional<double> gripper_object_width_m;

  // The scene the camera sees (and the physics world holds); none:
  // planner::generate_scene(generated_scene).
  std::optional<planner::Scene> scene;
  planner::SceneGeneratorParams generated_scene{};
  RenderSettings render;
  // None: the kinematic cell (the arm moves nothing, the gripper holds gripper_object_width_m,
  // the camera shows the scene as it was).
  std::optional<SimulatedCellPhysics> physics;

  // Faults in place from the start (names and parameters as inject_fault).
  std::vector<std::pair<std::string, nlohmann::json>> initial_faults;

  // One line per event of every part; empty: stderr.
  std::function<void(std::string_view)> log;
};

class SimulatedCell {
 public:
  // Starts every part. Throws std::system_error / std::runtime_error when a port cannot be
  // bound, std::invalid_argument for bad options or an initial fault that is not one.
  explicit SimulatedCell(SimulatedCellOptions options = {});
  // stop().
  ~SimulatedCell();
  SimulatedCell(const SimulatedCell&) = delete;
  SimulatedCell& operator=(const SimulatedCell&) = delete;

  // Ends every part, releasing hanging camera requests first; idempotent, never hangs (each
  // part's stop is bounded).
  void stop() noexcept;

  const std::string& host() const { return options_.host; }
  std::uint16_t rtde_port() const;
  std::uint16_t dashboard_port() const;
  std::uint16_t secondary_port() const;
  std::uint16_t realtime_port() const;
  const std::string& gripper_pty() const;
  std::uint16_t gripper_tcp_port() const;
  std::uint16_t camera_port() const;
  std::string camera_url(std::string_view path = "/snapshot.png") const;
  // 0 without a control endpoint.
  std::uint16_t control_port() const;
  // One `name=address` line per service: rtde=127.0.0.1:30004, dashboard=..., secondary=...,
  // realtime=..., gripper_rtu=/dev/pts/N, gripper_tcp=..., camera=http://..., control=...
  std::vector<std::string> service_lines() const;

  // Fault injection (thread-safe). Returns the fault's state as GET /faults shows it.
  // UnknownFault, std::invalid_argument (bad parameters), FaultRefused.
  nlohmann::json inject_fault(std::string_view name, const nlohmann::json& params = nlohmann::json::object());
  nlohmann::json clear_fault(std::string_view name);
  // {"active": {name: params, ...}, "known": [names]}
  nlohmann::json faults() const;
  // Everything a test script wants to look at: modes, the streamed controller state, the
  // program, the gripper, the services, and with physics the world (summary_json).
  nlohmann::json state() const;
  static const std::vector<std::string>& fault_names();

  // The parts, for tests and for the next issues (sim/world behind the arm and the jaws).
  const std::shared_ptr<ur::ControllerState>& controller_state() const { return state_; }
  const std::shared_ptr<ControllerModes>& modes() const { return modes_; }
  // The control program's arm: the kinematic arm itself, or with physics the PhysicsArm
  // around it.
  const std::shared_ptr<program::ArmBackend>& arm() const { return arm_; }
  const std::shared_ptr<program::KinematicArm>& kinematic_arm() const { return kinematic_arm_; }
  // Null without physics.
  const std::shared_ptr<PhysicsTable>& physics() const { return physics_; }
  const std::shared_ptr<program::ControlProgramEmulator>& emulator() const { return emulator_; }
  ur::RtdeServer& rtde() { return *rtde_; }
  DashboardServer& dashboard() { return *dashboard_; }
  robotiq::SimulatedGripper& gripper() { return *gripper_; }
  SnapshotEndpoint& camera() { return *camera_; }
  const std::shared_ptr<FrameProvider>& frame_provider() const { return frames_; }
  ModesBridge& bridge() { return *bridge_; }

 private:
  void log(std::string_view line) const;

  SimulatedCellOptions options_;
  std::shared_ptr<ur::ControllerState> state_;
  std::shared_ptr<ControllerModes> modes_;
  std::shared_ptr<PhysicsTable> physics_;
  std::shared_ptr<program::KinematicArm> kinematic_arm_;
  std::shared_ptr<program::ArmBackend> arm_;
  std::shared_ptr<program::ControlProgramEmulator> emulator_;
  std::unique_ptr<ur::RtdeServer> rtde_;
  std::unique_ptr<program::ScriptPortServer> secondary_;
  std::unique_ptr<program::ScriptPortServer> realtime_;
  std::unique_ptr<DashboardServer> dashboard_;
  std::unique_ptr<ModesBridge> bridge_;
  std::unique_ptr<robotiq::SimulatedGripper> gripper_;
  std::shared_ptr<FrameProvider> frames_;
  std::unique_ptr<SnapshotEndpoint> camera_;
  std::unique_ptr<ControlEndpoint> control_;

  mutable std::mutex faults_mutex_;
  nlohmann::json active_faults_ = nlohmann::json::object();
  SnapshotFault camera_fault_ = SnapshotFault::none;
  bool stopped_ = false;
};

// One --fault argument: NAME[=VALUE][@DELAY], VALUE the fault's one parameter (ms for the slow
// faults, the gFLT code for gripper-fault, "system" for emergency-stop), DELAY seconds from
// the start ("2.5" or "2.5s"). std::invalid_argument when it does not parse.
struct FaultSpec {
  std::string name;
  nlohmann::json params = nlohmann::json::object();
  std::chrono::milliseconds delay{0};
};
FaultSpec parse_fault_spec(std::string_view text);

}  // namespace pushmog::sim::cell
