#include "pushmog/sim/observer.hpp"

#include <algorithm>
#include <cmath>

#include "pushmog/planner/footprint_separation.hpp"
#include "pushmog/planner/geometry.hpp"

namespace pushmog::sim {

namespace {

using planner::Vec2;

// Footprints moved apart end this far from touching, well above the planner's 1 nm tolerance.
constexpr double kSeparationGap = 1e-6;  // m
// The hull of an upright prism's two rims has near-duplicate corners micrometres apart (the
// prism rests tilted by a few microradians); corners closer than this are one corner, so that
// the planner sees the footprint's real edges rather than slivers between them.
constexpr double kCornerMerge = 2e-4;  // m
// A grown workspace keeps this margin around an object that left the original one.
constexpr double kWorkspaceMargin = 1e-3;  // m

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
  try {
    const planner::Separation separated = planner::separate_footprints(footprints, kSeparationGap);
    out.overlaps_resolved = separated.resolved;
    out.largest_overlap = separated.largest;
  } catch (const planner::SeparationFailed& e) {
    throw ObservationError(std::string("observation: ") + e.what());
  }

  planner::Workspace workspace = world.workspace();
  std::vector<planner::ObjectSpec> specs;
  for (std::size_t k = 0; k < footprints.size(); ++k) {
    const planner::Aabb box = planner::Aabb::of(footprints[k]).inflated(kWorkspaceMargin);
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
