// Drawing a plan (Google Benchmark): the figure alone, and it written as SVG and as PNG, per scene
// size, against the time to plan the same scene (planner_bench). Not a test: run it by hand,
// e.g. `build/tests/bench/drawing_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true`.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>

#include "pushmog/drawing/figure_writers.hpp"
#include "pushmog/drawing/plan_drawing.hpp"
#include "pushmog/planner/policy.hpp"
#include "pushmog/planner/scene_generator.hpp"

using namespace pushmog;

namespace {

struct Planned {
  planner::Scene scene;
  planner::Plan plan;
};

const Planned& planned(int n) {
  static std::map<int, Planned> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    planner::SceneGeneratorParams g;
    g.objects = n;
    g.seed = 1;
    Planned p{planner::generate_scene(g), {}};
    p.plan = planner::make_plan(p.scene, {});
    it = cache.emplace(n, std::move(p)).first;
  }
  return it->second;
}

enum class Output { figure, svg, png };

void draw(benchmark::State& state, Output output) {
  const Planned& p = planned(static_cast<int>(state.range(0)));
  drawing::PlanDrawingOptions options;
  // A large table at 1000 px/m is too large a PNG: keep the picture about 1500 pixels wide.
  options.pixels_per_metre = std::min(1000.0, 1500.0 / (p.scene.workspace.max.x - p.scene.workspace.min.x + 0.4));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const drawing::Figure figure = drawing::draw_plan(p.scene, p.plan, {}, options);
    if (output == Output::svg) bytes = drawing::to_svg(figure).size();
    if (output == Output::png) bytes = drawing::to_png(figure).size();
    benchmark::DoNotOptimize(figure);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

}  // namespace

BENCHMARK_CAPTURE(draw, figure, Output::figure)->Arg(34)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(draw, svg, Output::svg)->Arg(34)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(draw, png, Output::png)->Arg(34)->Arg(1000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
