// Everything a bench run measured, as JSON: the settings, per policy the summary and every
// scene, and per step what was planned, what physics did, and where the two disagreed.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushmog/bench/closed_loop.hpp"
#include "pushmog/bench/metrics.hpp"

namespace pushmog::bench {

struct RunSettings {
  std::uint64_t seed = 0;
  int scenes = 0;
  int objects = 0;
  EpisodeOptions episode;  // the policy field is per run below
  CycleTimeModel cycle;
};

struct PolicyRun {
  planner::Policy policy = planner::Policy::push_mog;
  std::vector<SceneResult> scenes;
  PolicySummary summary;
};

// Wall-clock figures (planning time) are kept under "wall_clock" keys: they are the only
// values that differ between two runs with the same seed.
nlohmann::ordered_json run_to_json(const RunSettings& settings, const std::vector<PolicyRun>& runs);

}  // namespace pushmog::bench
