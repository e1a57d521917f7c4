// What the controller asks the service for: `planner.request` with the table's workspace and bin
// and the policy. The same request drives the controller's own perception (object-map mode and
// the final count), so that both see the table through one calibration.
#pragma once

#include <nlohmann/json.hpp>

#include "pushmog/api/perception_request.hpp"
#include "pushmog/cell/cell_config.hpp"

namespace pushmog::cell {

// The image request's JSON part (calibration, perception, gripper, options, ...).
nlohmann::json planning_request(const CellConfig& config);
// The scene request of object-map mode: the same without the image-only fields; the caller adds
// `objects`.
nlohmann::json scene_request(const CellConfig& config);
// The request as the service reads it. Throws api::ValidationError.
api::PerceptionRequest perception_request(const CellConfig& config);

}  // namespace pushmog::cell
