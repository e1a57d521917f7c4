// A scene request back to its wire form (what `pushmog scene generate` writes).
#pragma once

#include <nlohmann/json.hpp>

#include "pushmog/api/scene_request.hpp"

namespace pushmog::api {

// objects, gripper, workspace, bin, policy; then `options` holding only the fields that differ
// from the defaults (omitted when none do), and deadline_ms when set. Real numbers are rounded
// to 1e-6 (micrometres, microradians). parse_scene_request reads the result back into the same
// request.
nlohmann::ordered_json scene_request_to_json(const SceneRequest& request);

}  // namespace pushmog::api
