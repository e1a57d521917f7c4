// The answer of POST /v1/perceive: the perceived scene in the wire form of a scene request, so
// that it can be posted to the planning routes as it is, with what perception adds.
#pragma once

#include <nlohmann/json.hpp>

#include "pushmog/api/perceived_scene.hpp"

namespace pushmog::api {

struct PerceptionOutput {
  int image_width = 0;
  int image_height = 0;
  double perception_ms = 0.0;  // measured by the caller: perception is pure
};

// scene_request_to_json's fields but deadline_ms (objects with confidence, height_source and
// contour_px besides), then `rejected`, `calibration`, `image` and `perception_ms`. Real
// numbers are rounded to 1e-6 of their unit but for the homography, written in full: its
// entries are metres per pixel.
nlohmann::ordered_json perceived_scene_to_json(const PerceivedScene& scene, const PerceptionOutput& output);

}  // namespace pushmog::api
