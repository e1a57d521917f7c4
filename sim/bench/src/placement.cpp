#include "pushmog/bench/placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include "pushmog/sim/random.hpp"

namespace pushmog::bench {

namespace {

using planner::Vec2;

// Rejection sampling gives up on an object after this many draws.
constexpr int kPlacementAttempts = 100'000;
// The bin sits this far beyond the workspace's +x side, as in planner::generate_scene.
constexpr double kBinDistance = 0.15;

double circumradius(const ObjectShape& shape) {
  const Vec2 c = planner::ConvexPolygon::from_points(shape.footprint).centroid();
  double r = 0.0;
  for (const Vec2 v : shape.footprint) r = std::max(r, planner::norm(v - c));
  return r;
}

planner::Workspace default_workspace(int objects, double radius, double coverage) {
  const double area = std::max(objects, 1) * std::numbers::pi * radius * radius / coverage;
  const double width = std::sqrt(area * 7.0 / 5.0);
  return {{0.0, 0.0}, {width, area / width}};
}

}  // namespace

planner::Scene place_object_set(const std::vector<ObjectShape>& set, const PlacementParams& params) {
  if (params.objects < 0 || static_cast<std::size_t>(params.objects) > set.size()) {
    throw std::invalid_argument("placement: objects must be in [0, " + std::to_string(set.size()) +
                                "], the size of the object set");
  }
  if (!(params.coverage > 0.0 && params.coverage < 1.0)) {
    throw std::invalid_argument("placement: coverage must be in (0, 1)");
  }
  double radius = 0.0;
  for (const ObjectShape& s : set) radius = std::max(radius, circumradius(s));
  const planner::Workspace ws = params.workspace.value_or(default_workspace(params.objects, radius, params.coverage));
  sim::Random random(params.seed);

  // Fisher-Yates: the first `objects` of a random order are a draw without replacement.
  std::vector<std::size_t> order(set.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[random.below(i)]);

  std::vector<Vec2> centers;
  std::vector<planner::ObjectSpec> specs;
  for (int k = 0; k < params.objects; ++k) {
    const ObjectShape& shape = set[order[static_cast<std::size_t>(k)]];
    const double turn = random.uniform(0.0, 2.0 * std::numbers::pi);
    std::optional<Vec2> center;
    for (int attempt = 0; attempt < kPlacementAttempts && !center; ++attempt) {
      const Vec2 c{random.uniform(ws.min.x + radius, ws.max.x - radius),
                   random.uniform(ws.min.y + radius, ws.max.y - radius)};
      if (std::none_of(centers.begin(), centers.end(), [&](Vec2 o) { return planner::norm(o - c) < 2.0 * radius; })) {
        center = c;
      }
    }
    if (!center) {
      throw std::runtime_error("placement: placed " + std::to_string(k) + " of " + std::to_string(params.objects) +
                               " objects; the rest do not fit the workspace");
    }
    centers.push_back(*center);
    const planner::ConvexPolygon footprint = planner::ConvexPolygon::from_points(shape.footprint);
    const planner::ConvexPolygon placed =
        footprint.rotated(turn, footprint.centroid()).translated(*center - footprint.centroid());
    specs.push_back({shape.id, placed.vertices(), shape.height});
  }
  return planner::build_scene(specs, ws, {ws.max.x + kBinDistance, 0.5 * (ws.min.y + ws.max.y)});
}

}  // namespace pushmog::bench
