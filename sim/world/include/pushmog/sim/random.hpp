// Seeded draws that are the same with every standard library: std::mt19937_64's output is
// specified, the standard distributions' are not.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace pushmog::sim {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1), from the top 53 bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // Uniform integer in [0, n), unbiased.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t draw = engine_();
    while (draw >= limit) draw = engine_();
    return draw % n;
  }
  // Box-Muller, one draw per call so that the stream does not depend on call parity.
  double normal(double standard_deviation) {
    const double u = 1.0 - unit();  // (0, 1]: the log stays finite
    const double v = unit();
    return standard_deviation * std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }

 private:
  std::mt19937_64 engine_;
};

// Decorrelated seeds for the k-th stream of a run (splitmix64 of seed and k).
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace pushmog::sim
