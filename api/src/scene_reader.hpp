// The scene request reader, for the requests that carry a scene plus fields of their own
// (POST /v1/grasps adds `clusters`): their readers add their problems to the same list, so
// that one answer names every bad field of the request.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "problems.hpp"
#include "pushmog/api/limits.hpp"
#include "pushmog/api/scene_request.hpp"

namespace pushmog::api::detail {

// Where a request's objects come from.
enum class ObjectSource {
  // `objects` is required. The fields a /v1/perceive answer adds (calibration, image,
  // perception_ms, rejected; per object confidence, height_source, contour_px) are checked for
  // their type and otherwise ignored, so that the answer can be posted as it is.
  request,
  // The JSON part of an image request: no `objects`, they come from the image. The scene
  // returned holds the workspace and bin, no objects.
  image,
};

// Adds every problem of the scene fields to `problems` and returns what could be read (valid
// only when no problem was added). `extra_fields` are top-level names the caller reads itself.
// Throws ValidationError at once when the request is not an object: nothing else can be read.
SceneRequest read_scene_request(const nlohmann::json& request, const Limits& limits, Problems& problems,
                                std::initializer_list<std::string_view> extra_fields = {},
                                ObjectSource source = ObjectSource::request);

// The words for the refusals a perceived scene shares with a sent one.
std::string predicted_scenes_limit(const Limits& limits);
std::string outside_workspace(const planner::Workspace& workspace, bool workspace_given);

}  // namespace pushmog::api::detail
