#include "pushmog/bench/bench_run.hpp"

#include "pushmog/bench/placement.hpp"
#include "pushmog/sim/random.hpp"

namespace pushmog::bench {

namespace {
// Noise streams are offset from placement streams so that the two never share a seed.
constexpr std::uint64_t kNoiseStream = 0x6e6f697365ULL;
}  // namespace

std::uint64_t scene_seed(std::uint64_t seed, int scene) { return sim::derive_seed(seed, static_cast<std::uint64_t>(scene)); }

std::vector<PolicyRun> run_bench(const BenchConfig& config, const ProgressCallback& progress) {
  if (config.scenes < 1) throw std::invalid_argument("scenes: must be >= 1");
  if (config.first_scene < 0) throw std::invalid_argument("first_scene: must be >= 0");
  std::vector<planner::Scene> scenes = config.given_scenes;
  for (int k = 0; scenes.size() < static_cast<std::size_t>(config.scenes); ++k) {
    PlacementParams placement;
    placement.objects = config.objects;
    placement.seed = scene_seed(config.seed, config.first_scene + k);
    scenes.push_back(place_object_set(config.object_set, placement));
  }
  const int count = static_cast<int>(scenes.size());
  std::vector<PolicyRun> runs;
  int unit = 0;
  for (const planner::Policy policy : config.policies) {
    PolicyRun run;
    run.policy = policy;
    for (int k = 0; k < count; ++k, ++unit) {
      const int index = config.first_scene + k;
      EpisodeOptions options = config.episode;
      options.plan.policy = policy;
      options.plan.seed = scene_seed(config.seed, index);
      options.noise_seed = sim::derive_seed(options.plan.seed, kNoiseStream);
      const std::string label = std::string(planner::to_string(policy)) + " scene " + std::to_string(k + 1) + "/" +
                                std::to_string(count);
      std::optional<FrameWriter> frames;
      if (config.frames) frames.emplace(*config.frames, policy, index, options.plan.gripper, config.frame_format);
      const auto on_step = [&](const StepView& view) {
        if (frames) frames->write(view);
        if (progress) {
          progress(unit, view.so_far.objects > 0 ? double(view.so_far.transported) / view.so_far.objects : 1.0,
                   label + ", trip " + std::to_string(view.record.trip));
        }
      };
      if (progress) progress(unit, 0.0, label);
      run.scenes.push_back(score_scene(index, scenes[static_cast<std::size_t>(k)],
                                       run_episode(scenes[static_cast<std::size_t>(k)], options, on_step),
                                       options.plan.gripper.max_opening, config.cycle));
    }
    run.summary = summarize(run.scenes);
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace pushmog::bench
