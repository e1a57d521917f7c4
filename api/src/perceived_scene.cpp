// Each perceived object is checked on its own first (polygon, height, inside the workspace),
// as the scene request reader checks a sent one, so that its reason is written for a client;
// then the planner's build_scene finds the overlaps among the rest. Overlaps are rare (the
// outlines come from disjoint image regions; parallax correction can make two touch), so the
// object each overlapping one overlaps is looked up only for the reason's sake.
#include "pushmog/api/perceived_scene.hpp"

#include <cmath>
#include <optional>
#include <utility>

#include "pushmog/api/errors.hpp"
#include "pushmog/planner/geometry.hpp"
#include "scene_reader.hpp"
#include "wire_number.hpp"

namespace pushmog::api {
namespace {

using detail::wire_number;

struct Candidate {
  std::size_t index;  // in perception.objects
  planner::ObjectSpec spec;
  planner::ConvexPolygon polygon;
};

std::vector<planner::Vec2> wire_polygon(const std::vector<planner::Vec2>& points) {
  std::vector<planner::Vec2> rounded;
  rounded.reserve(points.size());
  for (const planner::Vec2 p : points) rounded.push_back({wire_number(p.x), wire_number(p.y)});
  return rounded;
}

// The object on its own; nullopt and the reason when it cannot be planned for.
std::optional<Candidate> candidate(const perception::PerceivedObject& object, std::size_t index,
                                   const planner::Workspace& workspace, const Limits& limits, std::string& reason) {
  std::vector<planner::Vec2> points = wire_polygon(object.polygon);
  std::optional<planner::ConvexPolygon> polygon;
  try {
    polygon = planner::ConvexPolygon::from_points(points);
  } catch (const planner::InvalidPolygon& invalid) {
    reason = std::string("polygon: ") + invalid.what();
    return std::nullopt;
  }
  const double height = wire_number(object.height);
  if (!(height > 0) || height > limits.max_abs_coordinate) {
    reason = "height: must be a positive number (metres)";
    return std::nullopt;
  }
  if (!planner::inside_box(*polygon, workspace.min, workspace.max)) {
    reason = "polygon: " + detail::outside_workspace(workspace, true);
    return std::nullopt;
  }
  return Candidate{index, {object.id, std::move(points), height}, *std::move(polygon)};
}

std::string overlap_reason(const std::vector<Candidate>& candidates, std::size_t k, const std::string& fallback) {
  for (std::size_t j = 0; j < k; ++j) {
    if (planner::overlaps(candidates[k].polygon, candidates[j].polygon)) {
      return "polygon: overlaps '" + candidates[j].spec.id + "', found before it in the image";
    }
  }
  return fallback;
}

}  // namespace

PerceivedScene perceived_scene(const PerceptionRequest& request, perception::Perception perception,
                               const Limits& limits) {
  PerceivedScene result{request.scene, std::move(perception), {}, {}};
  const planner::Workspace& workspace = request.scene.scene.workspace;
  const std::vector<perception::PerceivedObject>& objects = result.perception.objects;
  std::vector<std::optional<std::string>> reasons(objects.size());
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::string reason;
    if (std::optional<Candidate> c = candidate(objects[i], i, workspace, limits, reason)) {
      candidates.push_back(*std::move(c));
    } else {
      reasons[i] = std::move(reason);
    }
  }
  // An overlap is reported for the later object of each pair, so leaving out every object
  // reported leaves no overlap, unless the defect cap cut the list short: then another round.
  for (;;) {
    std::vector<planner::ObjectSpec> specs;
    specs.reserve(candidates.size());
    for (const Candidate& c : candidates) specs.push_back(c.spec);
    try {
      result.request.scene = planner::build_scene(specs, workspace, request.scene.scene.bin, candidates.size() + 1);
      break;
    } catch (const planner::InvalidScene& invalid) {
      std::vector<bool> dropped(candidates.size(), false);
      for (const planner::SceneDefect& defect : invalid.defects()) {
        if (defect.object_index < 0) throw;  // the workspace or bin: read and checked before
        const auto k = static_cast<std::size_t>(defect.object_index);
        if (dropped[k]) continue;
        dropped[k] = true;
        reasons[candidates[k].index] = overlap_reason(candidates, k, defect.field + ": " + defect.message);
      }
      std::vector<Candidate> left;
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        if (!dropped[k]) left.push_back(std::move(candidates[k]));
      }
      candidates = std::move(left);
    }
  }
  for (const Candidate& c : candidates) result.kept.push_back(c.index);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (reasons[i]) result.rejected.push_back({objects[i].id, objects[i].polygon, *reasons[i]});
  }
  if (result.request.predicted_scenes && candidates.size() > limits.max_objects_with_predicted_scenes) {
    throw ValidationError({{"/options/predicted_scenes", detail::predicted_scenes_limit(limits) + " (the image has " +
                                                             std::to_string(candidates.size()) + ")"}},
                          0);
  }
  return result;
}

}  // namespace pushmog::api
