#include "parallax.hpp"

#include <algorithm>
#include <cmath>

namespace pushmog::perception {
namespace {

using planner::Vec2;

// A footprint edge this close to the nadir (metres) shows too little parallax to measure.
constexpr double kMinNadirDistance = 0.02;
// Silhouette edges shorter than this (metres) are corners, not walls to measure; an edge
// faces the nadir when its normal is within acos(kFacing) of the direction to it.
constexpr double kMinEdge = 0.004;
constexpr double kFacing = 0.26;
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

std::optional<double> parallax_scale(std::span<const Vec2> silhouette, const std::vector<bool>& open_edges,
                                     std::span<const Vec2> top, Vec2 nadir) {
  if (silhouette.size() < 3 || top.empty() || open_edges.size() != silhouette.size()) return std::nullopt;
  std::vector<std::pair<double, double>> scales;  // (scale, weight)
  // A wall's width is measured to about the same fraction of a pixel whatever the gap, so the
  // scale's error falls with the gap: the weight is the edge's length times the gap squared.
  const auto measure = [&](Vec2 u, double length) {
    const double n = planner::dot(nadir, u);
    const double footprint_gap = n - support(silhouette, u);
    if (footprint_gap < kMinNadirDistance) return;
    const double scale = (n - support(top, u)) / footprint_gap;
    if (scale >= kMinScale && scale <= kMaxScale) scales.emplace_back(scale, length * footprint_gap * footprint_gap);
  };
  // Normal to the silhouette's edges that face the nadir both supports are edges (the
  // footprint's and its image on the top face), not vertices: a top face whose corners the
  // mask rounded off still measures true.
  for (std::size_t i = 0; i < silhouette.size(); ++i) {
    const Vec2 a = silhouette[i], b = silhouette[(i + 1) % silhouette.size()];
    const double length = planner::norm(b - a);
    if (length < kMinEdge || !open_edges[i]) continue;
    // Outward (the polygon is counter-clockwise). An edge with the nadir beyond it is a
    // footprint edge; one seen nearly edge-on shows too thin a wall to measure.
    const Vec2 u{(b - a).y / length, -(b - a).x / length};
    const Vec2 to_nadir = nadir - (a + b) * 0.5;
    const double distance = planner::norm(to_nadir);
    if (distance > 1e-9 && planner::dot(u, to_nadir) >= kFacing * distance) measure(u, length);
  }
  if (scales.empty()) return std::nullopt;
  // The weighted median.
  std::sort(scales.begin(), scales.end());
  double total = 0.0;
  for (const auto& entry : scales) total += entry.second;
  double running = 0.0;
  for (const auto& [scale, weight] : scales) {
    running += weight;
    if (running >= 0.5 * total) return std::max(1.0, scale);
  }
  return std::max(1.0, scales.back().first);
}

std::vector<Vec2> footprint_from_silhouette(std::span<const Vec2> silhouette, Vec2 nadir, double scale) {
  std::vector<Vec2> shrunk;
  shrunk.reserve(silhouette.size());
  for (const Vec2 p : silhouette) shrunk.push_back(nadir + (p - nadir) / scale);
  return clip_convex(std::vector<Vec2>(silhouette.begin(), silhouette.end()), shrunk);
}

}  // namespace pushmog::perception
