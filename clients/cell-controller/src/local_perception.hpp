// Perception in the controller's process, with the calibration and options of the planning
// request: the object map of object-map mode and the count of the final image.
#pragma once

#include <nlohmann/json.hpp>

#include "pushmog/drivers/camera/camera.hpp"
#include "pushmog/api/perception_request.hpp"

namespace pushmog::cell {

// The scene request's `objects` array. Throws CellFault(camera) for a frame perception cannot
// use (no markers, a bad depth image).
nlohmann::json perceive_objects(const drivers::camera::Frame& frame, const api::PerceptionRequest& request);

}  // namespace pushmog::cell
