// pushmog-sim: the whole simulated cell in one process on loopback (sim/README.md, "The
// simulated cell"). Prints one `name=address` line per service on stdout, then `ready`; logs go
// to stderr. SIGINT / SIGTERM stop it cleanly (exit 0). --world physics (the default) puts the
// MuJoCo world behind the arm, the gripper and the camera; --world kinematic leaves it out.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "pushmog/api/scene_request.hpp"
#include "pushmog/sim/cell/simulated_cell.hpp"

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitStartFailed = 3;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

pushmog::drivers::ur::RtdeControllerVersion parse_version(const std::string& text) {
  std::uint32_t parts[4] = {0, 0, 0, 0};
  std::size_t count = 0;
  std::size_t start = 0;
  while (start <= text.size() && count < 4) {
    const std::size_t dot = std::min(text.find('.', start), text.size());
    const std::string piece = text.substr(start, dot - start);
    if (piece.empty() || piece.find_first_not_of("0123456789") != std::string::npos || piece.size() > 6) {
      throw std::invalid_argument("--controller-version " + text + ": expected MAJOR.MINOR[.BUGFIX[.BUILD]]");
    }
    parts[count++] = static_cast<std::uint32_t>(std::stoul(piece));
    start = dot + 1;
    if (dot == text.size()) break;
  }
  if (count < 2 || start < text.size()) {
    throw std::invalid_argument("--controller-version " + text + ": expected MAJOR.MINOR[.BUGFIX[.BUILD]]");
  }
  if (parts[0] != 3 && parts[0] != 5) throw std::invalid_argument("--controller-version: major 3 (CB3) or 5 (e-Series)");
  return {parts[0], parts[1], parts[2], parts[3]};
}

