// The request of POST /v1/render: a scene request, optionally with the plan to draw over it
// ("plan", as POST /v1/plan answers it); or a POST /v1/plan answer of an image, which carries
// its scene as "perceived_scene".
#pragma once

#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "pushmog/api/limits.hpp"
#include "pushmog/api/scene_request.hpp"
#include "pushmog/planner/plan.hpp"

namespace pushmog::api {

struct RenderRequest {
  SceneRequest scene;
  // Objects by index into scene.scene.objects. Absent: the scene is to be planned first.
  std::optional<planner::Plan> plan;
};

// Throws ValidationError naming every bad field by pointer into the body as sent: under /plan
// for a plan beside a scene, under /perceived_scene for the scene of an image plan answer. An
// image plan answer may carry the request's deadline_ms beside its plan or in its scene.
// The plan is read as drawn, not checked as planned: its steps must be well-formed and name
// the scene's objects and the plan's clusters, and the plan no more steps than
// Limits::max_objects allows (four per object).
RenderRequest parse_render_request(const nlohmann::json& request, const Limits& limits = {});

}  // namespace pushmog::api
