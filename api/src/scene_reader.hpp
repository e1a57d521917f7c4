// The scene request reader, for the requests that carry a scene plus fields of their own
// (POST /v1/grasps adds `clusters`): their readers add their problems to the same list, so
// that one answer names every bad field of the request.
#pragma once

#include <initializer_list>
#include <string_view>

#include <nlohmann/json.hpp>

#include "problems.hpp"
#include "pushmog/api/limits.hpp"
#include "pushmog/api/scene_request.hpp"

namespace pushmog::api::detail {

// Adds every problem of the scene fields to `problems` and returns what could be read (valid
// only when no problem was added). `extra_fields` are top-level names the caller reads itself.
// Throws ValidationError at once when the request is not an object: nothing else can be read.
SceneRequest read_scene_request(const nlohmann::json& request, const Limits& limits, Problems& problems,
                                std::initializer_list<std::string_view> extra_fields = {});

}  // namespace pushmog::api::detail
