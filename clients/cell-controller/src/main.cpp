// pushmog-cell: the cell controller. Runs Alg. 1 on the cell the configuration names, writing
// the run report as JSON lines; --dry-run plans the table once and prints every move unsent.
#include <atomic>
#include <csignal>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "pushmog/cell/cell_run.hpp"
#include "pushmog/cell/hardware.hpp"

namespace {

using namespace pushmog::cell;

constexpr int kExitCleared = 0;
constexpr int kExitStopped = 2;
constexpr int kExitTripLimit = 3;
constexpr int kExitUsage = 64;

std::atomic<bool> g_stop_requested{false};

extern "C" void request_stop(int) { g_stop_requested = true; }

int dry_run(const CellConfig& config, RunReport& report, Clock& clock) {
  const auto camera = make_camera(config);
  const auto planner = make_service_planner(config);
  const PlannedTable table = planner->plan(camera->capture());
  const PlanView plan = read_plan(table.plan, table.objects);
  report.event("plan", {{"objects", plan.objects.size()},
                        {"clusters", plan.clusters},
                        {"expected_opt", plan.expected_opt},
                        {"request_id", table.request_id}},
               clock.now());
  const TableFrame frame(config.table.to_robot);
  JawState jaw{config.home.yaw};
  bool safe = true;
  for (const CellAction& action : plan_actions(config, plan, jaw)) {
    nlohmann::ordered_json fields = action_json(action, frame);
    const Point3 base = frame.to_base(action.position);
    if (action.kind == CellAction::Kind::move && !box_contains(config.safety.box, base)) {
      fields["unsafe"] = "outside the safety box: the run would stop here";
      safe = false;
    }
    report.event("dry_run", fields, clock.now());
  }
  return safe ? kExitCleared : kExitStopped;
}

int run(const CellConfig& config, RunReport& report, Clock& clock) {
  std::unique_ptr<Arm> arm;
  std::unique_ptr<Gripper> gripper;
  std::unique_ptr<Camera> camera;
  std::unique_ptr<Planner> planner;
  try {
    camera = make_camera(config);
    planner = make_service_planner(config);
    gripper = make_robotiq_gripper(config);
    arm = make_ur_arm(config);
  } catch (const CellFault& fault) {
    report.event("fault", {{"kind", to_string(fault.kind())}, {"message", fault.what()}, {"during", "start"},
                           {"resolution", "stop"}},
                 clock.now());
    RunSummary summary;
    summary.reason = std::string(to_string(fault.kind())) + ": " + fault.what();
    report.event("summary", summary_json(summary), clock.now());
    return kExitStopped;
  }
  const auto counter = make_local_counter(config);
  CellRun cell(config, {*arm, *gripper, *camera, *planner, *counter, clock}, report, &g_stop_requested);
  const RunSummary summary = cell.run();
  switch (summary.end) {
    case RunEnd::cleared:
      return kExitCleared;
    case RunEnd::trip_limit:
      return kExitTripLimit;
    case RunEnd::stopped:
      break;
  }
  return kExitStopped;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pushmog-cell: the cell controller (Alg. 1: image, plan, push, grasp, bin, again)"};
  std::string config_path;
  std::string report_path;
  bool dry = false;
  std::optional<int> max_trips;
  app.add_option("--config", config_path, "cell configuration (JSON; see clients/cell-controller/README.md)")
      ->required();
  app.add_option("--report", report_path, "run report file (JSON lines); default stdout");
  app.add_flag("--dry-run", dry, "capture and plan once, print every move, move nothing");
  app.add_option("--max-trips", max_trips, "trip limit (overrides run.max_trips)")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  CellConfig config;
  try {
    config = load_cell_config(config_path);
  } catch (const ConfigError& e) {
    std::cerr << e.what() << '\n';
    return kExitUsage;
  }
  if (max_trips) config.run.max_trips = *max_trips;

  std::ofstream file;
  if (!report_path.empty()) {
    file.open(report_path, std::ios::trunc);
    if (!file) {
      std::cerr << "cannot write the report " << report_path << '\n';
      return kExitUsage;
    }
  }
  std::ostream& out = report_path.empty() ? std::cout : file;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  SystemClock clock;
  RunReport report(out, clock.now());
  try {
    return dry ? dry_run(config, report, clock) : run(config, report, clock);
  } catch (const CellFault& fault) {
    report.event("fault", {{"kind", to_string(fault.kind())}, {"message", fault.what()}, {"resolution", "stop"}},
                 clock.now());
    return kExitStopped;
  } catch (const PlanFormatError& e) {
    report.event("fault", {{"kind", "planner_refused"}, {"message", e.what()}, {"resolution", "stop"}}, clock.now());
    return kExitStopped;
  } catch (const std::exception& e) {
    report.event("fault", {{"kind", "internal"}, {"message", e.what()}, {"resolution", "stop"}}, clock.now());
    return kExitStopped;
  }
}
