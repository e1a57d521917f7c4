#include "pushmog/sim/observer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::sim {

namespace {

using planner::Vec2;

// Footprints moved apart end this far from touching, well above the planner's 1 nm tolerance.
constexpr double kSeparationGap = 1e-6;  // m
constexpr int kSeparationRounds = 100;
// The hull of an upright prism's two rims has near-duplicate corners micrometres apart (the
// prism rests tilted by a few microradians); corners closer than this are one corner, so that
// the planner sees the footprint's real edges rather than slivers between them.
constexpr double kCornerMerge = 2e-4;  // m
// A grown workspace keeps this margin around an object that left the original one.
constexpr double kWorkspaceMargin = 1e-3;  // m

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
      const Vec2 n = planner::perp(edge) / planner::norm(edge);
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

// The hull's corners less those within kCornerMerge of the previous one kept. Dropping corners
// of a convex polygon keeps it convex.
std::vector<Vec2> merge_close_corners(const std::vector<Vec2>& hull) {
  std::vector<Vec2> kept;
  for (const Vec2 v : hull) {
    if (kept.empty() || planner::norm(v - kept.back()) >= kCornerMerge) kept.push_back(v);
  }
  while (kept.size() > 3 && planner::norm(kept.front() - kept.back()) < kCornerMerge) kept.pop_back();
  return kept.size() >= 3 ? kept : hull;
}

void translate(std::vector<Vec2>& polygon, Vec2 offset) {
  for (Vec2& v : polygon) v += offset;
}

planner::Aabb bounds(const std::vector<Vec2>& polygon) {
  planner::Aabb box;
  for (const Vec2 v : polygon) box.expand(v);
  return box;
}

// Moves overlapping footprints apart, half each way, until none overlap.
void separate(std::vector<std::vector<Vec2>>& footprints, Observation& out) {
  for (int round = 0; round < kSeparationRounds; ++round) {
    bool moved = false;
    for (std::size_t i = 0; i < footprints.size(); ++i) {
      for (std::size_t j = i + 1; j < footprints.size(); ++j) {
        if (!bounds(footprints[i]).intersects(bounds(footprints[j]))) continue;
        const std::optional<Penetration> p = penetration(footprints[i], footprints[j]);
        if (!p) continue;
        const double half = 0.5 * (p->depth + kSeparationGap);
        translate(footprints[i], p->axis * -half);
        translate(footprints[j], p->axis * half);
        out.largest_overlap = std::max(out.largest_overlap, p->depth);
        ++out.overlaps_resolved;
        moved = true;
      }
    }
    if (!moved) return;
  }
  throw ObservationError("observation: overlapping footprints could not be separated");
}

}  // namespace

Observer::Observer(ObservationNoise noise, std::uint64_t seed) : noise_(noise), random_(seed) {}

Observation Observer::observe(const SimWorld& world) {
  Observation out;
  std::vector<std::vector<Vec2>> footprints;
  std::vector<double> heights;
  for (std::size_t i = 0; i < world.object_count(); ++i) {
    if (!world.on_table(i)) continue;
    std::vector<Vec2> projected;
    double top = 0.0;
    for (const Vec3& v : world.object_vertices(i)) {
      projected.push_back({v.x, v.y});
      top = std::max(top, v.z);
    }
    planner::ConvexPolygon hull = planner::convex_hull(merge_close_corners(planner::convex_hull(projected).vertices()));
    if (noise_.position > 0.0 || noise_.yaw > 0.0) {
      const double turn = random_.normal(noise_.yaw);
      const Vec2 shift{random_.normal(noise_.position), random_.normal(noise_.position)};
      hull = hull.rotated(turn, hull.centroid()).translated(shift);
    }
    footprints.push_back(hull.vertices());
    heights.push_back(top);
    out.world_index.push_back(i);
  }
  separate(footprints, out);

  planner::Workspace workspace = world.workspace();
  std::vector<planner::ObjectSpec> specs;
  for (std::size_t k = 0; k < footprints.size(); ++k) {
    const planner::Aabb box = bounds(footprints[k]).inflated(kWorkspaceMargin);
    if (box.min.x < workspace.min.x || box.min.y < workspace.min.y || box.max.x > workspace.max.x ||
        box.max.y > workspace.max.y) {
      workspace.min = {std::min(workspace.min.x, box.min.x), std::min(workspace.min.y, box.min.y)};
      workspace.max = {std::max(workspace.max.x, box.max.x), std::max(workspace.max.y, box.max.y)};
    }
    specs.push_back({world.object_id(out.world_index[k]), std::move(footprints[k]), heights[k]});
  }
  try {
    out.scene = planner::build_scene(specs, workspace, world.bin());
  } catch (const planner::InvalidScene& e) {
    throw ObservationError(std::string("observation: ") + e.what());
  }
  return out;
}

}  // namespace pushmog::sim
