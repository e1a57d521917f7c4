#include "pushmog/planner/footprint_separation.hpp"

#include <algorithm>
#include <limits>
#include <optional>

namespace pushmog::planner {

namespace {

constexpr int kRounds = 100;

struct Penetration {
  double depth = 0.0;
  Vec2 axis;  // unit, from a toward b
};

// Separating-axis test over both polygons' edge normals: the shallowest overlap, or nullopt.
std::optional<Penetration> penetration(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  Penetration best{std::numeric_limits<double>::infinity(), {}};
  for (const std::vector<Vec2>* poly : {&a, &b}) {
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const Vec2 edge = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Vec2 n = perp(edge) / norm(edge);
      double a_lo = std::numeric_limits<double>::infinity(), a_hi = -a_lo, b_lo = a_lo, b_hi = -a_lo;
      for (const Vec2 v : a) a_lo = std::min(a_lo, dot(v, n)), a_hi = std::max(a_hi, dot(v, n));
      for (const Vec2 v : b) b_lo = std::min(b_lo, dot(v, n)), b_hi = std::max(b_hi, dot(v, n));
      const double forward = a_hi - b_lo;  // b moves along +n to clear
      const double backward = b_hi - a_lo; // b moves along -n to clear
      if (forward <= 0.0 || backward <= 0.0) return std::nullopt;
      if (forward < best.depth) best = {forward, n};
      if (backward < best.depth) best = {backward, -n};
    }
  }
  return best;
}

void translate(std::vector<Vec2>& polygon, Vec2 offset) {
  for (Vec2& v : polygon) v += offset;
}

}  // namespace

Separation separate_footprints(std::vector<std::vector<Vec2>>& footprints, double gap) {
  Separation out;
  for (int round = 0; round < kRounds; ++round) {
    bool moved = false;
    for (std::size_t i = 0; i < footprints.size(); ++i) {
      for (std::size_t j = i + 1; j < footprints.size(); ++j) {
        if (!Aabb::of(footprints[i]).intersects(Aabb::of(footprints[j]))) continue;
        const std::optional<Penetration> p = penetration(footprints[i], footprints[j]);
        if (!p) continue;
        const double half = 0.5 * (p->depth + gap);
        translate(footprints[i], p->axis * -half);
        translate(footprints[j], p->axis * half);
        out.largest = std::max(out.largest, p->depth);
        ++out.resolved;
        moved = true;
      }
    }
    if (!moved) return out;
  }
  throw SeparationFailed("overlapping footprints could not be separated");
}

}  // namespace pushmog::planner
