#include "pushmog/api/scene_json.hpp"

#include "option_fields.hpp"
#include "wire_number.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::ordered_json;
using detail::wire_number;
using detail::wire_point;

Json polygon_json(const planner::ConvexPolygon& polygon) {
  Json points = Json::array();
  for (const planner::Vec2 v : polygon.vertices()) points.push_back(wire_point(v));
  return points;
}

// Only what differs from the defaults: a request that leaves the options alone reads the same
// whatever the defaults become, and a generated scene stays in the example's shape.
Json options_json(const planner::PlanOptions& options, bool predicted_scenes) {
  const planner::PlanOptions defaults;
  Json json = Json::object();
  if (options.seed != defaults.seed) json["seed"] = options.seed;
  if (options.clustering.linkage != defaults.clustering.linkage) {
    json["linkage"] = std::string(planner::to_string(options.clustering.linkage));
  }
  // The table's accessors take a mutable PlanOptions; reading through copies keeps the
  // request const.
  planner::PlanOptions value = options;
  planner::PlanOptions fallback = defaults;
  for (const detail::RealOption& option : detail::kRealOptions) {
    if (option.field(value) != option.field(fallback)) {
      json[std::string(option.name)] = wire_number(option.field(value));
    }
  }
  for (const detail::IntegerOption& option : detail::kIntegerOptions) {
    if (option.field(value) != option.field(fallback)) {
      json[std::string(option.name)] = option.field(value);
    }
  }
  if (predicted_scenes) json["predicted_scenes"] = true;
  return json;
}

}  // namespace

Json scene_request_to_json(const SceneRequest& request) {
  const planner::Scene& scene = request.scene;
  const planner::Gripper& gripper = request.options.gripper;
  Json objects = Json::array();
  for (const planner::Object& object : scene.objects) {
    objects.push_back({{"id", object.id},
                       {"polygon", polygon_json(object.polygon)},
                       {"height", wire_number(object.height)}});
  }
  Json json = {
      {"objects", std::move(objects)},
      {"gripper",
       {{"max_opening", wire_number(gripper.max_opening)},
        {"pad_width", wire_number(gripper.pad_width)},
        {"pad_thickness", wire_number(gripper.pad_thickness)},
        {"push_opening_fraction", wire_number(gripper.push_opening_fraction)}}},
      {"workspace",
       {{"min", wire_point(scene.workspace.min)}, {"max", wire_point(scene.workspace.max)}}},
      {"bin", {{"position", wire_point(scene.bin)}}},
      {"policy", std::string(planner::to_string(request.options.policy))},
  };
  Json options = options_json(request.options, request.predicted_scenes);
  if (!options.empty()) json["options"] = std::move(options);
  if (request.deadline) json["deadline_ms"] = request.deadline->count();
  return json;
}

}  // namespace pushmog::api