// --table-pose x,y,z,yaw: four numbers, metres and radians.
pushmog::sim::cell::TablePlacement parse_table_pose(const std::string& text) {
  double v[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t start = 0;
  for (int i = 0; i < 4; ++i) {
    const std::size_t comma = i < 3 ? text.find(',', start) : text.size();
    if (comma == std::string::npos) throw std::invalid_argument("--table-pose " + text + ": expected x,y,z,yaw");
    const std::string piece = text.substr(start, comma - start);
    std::size_t used = 0;
    try {
      v[i] = std::stod(piece, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (piece.empty() || used != piece.size() || !std::isfinite(v[i])) {
      throw std::invalid_argument("--table-pose " + text + ": expected x,y,z,yaw (m, m, m, rad)");
    }
    start = comma + 1;
  }
  return {v[0], v[1], v[2], v[3]};
}

// Injects the --fault NAME@DELAY ones when their time comes.
class FaultSchedule {
 public:
  FaultSchedule(pushmog::sim::cell::SimulatedCell& cell, std::vector<pushmog::sim::cell::FaultSpec> specs)
      : cell_(cell), specs_(std::move(specs)) {
    std::sort(specs_.begin(), specs_.end(), [](const auto& a, const auto& b) { return a.delay < b.delay; });
    if (!specs_.empty()) thread_ = std::thread([this] { run(); });
  }
  ~FaultSchedule() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void run() {
    const auto start = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_);
    for (const auto& spec : specs_) {
      if (wake_.wait_until(lock, start + spec.delay, [this] { return stop_; })) return;
      try {
        cell_.inject_fault(spec.name, spec.params);
      } catch (const std::exception& e) {
        std::cerr << "fault " << spec.name << " not injected: " << e.what() << std::endl;
      }
    }
  }

  pushmog::sim::cell::SimulatedCell& cell_;
  std::vector<pushmog::sim::cell::FaultSpec> specs_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  namespace cell = pushmog::sim::cell;
  cell::SimulatedCellOptions options;
  options.rtde_port = cell::default_ports::kRtde;
  options.dashboard_port = cell::default_ports::kDashboard;
  options.secondary_port = cell::default_ports::kSecondary;
  options.realtime_port = cell::default_ports::kRealtime;
  options.gripper_tcp_port = cell::default_ports::kModbusTcp;
  options.camera_port = cell::default_ports::kCamera;
  std::uint16_t control_port = cell::default_ports::kControl;
  bool no_control = false;
  std::string scene_file;
  std::string world = "physics";
  std::string table_pose;
  int objects = options.generated_scene.objects;
  std::uint64_t seed = options.generated_scene.seed;
  std::string version = "5.12.2.0";
  int hold_ms = 5000;
  double object_mm = 0.0;
  bool powered_off = false;
  bool fieldbus = false;
  int rtde_delay_ms = 0;
  bool gripper_silent = false;
  int gripper_delay_ms = 0;
  bool quiet = false;
  std::vector<std::string> fault_texts;

  CLI::App app{"pushmog-sim: the simulated cell (UR5 controller, Robotiq 2F-85, camera) on loopback"};
  app.add_option("--rtde-port", options.rtde_port, "RTDE port; 0 picks a free one")->capture_default_str();
  app.add_option("--dashboard-port", options.dashboard_port, "Dashboard port")->capture_default_str();
  app.add_option("--secondary-port", options.secondary_port, "Script port (secondary)")->capture_default_str();
  app.add_option("--realtime-port", options.realtime_port, "Script port (real-time)")->capture_default_str();
  app.add_option("--gripper-tcp-port", options.gripper_tcp_port, "Gripper Modbus TCP port")->capture_default_str();
  app.add_option("--camera-port", options.camera_port, "Camera snapshot HTTP port")->capture_default_str();
  app.add_option("--control-port", control_port, "Fault control endpoint HTTP port")->capture_default_str();
  app.add_flag("--no-control", no_control, "No fault control endpoint");
  app.add_option("--world", world, "physics: the MuJoCo world behind the arm, gripper and camera; kinematic: none")
      ->type_name("physics|kinematic")
      ->capture_default_str();
  app.add_option("--table-pose", table_pose,
                 "The table frame's origin and yaw in the robot base frame: x,y,z,yaw (m, rad); default -0.35,0.25,0,0")
      ->type_name("X,Y,Z,YAW");
  app.add_option("--scene", scene_file, "Scene JSON file (a /plan request body) on the table and in the camera")
      ->check(CLI::ExistingFile);
  app.add_option("--objects", objects, "Objects of the generated scene (without --scene)")
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
  app.add_option("--seed", seed, "Seed of the generated scene")->capture_default_str();
  app.add_option("--controller-version", version, "Controller version: 5.x e-Series (500 Hz), 3.x CB3 (125 Hz)")
      ->capture_default_str();
  app.add_option("--time-scale", options.time_scale, "Simulated seconds per second for the arm")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  app.add_option("--protective-stop-hold-ms", hold_ms, "How long a protective stop cannot be unlocked")
      ->check(CLI::Range(0, 600000))
      ->capture_default_str();
  app.add_option("--gripper-slave-id", options.gripper_slave_id, "Gripper Modbus slave id")
      ->check(CLI::Range(1, 247))
      ->capture_default_str();
  app.add_option("--gripper-object-mm", object_mm, "An object this wide between the fingers (0: none)")
      ->check(CLI::Range(0.0, 85.0));
  app.add_flag("--powered-off", powered_off, "Start in POWER_OFF (Dashboard power on, brake release first)");
  app.add_flag("--fieldbus", fieldbus, "Start with the fieldbus enabled (RTDE IN_USE for registers 0..23)");
  app.add_option("--rtde-delay-ms", rtde_delay_ms, "Slow RTDE: every reply this late")->check(CLI::Range(0, 600000));
  app.add_flag("--gripper-silent", gripper_silent, "Start with the gripper not answering");
  app.add_option("--gripper-delay-ms", gripper_delay_ms, "Slow gripper: every answer this late")
      ->check(CLI::Range(0, 600000));
  app.add_option("--fault", fault_texts, "NAME[=VALUE][@SECONDS], e.g. protective-stop@2.5s, gripper-fault=0x0E");
  app.add_flag("--quiet", quiet, "No event log on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }

  std::vector<cell::FaultSpec> scheduled;
  try {
    options.controller_version = parse_version(version);
    options.protective_stop_hold = std::chrono::milliseconds(hold_ms);
    options.start_running = !powered_off;
    if (!no_control) options.control_port = control_port;
    if (object_mm > 0.0) options.gripper_object_width_m = object_mm / 1000.0;
    options.generated_scene.objects = objects;
    options.generated_scene.seed = seed;
    pushmog::planner::Gripper gripper;
    if (!scene_file.empty()) {
      const pushmog::api::SceneRequest request = pushmog::api::parse_scene_request_text(read_file(scene_file));
      options.scene = request.scene;
      gripper = request.options.gripper;
    }
    if (world != "physics" && world != "kinematic") {
      throw std::invalid_argument("--world " + world + ": physics or kinematic");
    }
    if (world == "physics") {
      if (object_mm > 0.0) throw std::invalid_argument("--gripper-object-mm needs --world kinematic");
      cell::SimulatedCellPhysics physics;
      physics.gripper = gripper;
      if (!table_pose.empty()) physics.table = parse_table_pose(table_pose);
      options.physics = physics;
    } else if (!table_pose.empty()) {
      throw std::invalid_argument("--table-pose needs --world physics");
    }
    if (fieldbus) options.initial_faults.emplace_back("rtde-fieldbus", nlohmann::json::object());
    if (rtde_delay_ms > 0) options.initial_faults.emplace_back("rtde-slow", nlohmann::json{{"ms", rtde_delay_ms}});
    if (gripper_silent) options.initial_faults.emplace_back("gripper-silent", nlohmann::json::object());
    if (gripper_delay_ms > 0) {
      options.initial_faults.emplace_back("gripper-slow", nlohmann::json{{"ms", gripper_delay_ms}});
    }
    for (const std::string& text : fault_texts) {
      cell::FaultSpec spec = cell::parse_fault_spec(text);
      if (spec.delay.count() == 0) {
        options.initial_faults.emplace_back(spec.name, spec.params);
      } else {
        scheduled.push_back(std::move(spec));
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (quiet) options.log = [](std::string_view) {};

  // Blocked before any thread starts, so that every thread inherits the mask and the signals
  // wait for sigwait below.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::optional<cell::SimulatedCell> sim;
  try {
    sim.emplace(options);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitStartFailed;
  }
  for (const std::string& line : sim->service_lines()) std::cout << line << "\n";
  std::cout << "ready" << std::endl;
  int exit_code = 0;
  {
    FaultSchedule schedule(*sim, std::move(scheduled));
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
  }
  sim->stop();
  sim.reset();
  return exit_code;
}
