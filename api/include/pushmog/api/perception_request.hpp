// The JSON part of an image request (POST /v1/perceive, and POST /v1/plan with an image): how
// the camera relates to the table (`calibration`), how the image is read (`perception`), and
// everything a scene request has but its objects, which come from the image.
#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

#include "pushmog/api/limits.hpp"
#include "pushmog/api/scene_request.hpp"
#include "pushmog/planner/perception.hpp"

namespace pushmog::api {

struct PerceptionRequest {
  // Gripper, workspace, bin, policy, options and deadline; no objects.
  SceneRequest scene;
  // Without image_to_table or table_pose, the markers: default_marker_layout(workspace) unless
  // `calibration.markers` says otherwise.
  perception::CalibrationInput calibration;
  // `region` is the workspace: objects are looked for where they can be planned for.
  perception::PerceptionOptions options;
};

// Every field has a default: `{}` is a valid request (default workspace and markers).
// Throws ValidationError listing every bad field by JSON pointer into the JSON part.
PerceptionRequest parse_perception_request(const nlohmann::json& request, const Limits& limits = {});
// The same from text; also throws MalformedJson and NestingTooDeep.
PerceptionRequest parse_perception_request_text(std::string_view text, const Limits& limits = {});

}  // namespace pushmog::api
