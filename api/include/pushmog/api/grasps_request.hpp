// The request of POST /v1/grasps: a scene request plus the clusters to grasp, each a list of
// object ids (typically the clusters of an earlier /v1/pushes answer, with the objects at the
// poses its pushes left them).
#pragma once

#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushmog/api/limits.hpp"
#include "pushmog/api/scene_request.hpp"

namespace pushmog::api {

struct GraspsRequest {
  SceneRequest scene;
  // Object indices into scene.scene.objects; every cluster non-empty, no object in two.
  std::vector<std::vector<int>> clusters;
};

// Throws ValidationError naming every bad field of the scene and of `clusters` (an unknown id
// is "/clusters/1/0: unknown object id \"zz\"").
GraspsRequest parse_grasps_request(const nlohmann::json& request, const Limits& limits = {});
// The same from text; also throws MalformedJson and NestingTooDeep.
GraspsRequest parse_grasps_request_text(std::string_view text, const Limits& limits = {});

}  // namespace pushmog::api
