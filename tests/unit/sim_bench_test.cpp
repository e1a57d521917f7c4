// The bench's closed loop (observe, plan, execute the first trip, again) on small tables, its
// scene placement from the shipped object set, and its determinism.
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>

#include "pushmog/bench/bench_run.hpp"
#include "pushmog/bench/closed_loop.hpp"
#include "pushmog/bench/metrics.hpp"
#include "pushmog/bench/object_set.hpp"
#include "pushmog/bench/grasp_log.hpp"
#include "pushmog/bench/noise_set.hpp"
#include "pushmog/bench/physics_randomisation.hpp"
#include "pushmog/bench/placement.hpp"
#include "pushmog/bench/progress_bar.hpp"
#include "pushmog/bench/report_json.hpp"
#include "scene_builders.hpp"

namespace {

using namespace pushmog;
using pushmog::testing::scene_of;
using pushmog::testing::square;

bench::EpisodeOptions episode_for(planner::Policy policy) {
  bench::EpisodeOptions options;
  options.plan.policy = policy;
  return options;
}

TEST(BenchClosedLoop, TwoObjectsArePushedTogetherAndLiftedInOneTrip) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.26, 0.21}, 0.03)});
  const bench::EpisodeResult r = bench::run_episode(scene, episode_for(planner::Policy::push_mog));
  EXPECT_EQ(r.end, bench::EpisodeEnd::cleared);
  EXPECT_GE(r.pushes, 1);
  EXPECT_EQ(r.trips, 1);
  EXPECT_EQ(r.transported, 2);
  EXPECT_EQ(r.failed_trips, 0);
  EXPECT_EQ(r.disturbed, 0);
}

// gather's pair in physics: the mover is pushed onto the pair's axis, the table is seen again, and
// the grasp planned on what is seen takes both (reobserve, the default); without it the grasp is
// the plan's own, at the push's predicted poses.
TEST(BenchClosedLoop, GatherGraspsThePairAsSeenAfterItsPush) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.29, 0.23}, 0.03)});
  for (const bool reobserve : {true, false}) {
    bench::EpisodeOptions options = episode_for(planner::Policy::gather);
    options.reobserve = reobserve;
    const bench::EpisodeResult r = bench::run_episode(scene, options);
    EXPECT_EQ(r.end, bench::EpisodeEnd::cleared);
    EXPECT_EQ(r.trips, 1);
    EXPECT_EQ(r.transported, 2);
    EXPECT_EQ(r.replans, 0);
    ASSERT_EQ(r.steps.size(), 2u);
    ASSERT_TRUE(std::holds_alternative<planner::PushStep>(r.steps[0].step));
    const auto& grasp = std::get<planner::GraspStep>(r.steps[1].step);
    EXPECT_EQ(grasp.objects.size(), 2u);
    EXPECT_EQ(r.steps[1].regrasped, reobserve);
  }
}

// With a noisy camera the table seen after the push is fused with the plan's prediction: the pair's
// centroids the grasp is planned on lie nearer where physics left them than the image alone puts
// them (the same noise draws with and without fusion: the observer's seed is the episode's).
TEST(BenchClosedLoop, WithANoisyCameraTheGraspIsPlannedOnTheFusedTable) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.29, 0.23}, 0.03)});
  double error[2] = {0.0, 0.0};
  int grasps[2] = {0, 0};
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    for (const bool fuse : {false, true}) {
      bench::EpisodeOptions options = episode_for(planner::Policy::gather);
      options.noise = {0.003, 0.05};
      options.noise_seed = seed;
      options.fuse = fuse;
      std::vector<planner::Vec2> truth;
      const bench::EpisodeResult r = bench::run_episode(scene, options, [&](const bench::StepView& v) {
        if (std::holds_alternative<planner::PushStep>(v.record.step)) {
          truth.clear();
          for (const planner::Object& o : sim::Observer({}, 0).observe(v.world).scene.objects) {
            truth.push_back(o.polygon.centroid());
          }
          return;
        }
        if (!v.record.regrasped || truth.size() != 2) return;
        for (std::size_t k = 0; k < v.observation.scene.objects.size(); ++k) {
          const std::size_t w = v.observation.world_index[k];
          error[fuse] += planner::norm(v.observation.scene.objects[k].polygon.centroid() - truth.at(w));
          ++grasps[fuse];
        }
      });
      if (fuse) {
        EXPECT_GT(r.fused_positions + r.drifted_positions, 0) << "seed " << seed;
      } else {
        EXPECT_EQ(r.fused_positions + r.drifted_positions, 0) << "seed " << seed;
      }
    }
  }
  ASSERT_GT(grasps[false], 8);
  ASSERT_EQ(grasps[false], grasps[true]);
  EXPECT_LT(error[true], 0.75 * error[false]) << "mean error as seen " << 1000 * error[false] / grasps[false]
                                              << " mm, fused " << 1000 * error[true] / grasps[true] << " mm";
}

