// Where a 34-object request's time goes besides planning: reading and validating the JSON, and
// writing the plan (Google Benchmark, not a test). Compare with plan_scene/push_mog/34 in
// planner_bench and with tests/bench/http_bench.sh.
#include <benchmark/benchmark.h>

#include <string>

#include "pushmog/api/plan_json.hpp"
#include "pushmog/api/scene_json.hpp"
#include "pushmog/api/scene_request.hpp"
#include "pushmog/planner/policy.hpp"
#include "pushmog/planner/scene_generator.hpp"

using namespace pushmog;

namespace {

std::string request_text() {
  planner::SceneGeneratorParams g;
  g.seed = 1;
  api::SceneRequest request;
  request.scene = planner::generate_scene(g);
  return api::scene_request_to_json(request).dump();
}

void parse_and_validate(benchmark::State& state) {
  const std::string text = request_text();
  for (auto _ : state) benchmark::DoNotOptimize(api::parse_scene_request_text(text));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void write_plan(benchmark::State& state) {
  const api::SceneRequest request = api::parse_scene_request_text(request_text());
  const planner::Plan plan = planner::make_plan(request.scene, request.options);
  for (auto _ : state) benchmark::DoNotOptimize(api::plan_to_json(request.scene, plan, {1.0, false}).dump());
}

void whole_request(benchmark::State& state) {
  const std::string text = request_text();
  for (auto _ : state) {
    const api::SceneRequest request = api::parse_scene_request_text(text);
    const planner::Plan plan = planner::make_plan(request.scene, request.options);
    benchmark::DoNotOptimize(api::plan_to_json(request.scene, plan, {1.0, false}).dump());
  }
}

}  // namespace

BENCHMARK(parse_and_validate)->Unit(benchmark::kMicrosecond);
BENCHMARK(write_plan)->Unit(benchmark::kMicrosecond);
BENCHMARK(whole_request)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
