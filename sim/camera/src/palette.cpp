#include "palette.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace pushmog::sim {
namespace {

double unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

std::uint8_t channel(double value) { return static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 1.0) * 255.0)); }

// hue in [0, 1) turns.
Bgr from_hsv(double hue, double saturation, double value) {
  const double h = hue * 6.0;
  const double f = h - std::floor(h);
  const double p = value * (1.0 - saturation), q = value * (1.0 - saturation * f),
               t = value * (1.0 - saturation * (1.0 - f));
  // (r, g, b) for each sixth of the hue circle.
  const std::array<std::array<double, 3>, 6> sextants{{{value, t, p}, {q, value, p}, {p, value, t},
                                                       {p, q, value}, {t, p, value}, {value, p, q}}};
  const auto& [r, g, b] = sextants[static_cast<std::size_t>(std::floor(h)) % 6];
  return {channel(b), channel(g), channel(r)};
}

}  // namespace

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<Bgr> palette(std::size_t count, std::uint64_t seed) {
  constexpr double golden = 0.6180339887498949;
  const double start = unit(mix_seed(seed, 0));
  std::vector<Bgr> colours;
  colours.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double hue = start + golden * static_cast<double>(i);
    const double saturation = 0.45 + 0.45 * unit(mix_seed(seed, 2 * i + 1));
    const double value = 0.55 + 0.30 * unit(mix_seed(seed, 2 * i + 2));
    colours.push_back(from_hsv(hue - std::floor(hue), saturation, value));
  }
  return colours;
}

}  // namespace pushmog::sim
