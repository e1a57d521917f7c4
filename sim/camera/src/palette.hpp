// Default object colours: distinct, saturated, deterministic.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pushmog/sim/scene_renderer.hpp"

namespace pushmog::sim {

// Hues step by the golden angle from a seed-dependent start, so neighbours in the list differ
// by about 137 degrees and any run of them stays spread; saturation and value are drawn in
// [0.45, 0.9] and [0.55, 0.85], bright enough to stand out from a grey table without clipping
// under the lighting gradient.
std::vector<Bgr> palette(std::size_t count, std::uint64_t seed);

// A splitmix64 step: the k-th decorrelated value of a seed.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t k);

}  // namespace pushmog::sim