TEST(BenchClosedLoop, AnExactCameraFusesNothingAndBadFusionOptionsAreRefused) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.29, 0.23}, 0.03)});
  const bench::EpisodeResult r = bench::run_episode(scene, episode_for(planner::Policy::gather));
  EXPECT_EQ(r.pushes, 1);
  EXPECT_EQ(r.fused_positions + r.drifted_positions, 0);
  bench::EpisodeOptions bad = episode_for(planner::Policy::gather);
  bad.prediction_sigma = -0.001;
  EXPECT_THROW(bench::run_episode(scene, bad), std::invalid_argument);
  bad = episode_for(planner::Policy::gather);
  bad.gate_sigmas = 0.0;
  EXPECT_THROW(bench::run_episode(scene, bad), std::invalid_argument);
}

// A camera 6 mm and 0.1 rad off, its images not fused, makes the pair's grasp as seen fail now and
// then: each such trip is planned afresh once, and the record names the plan's targets with how
// far the image put them from their prediction.
TEST(BenchClosedLoop, EveryReplanIsRecordedWithItsTargets) {
  const planner::Scene scene = scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.29, 0.23}, 0.03)});
  int replanned = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    bench::EpisodeOptions options = episode_for(planner::Policy::gather);
    options.noise = {0.006, 0.1};
    options.fuse = false;
    options.noise_seed = seed;
    const bench::EpisodeResult r = bench::run_episode(scene, options);
    ASSERT_EQ(r.replan_records.size(), static_cast<std::size_t>(r.replans)) << "seed " << seed;
    replanned += r.replans;
    for (const bench::ReplanRecord& record : r.replan_records) {
      EXPECT_GE(record.trip, 1);
      EXPECT_EQ(record.planned_expected, 2);
      EXPECT_LT(record.seen_expected, 2);
      ASSERT_EQ(record.targets.size(), 2u);
      for (const bench::ReplanRecord::Target& t : record.targets) {
        EXPECT_TRUE(t.id == "a" || t.id == "b") << t.id;
        EXPECT_DOUBLE_EQ(t.fused_offset, t.seen_offset);
        EXPECT_GT(t.seen_offset, 0.0);
        EXPECT_LT(t.seen_offset, 0.05);
      }
    }
  }
  EXPECT_GT(replanned, 0);
}

TEST(BenchClosedLoop, OneObjectIsLiftedAloneInOneTrip) {
  const planner::Scene scene = scene_of({square("a", {0.3, 0.2}, 0.03)});
  const bench::EpisodeResult r = bench::run_episode(scene, episode_for(planner::Policy::sog));
  EXPECT_EQ(r.end, bench::EpisodeEnd::cleared);
  EXPECT_EQ(r.trips, 1);
  EXPECT_EQ(r.transported, 1);
  EXPECT_EQ(r.pushes, 0);
}

// 10 cm across everywhere, wider than the 85 mm stroke: the planner can only offer an
// infeasible grasp, the pads land on the object, and each attempt is a failed trip.
TEST(BenchClosedLoop, AnObjectWiderThanTheStrokeIsNeverLiftedAndEachTryIsAFailedTrip) {
  const planner::Scene scene = scene_of({square("wide", {0.3, 0.2}, 0.1)});
  bench::EpisodeOptions options = episode_for(planner::Policy::sog);
  options.max_trips = 2;
  const bench::EpisodeResult r = bench::run_episode(scene, options);
  EXPECT_EQ(r.end, bench::EpisodeEnd::trip_limit);
  EXPECT_EQ(r.trips, 2);
  EXPECT_EQ(r.failed_trips, 2);
  EXPECT_EQ(r.transported, 0);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_FALSE(std::get<planner::GraspStep>(r.steps.front().step).feasible);
}

