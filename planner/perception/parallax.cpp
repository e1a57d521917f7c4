#include "parallax.hpp"

#include <algorithm>
#include <cmath>

namespace pushmog::perception {
namespace {

using planner::Vec2;

// A footprint edge this close to the nadir (metres) shows too little parallax to measure.
constexpr double kMinNadirDistance = 0.02;
// Directions within this of the one toward the nadir see the footprint's near side.
constexpr double kHalfFan = 40.0 * 3.14159265358979323846 / 180.0;
constexpr int kFanDirections = 9;
// Scales outside these bounds pair edges that do not correspond: an object is at most a
// fifth as tall as the camera is high, and rounding lets a scale fall a little below 1.
constexpr double kMinScale = 0.98;
constexpr double kMaxScale = 1.25;

double support(std::span<const Vec2> points, Vec2 u) {
  double best = -1e300;
  for (const Vec2 p : points) best = std::max(best, planner::dot(p, u));
  return best;
}

// Sutherland-Hodgman: `subject` clipped by the convex counter-clockwise `clip`.
std::vector<Vec2> clip_convex(std::vector<Vec2> subject, std::span<const Vec2> clip) {
  for (std::size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
    const Vec2 a = clip[i], b = clip[(i + 1) % clip.size()];
    const auto inside = [&](Vec2 p) { return planner::cross(b - a, p - a) >= 0.0; };
    std::vector<Vec2> out;
    for (std::size_t j = 0; j < subject.size(); ++j) {
      const Vec2 p = subject[j], q = subject[(j + 1) % subject.size()];
      const bool p_in = inside(p), q_in = inside(q);
      if (p_in) out.push_back(p);
      if (p_in != q_in) {
        const double t = planner::cross(b - a, a - p) / planner::cross(b - a, q - p);
        out.push_back(p + (q - p) * t);
      }
    }
    subject = std::move(out);
  }
  return subject;
}

}  // namespace

std::optional<double> parallax_scale(std::span<const Vec2> silhouette, std::span<const Vec2> top, Vec2 nadir) {
  if (silhouette.empty() || top.empty()) return std::nullopt;
  Vec2 centre;
  for (const Vec2 p : top) centre += p;
  centre = centre / static_cast<double>(top.size());
  const Vec2 toward = nadir - centre;
  if (planner::norm(toward) < 1e-6) return std::nullopt;
  const double base = planner::angle_of(toward);
  std::vector<double> scales;
  for (int k = 0; k < kFanDirections; ++k) {
    const double angle = base - kHalfFan + 2.0 * kHalfFan * k / (kFanDirections - 1);
    const Vec2 u = planner::unit_vector(angle);
    const double n = planner::dot(nadir, u);
    const double footprint_gap = n - support(silhouette, u);
    // Only where the nadir lies beyond the object (the object does not cover it that way).
    if (footprint_gap < kMinNadirDistance) continue;
    const double scale = (n - support(top, u)) / footprint_gap;
    if (scale >= kMinScale && scale <= kMaxScale) scales.push_back(scale);
  }
  if (scales.empty()) return std::nullopt;
  std::nth_element(scales.begin(), scales.begin() + static_cast<std::ptrdiff_t>(scales.size() / 2), scales.end());
  return std::max(1.0, scales[scales.size() / 2]);
}

std::vector<Vec2> footprint_from_silhouette(std::span<const Vec2> silhouette, Vec2 nadir, double scale) {
  std::vector<Vec2> shrunk;
  shrunk.reserve(silhouette.size());
  for (const Vec2 p : silhouette) shrunk.push_back(nadir + (p - nadir) / scale);
  return clip_convex(std::vector<Vec2>(silhouette.begin(), silhouette.end()), shrunk);
}

}  // namespace pushmog::perception
