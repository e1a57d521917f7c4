// pushmog-bench: Table I of the paper reproduced in physics (MuJoCo), closed loop, per policy.
// Exit codes: 0 done, 1 I/O or simulation failure, 2 bad input.
#include <chrono>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "pushmog/api/errors.hpp"
#include "pushmog/api/scene_request.hpp"
#include "pushmog/bench/bench_run.hpp"
#include "pushmog/bench/grasp_log.hpp"
#include "pushmog/bench/progress_bar.hpp"
#include "pushmog/bench/report_json.hpp"
#include "pushmog/bench/report_table.hpp"

namespace {

using namespace pushmog;

constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

std::vector<planner::Policy> policies_named(const std::string& name) {
  if (name == "all") {
    return {planner::Policy::sog, planner::Policy::mog, planner::Policy::push_mog, planner::Policy::gather};
  }
  return {*planner::policy_from_string(name)};
}

std::string number(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

// A "LO,HI" range flag of --randomise-physics.
void add_range(CLI::App& app, const std::string& name, bench::Range& range, const std::string& what) {
  app.add_option_function<std::vector<double>>(
         name,
         [&range, name](const std::vector<double>& v) {
           if (v.size() != 2) throw CLI::ValidationError(name, "expects LO,HI");
           range = {v[0], v[1]};
         },
         what + " drawn from (with --randomise-physics); default " + number(range.lo) + "," + number(range.hi))
      ->delimiter(',')
      ->expected(2)
      ->type_name("LO,HI");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pushmog-bench: plan, execute in MuJoCo, observe, re-plan until the table is clear; OpT per policy"};
  std::string policy = "all";
  std::string object_set = PUSHMOG_OBJECT_SET;
  std::string json_path;
  std::string frames_dir;
  bench::BenchConfig config;
  sim::PhysicsParams& physics = config.episode.physics;
  app.add_option("--policy", policy, "sog, mog, push-mog, gather or all")
      ->capture_default_str()
      ->check(CLI::IsMember({"sog", "mog", "push-mog", "gather", "all"}));
  app.add_option("--scenes", config.scenes, "Random scenes per policy")->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--first-scene", config.first_scene, "Index of the first scene (to reproduce scene k of a run)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--objects", config.objects, "Objects per scene, drawn from the object set")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--seed", config.seed, "Seed of the scenes, the noise and the planner")->capture_default_str();
  CLI::Option* noise_flag = app.add_option("--noise", config.episode.noise.position, "Observation noise: std of x and y (m)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  CLI::Option* noise_yaw_flag = app.add_option("--noise-yaw", config.episode.noise.yaw, "Observation noise: std of yaw (rad)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  bool grasp_on_predicted = false;
  app.add_flag("--grasp-on-predicted", grasp_on_predicted,
               "Execute a trip's grasp on its pushes' predicted poses (the paper's way) instead of observing the "
               "table again after the pushes and planning the grasp on what is seen");
  std::vector<std::string> noise_sets;
  app.add_option("--noise-sets", noise_sets,
                 "Run every policy under each noise set and print a table per set: clean (none), noisy (3 mm, "
                 "0.05 rad) or POSITION/YAW (m/rad), comma-separated")
      ->delimiter(',')
      ->excludes(noise_flag)
      ->excludes(noise_yaw_flag);
  bool no_replan = false;
  app.add_flag("--no-replan", no_replan,
               "When the grasp planned on what is seen after a trip's pushes takes fewer objects than planned, "
               "grasp what it can take instead of planning the table afresh once");
  bool no_fusion = false;
  app.add_flag("--no-fusion", no_fusion,
               "Plan the grasp after a trip's pushes on the image alone, not fused with where the plan expected "
               "each object (the camera's error taken as the noise's position std)");
  app.add_option("--prediction-sigma", config.episode.prediction_sigma,
                 "Fusion: standard error of a pushed object's predicted position along its push (m)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fusion-gate", config.episode.gate_sigmas,
                 "Fusion: an object seen further from its prior than this Mahalanobis distance has moved, and "
                 "is taken as seen")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max-trips", config.episode.max_trips, "Trips before giving up on a scene (0: 3 per object)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--json", json_path, "Write every result and per-step record to this file");
  std::string grasp_log_path;
  app.add_option("--grasp-log", grasp_log_path,
                 "Write one JSON line per grasp attempt (the lift predictor's features and what lifted) to this file");
  app.add_option("--frames", frames_dir,
                 "Write a picture per step into this directory: the step drawn as /v1/render draws a plan, "
                 "and where physics left the objects");
  std::string frame_format = "svg";
  app.add_option("--frames-format", frame_format, "svg or png")
      ->capture_default_str()
      ->check(CLI::IsMember({"svg", "png"}));
  std::string plan_options;
  app.add_option("--options", plan_options,
                 "Planner options for every policy, as a plan request's \"options\" object (JSON text)");
  std::vector<std::string> scene_files;
  app.add_option("--scene", scene_files, "Scene JSON files (as pushmog scene generate writes them) instead of placed ones");
  app.add_option("--object-set", object_set, "Object set JSON")->capture_default_str();
  bench::CycleTimeModel& cycle = config.cycle;
  app.add_option("--transit-speed", cycle.transit_speed, "Cycle-time model: arm speed in free space (m/s)")
      ->capture_default_str();
  app.add_option("--approach-speed", cycle.approach_speed,
                 "Cycle-time model: arm speed lowering to and rising from the table (m/s)")
      ->capture_default_str();
  app.add_option("--arm-acceleration", cycle.acceleration, "Cycle-time model: arm acceleration (m/s^2)")
      ->capture_default_str();
  app.add_option("--yaw-speed", cycle.yaw_speed, "Cycle-time model: jaw turning speed (rad/s)")->capture_default_str();
  app.add_option("--command-seconds", cycle.command_seconds,
                 "Cycle-time model: fixed time of every arm move and finger stroke (s), the calibration")
      ->capture_default_str();
  app.add_option("--view-clearance", cycle.view_clearance,
                 "Cycle-time model: how far the hand steps aside from a pushed group before the table is seen "
                 "again (m)")
      ->capture_default_str();
  app.add_option("--push-speed", physics.push_speed, "Speed along a push, in physics and in the model (m/s)")
      ->capture_default_str();
  app.add_option("--table-friction", physics.table_friction, "Object-table friction")->capture_default_str();
  app.add_option("--object-friction", physics.object_friction, "Object-object friction")->capture_default_str();
  app.add_option("--pad-friction", physics.pad_friction, "Pad friction")->capture_default_str();
  app.add_option("--jaw-force", physics.jaw_force_limit, "Force limit per pad (N)")->capture_default_str();
  app.add_option("--jaw-speed", physics.jaw_speed, "Closing speed per pad, in physics and in the model (m/s)")
      ->capture_default_str();
  app.add_option("--density", physics.object_density, "Object density (kg/m^3)")->capture_default_str();
  app.add_option("--torsional-friction", physics.torsional_friction, "Torsional friction: contact patch radius (m)")
      ->capture_default_str();
  bool randomise = false;
  app.add_flag("--randomise-physics", randomise,
               "Draw each scene's table, object and pad friction, density and jaw speed from the ranges below "
               "(seeded by the scene: the same for every policy)");
  bench::PhysicsRanges ranges;
  add_range(app, "--table-friction-range", ranges.table_friction, "Object-table friction");
  add_range(app, "--object-friction-range", ranges.object_friction, "Object-object friction");
  add_range(app, "--pad-friction-range", ranges.pad_friction, "Pad friction");
  add_range(app, "--density-range", ranges.object_density, "Object density (kg/m^3)");
  add_range(app, "--jaw-speed-range", ranges.jaw_speed, "Closing speed per pad (m/s)");
  CLI11_PARSE(app, argc, argv);

  try {
    config.episode.reobserve = !grasp_on_predicted;
    config.episode.replan = !no_replan;
    config.episode.fuse = !no_fusion;
    if (!plan_options.empty()) {
      config.episode.plan = pushmog::api::parse_scene_request_text(R"({"objects": [], "options": )" + plan_options + "}")
                                .options;
    }
    config.policies = policies_named(policy);
    config.object_set = bench::load_object_set(object_set);
    if (!frames_dir.empty()) config.frames = frames_dir;
    config.frame_format = frame_format == "png" ? bench::FrameFormat::png : bench::FrameFormat::svg;
    for (const std::string& file : scene_files) {
      std::ifstream in(file);
      if (!in) throw std::invalid_argument("--scene " + file + ": cannot be read");
      std::ostringstream text;
      text << in.rdbuf();
      config.given_scenes.push_back(pushmog::api::parse_scene_request_text(text.str()).scene);
    }
    if (!config.given_scenes.empty()) {
      config.scenes = static_cast<int>(config.given_scenes.size());
      config.objects = static_cast<int>(config.given_scenes.front().objects.size());
    }
    physics.validate();
    config.cycle.validate();
    for (const std::string& set : noise_sets) config.noise_sets.push_back(bench::parse_noise_set(set));
    if (randomise) {
      ranges.validate();
      config.randomise_physics = ranges;
    }

    std::optional<bench::GraspLogWriter> grasp_log;
    if (!grasp_log_path.empty()) grasp_log.emplace(grasp_log_path);
    const auto started = std::chrono::steady_clock::now();
    const int units =
        static_cast<int>(bench::noise_sets_of(config).size() * config.policies.size()) * config.scenes;
    bench::ProgressBar bar(std::cerr, units, isatty(STDERR_FILENO) == 1);
    const std::vector<bench::PolicyRun> runs = bench::run_bench(
        config, [&](int unit, double fraction, const std::string& label) { bar.update(unit, fraction, label); },
        [&](const bench::PolicyRun& so_far) {
          bar.scene_done(so_far, config.scenes);
          if (grasp_log) grasp_log->write(bench::grasp_log_lines(so_far, config.seed, randomise));
        });
    bar.finish();
    std::cerr << "done in " << std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()
              << " s\n";

    std::cout << config.scenes << " scenes x " << config.objects << " objects, seed " << config.seed
              << (randomise ? ", physics randomised per scene" : "") << "\n";
    bench::write_tables(std::cout, runs, config.cycle);

    if (!json_path.empty()) {
      std::ofstream out(json_path);
      out << bench::run_to_json(bench::run_settings(config), runs).dump(1) << '\n';
      if (!out) throw std::runtime_error("cannot write " + json_path);
    }
    return 0;
  } catch (const pushmog::api::ValidationError& e) {
    for (const pushmog::api::FieldError& f : e.errors()) std::cerr << "error: " << f.pointer << ": " << f.message << '\n';
    return kExitBadInput;
  } catch (const pushmog::api::RequestError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const bench::ObjectSetError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitFailure;
  }
}