TEST(BenchPlacement, PlacesTheObjectSetWithoutOverlapAndTheSameForASeed) {
  const std::vector<bench::ObjectShape> set = bench::load_object_set(PUSHMOG_OBJECT_SET);
  ASSERT_EQ(set.size(), 34u);
  bench::PlacementParams params;
  params.seed = 11;
  const planner::Scene a = bench::place_object_set(set, params);  // build_scene rejects overlaps
  const planner::Scene b = bench::place_object_set(set, params);
  ASSERT_EQ(a.objects.size(), 34u);
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].id, b.objects[i].id);
    EXPECT_EQ(a.objects[i].polygon.centroid(), b.objects[i].polygon.centroid());
  }
  EXPECT_NEAR(a.workspace.max.x, 0.70, 0.01);
  EXPECT_NEAR(a.workspace.max.y, 0.50, 0.01);
}

TEST(BenchMetrics, TheBoundPacksMinimumWidthsFirstFitDecreasing) {
  // Widths 0.05, 0.04, 0.03, 0.03 into 0.085: {0.05, 0.03}, {0.04, 0.03}: 4 objects, 2 grasps.
  const planner::Scene scene = scene_of({square("a", {0.1, 0.1}, 0.05), square("b", {0.2, 0.1}, 0.04),
                                         square("c", {0.3, 0.1}, 0.03), square("d", {0.4, 0.1}, 0.03)});
  EXPECT_DOUBLE_EQ(bench::opt_upper_bound(scene, 0.085), 2.0);
}

// Wall-clock figures are the only values allowed to differ between runs.
void drop_wall_clock(nlohmann::ordered_json& j) {
  if (j.is_object()) {
    j.erase("wall_clock");
    for (auto& [key, value] : j.items()) drop_wall_clock(value);
  } else if (j.is_array()) {
    for (auto& value : j) drop_wall_clock(value);
  }
}

TEST(BenchRun, IsDeterministicForASeed) {
  bench::BenchConfig config;
  config.policies = {planner::Policy::push_mog};
  config.scenes = 1;
  config.objects = 6;
  config.seed = 5;
  config.episode.noise.position = 0.001;
  config.object_set = bench::load_object_set(PUSHMOG_OBJECT_SET);
  const bench::RunSettings settings = bench::run_settings(config);
  nlohmann::ordered_json first = bench::run_to_json(settings, bench::run_bench(config));
  nlohmann::ordered_json second = bench::run_to_json(settings, bench::run_bench(config));
  drop_wall_clock(first);
  drop_wall_clock(second);
  EXPECT_EQ(first.dump(), second.dump());
  EXPECT_GT(first["policies"][0]["scenes"][0]["trips"].get<int>(), 0);
  EXPECT_TRUE(first["policies"][0]["scenes"][0]["replan_records"].is_array());
}

// Property over 200 scene seeds: every draw lies in its range, the same seed draws the same
// world, and the draws spread over the ranges (not one value).
TEST(BenchRandomisedPhysics, DrawsWithinTheRangesTheSameForTheSameSceneSeed) {
  const bench::PhysicsRanges ranges;
  const sim::PhysicsParams base;
  std::set<double> frictions;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const sim::PhysicsParams p = bench::randomised_physics(base, ranges, bench::scene_seed(7, static_cast<int>(seed)));
    const sim::PhysicsParams again = bench::randomised_physics(base, ranges, bench::scene_seed(7, static_cast<int>(seed)));
    EXPECT_EQ(p.table_friction, again.table_friction);
    EXPECT_EQ(p.jaw_speed, again.jaw_speed);
    const auto within = [](double v, const bench::Range& r) { return v >= r.lo && v <= r.hi; };
    EXPECT_TRUE(within(p.table_friction, ranges.table_friction));
    EXPECT_TRUE(within(p.object_friction, ranges.object_friction));
    EXPECT_TRUE(within(p.pad_friction, ranges.pad_friction));
    EXPECT_TRUE(within(p.object_density, ranges.object_density));
    EXPECT_TRUE(within(p.jaw_speed, ranges.jaw_speed));
    // What is not drawn stays as it was.
    EXPECT_EQ(p.jaw_force_limit, base.jaw_force_limit);
    EXPECT_EQ(p.push_speed, base.push_speed);
    frictions.insert(p.table_friction);
  }
  EXPECT_EQ(frictions.size(), 200u);
  bench::PhysicsRanges bad;
  bad.jaw_speed = {0.03, 0.01};
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = {};
  bad.object_density = {0.0, 100.0};
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

