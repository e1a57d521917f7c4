// Perception speed: a 1280x720 rendered 34-object scene to its object map, with the markers
// found in every image (a moving camera) and with a calibration made once (a fixed one), and
// the PNG decode that a request adds.
#include <benchmark/benchmark.h>

#include "pushmog/planner/perception.hpp"
#include "pushmog/planner/scene_generator.hpp"
#include "pushmog/sim/scene_renderer.hpp"

namespace {

using namespace pushmog;

struct Fixture {
  planner::Scene scene = planner::generate_scene({});
  sim::Rendering rendering = [this] {
    sim::RenderSettings settings;
    settings.tilt = 0.07;
    settings.tilt_direction = 0.6;
    return sim::render_scene(scene, settings);
  }();
  perception::CalibrationInput calibration = [this] {
    perception::CalibrationInput input;
    input.markers = rendering.markers;
    return input;
  }();
  perception::PerceptionOptions options = [this] {
    perception::PerceptionOptions o;
    o.region = scene.workspace;
    return o;
  }();
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_PerceiveWithMarkers(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(perception::perceive(f.rendering.colour, nullptr, f.calibration, f.options));
}
BENCHMARK(BM_PerceiveWithMarkers)->Unit(benchmark::kMillisecond);

void BM_PerceiveCalibrated(benchmark::State& state) {
  const Fixture& f = fixture();
  const perception::Calibration calibration = perception::calibrate(f.rendering.colour, f.calibration);
  for (auto _ : state)
    benchmark::DoNotOptimize(perception::perceive(f.rendering.colour, nullptr, calibration, f.options));
}
BENCHMARK(BM_PerceiveCalibrated)->Unit(benchmark::kMillisecond);

void BM_Calibrate(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(perception::calibrate(f.rendering.colour, f.calibration));
}
BENCHMARK(BM_Calibrate)->Unit(benchmark::kMillisecond);

void BM_DecodePng(benchmark::State& state) {
  const std::vector<std::uint8_t> png = perception::encode_png(fixture().rendering.colour);
  for (auto _ : state) benchmark::DoNotOptimize(perception::decode_colour_image(png));
}
BENCHMARK(BM_DecodePng)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
