// A plan request on the wire (objects, gripper, workspace, bin, policy, options, deadline_ms)
// to planner types, validating every field. Units are SI: metres and radians, in the table
// frame; the deadline is in milliseconds.
#pragma once

#include <chrono>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "pushmog/api/limits.hpp"
#include "pushmog/planner/params.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::api {

struct SceneRequest {
  planner::Scene scene;
  planner::PlanOptions options;
  bool predicted_scenes = false;  // the plan carries the scene after each step
  // How long the client will wait for the answer, counted by the server from the request's
  // arrival; the planner itself never reads a clock.
  std::optional<std::chrono::milliseconds> deadline;
};

// Everything but `objects` has a default: the Robotiq 2F-85 gripper, workspace [0, 0]..[0.6,
// 0.4], bin [0.75, 0.2], policy push-mog, the planner's default parameters. An empty objects
// list is a valid scene. Throws ValidationError listing every bad field by JSON pointer.
SceneRequest parse_scene_request(const nlohmann::json& request, const Limits& limits = {});
// The same from text; also throws MalformedJson and NestingTooDeep. (A separate name: json
// converts implicitly from strings, so an overload would be ambiguous.)
SceneRequest parse_scene_request_text(std::string_view text, const Limits& limits = {});

}  // namespace pushmog::api