bench::BenchConfig small_config() {
  bench::BenchConfig config;
  config.scenes = 2;
  config.objects = 3;
  config.seed = 9;
  config.object_set = bench::load_object_set(PUSHMOG_OBJECT_SET);
  return config;
}

// Every policy and every noise set meets the same drawn world on the same scene, and the JSON
// records it per scene.
TEST(BenchRandomisedPhysics, EveryPolicyAndNoiseSetMeetsTheSameWorldOnAScene) {
  bench::BenchConfig config = small_config();
  config.policies = {planner::Policy::sog, planner::Policy::mog};
  config.noise_sets = {bench::parse_noise_set("clean"), bench::parse_noise_set("noisy")};
  config.randomise_physics = bench::PhysicsRanges{};
  const std::vector<bench::PolicyRun> runs = bench::run_bench(config);
  ASSERT_EQ(runs.size(), 4u);
  for (int k = 0; k < config.scenes; ++k) {
    const auto& first = runs[0].scenes[static_cast<std::size_t>(k)].physics;
    EXPECT_NE(first.table_friction, sim::PhysicsParams{}.table_friction);
    for (const bench::PolicyRun& run : runs) {
      const auto& p = run.scenes[static_cast<std::size_t>(k)].physics;
      EXPECT_EQ(p.table_friction, first.table_friction);
      EXPECT_EQ(p.object_friction, first.object_friction);
      EXPECT_EQ(p.pad_friction, first.pad_friction);
      EXPECT_EQ(p.object_density, first.object_density);
      EXPECT_EQ(p.jaw_speed, first.jaw_speed);
    }
  }
  EXPECT_NE(runs[0].scenes[0].physics.jaw_speed, runs[0].scenes[1].physics.jaw_speed);
  const nlohmann::ordered_json j = bench::run_to_json(bench::run_settings(config), runs);
  EXPECT_TRUE(j["settings"]["randomise_physics"].is_object());
  EXPECT_NEAR(j["policies"][3]["scenes"][1]["physics"]["jaw_speed"].get<double>(),
              runs[0].scenes[1].physics.jaw_speed, 1e-6);
}

TEST(BenchNoiseSets, NamesAndValuesAreParsedAndBadOnesRefused) {
  EXPECT_EQ(bench::parse_noise_set("clean").noise.position, 0.0);
  EXPECT_EQ(bench::parse_noise_set("noisy").noise.position, 0.003);
  EXPECT_EQ(bench::parse_noise_set("noisy").noise.yaw, 0.05);
  const bench::NoiseSet custom = bench::parse_noise_set("0.002/0.03");
  EXPECT_EQ(custom.name, "0.002/0.03");
  EXPECT_EQ(custom.noise.position, 0.002);
  EXPECT_EQ(custom.noise.yaw, 0.03);
  for (const char* bad : {"dirty", "0.002", "0.002/", "-1/0", "0.002/x", "1/2/3"}) {
    EXPECT_THROW(bench::parse_noise_set(bad), std::invalid_argument) << bad;
  }
  EXPECT_EQ(bench::noise_set_of({}).name, "clean");
  EXPECT_EQ(bench::noise_set_of({0.003, 0.05}).name, "0.003/0.05");
}

// One run holds a table per noise set: every policy under each set, in that order, on the same
// scenes; the JSON keeps each run's noise and the sets in its settings.
TEST(BenchNoiseSets, EveryPolicyRunsUnderEachSetOnTheSameScenes) {
  bench::BenchConfig config = small_config();
  config.scenes = 1;
  config.policies = {planner::Policy::sog, planner::Policy::mog};
  config.noise_sets = {bench::parse_noise_set("clean"), bench::parse_noise_set("0.004/0.1")};
  const std::vector<bench::PolicyRun> runs = bench::run_bench(config);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].noise.name, "clean");
  EXPECT_EQ(runs[1].noise.name, "clean");
  EXPECT_EQ(runs[1].policy, planner::Policy::mog);
  EXPECT_EQ(runs[2].noise.name, "0.004/0.1");
  EXPECT_EQ(runs[2].policy, planner::Policy::sog);
  EXPECT_EQ(runs[3].noise.noise.yaw, 0.1);
  const nlohmann::ordered_json j = bench::run_to_json(bench::run_settings(config), runs);
  EXPECT_EQ(j["settings"]["noise_sets"].size(), 2u);
  EXPECT_EQ(j["policies"][2]["noise"]["name"], "0.004/0.1");
  EXPECT_EQ(j["policies"][2]["scenes"][0]["objects"], 3);
}

// Not on a terminal the progress is a line per finished scene: no carriage-return frames.
TEST(BenchProgress, OffATerminalItWritesALinePerSceneAndNoRedraws) {
  bench::BenchConfig config = small_config();
  config.policies = {planner::Policy::sog};
  std::ostringstream log;
  bench::ProgressBar bar(log, config.scenes, false);
  bench::run_bench(
      config, [&](int unit, double fraction, const std::string& label) { bar.update(unit, fraction, label); },
      [&](const bench::PolicyRun& so_far) { bar.scene_done(so_far, config.scenes); });
  bar.finish();
  const std::string text = log.str();
  EXPECT_EQ(text.find('\r'), std::string::npos);
  std::istringstream lines(text);
  std::vector<std::string> got;
  for (std::string line; std::getline(lines, line);) got.push_back(line);
  ASSERT_EQ(got.size(), 2u) << text;
  EXPECT_EQ(got[0].rfind("sog clean scene 1/2 (index 0): OpT 1.000", 0), 0u) << got[0];
  EXPECT_NE(got[1].find("so far OpT 1.000 over 2 scenes"), std::string::npos) << got[1];
}

TEST(BenchProgress, OnATerminalItRedrawsOneLine) {
  std::ostringstream tty;
  bench::ProgressBar bar(tty, 4, true);
  bar.update(1, 0.5, "sog scene 2/4");
  bar.update(2, 0.0, "sog scene 3/4");
  bar.finish();
  const std::string text = tty.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 2);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  // The last frame: half done, 15 of 30 columns.
  EXPECT_NE(text.find("\r[" + std::string(15, '#') + std::string(15, ' ') + "]  50%"), std::string::npos) << text;
}

// A line per grasp attempt: what pushmog-train-lift reads, agreeing with the episode's books.
TEST(BenchGraspLog, HasALinePerGraspWithItsFeaturesAndWhatLifted) {
  bench::BenchConfig config = small_config();
  config.scenes = 1;
  config.objects = 6;
  config.policies = {planner::Policy::push_mog};
  std::vector<nlohmann::ordered_json> lines;
  const auto runs = bench::run_bench(config, {}, [&](const bench::PolicyRun& so_far) {
    for (auto& line : bench::grasp_log_lines(so_far, config.seed, false)) lines.push_back(std::move(line));
  });
  const bench::EpisodeResult& e = runs[0].scenes[0].episode;
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(e.trips));
  int lifted = 0, all = 0;
  for (const auto& line : lines) {
    EXPECT_EQ(line["policy"], "push-mog");
    EXPECT_EQ(line["seed"], 9);
    EXPECT_EQ(line["scene_seed"], bench::scene_seed(9, 0));
    EXPECT_EQ(line["features"].size(), planner::kLiftFeatureCount);
    EXPECT_EQ(line["features"]["targets"].get<double>(), line["targets"].get<double>());
    EXPECT_EQ(line["all_lifted"].get<bool>(), line["lifted"] == line["targets"]);
    lifted += line["lifted"].get<int>() + line["lifted_unplanned"].get<int>();
    all += line["all_lifted"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(lifted, e.transported);
  EXPECT_GT(all, 0);
}

}  // namespace
