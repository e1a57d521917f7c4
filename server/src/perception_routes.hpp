// The image routes as functions from the parts of an image request to an answer body,
// independent of HTTP, like the planning routes: POST /v1/perceive, and POST /v1/plan with an
// image. They throw what the planning routes throw, and perception's PerceptionError besides.
#pragma once

#include <string>

#include "planning_routes.hpp"
#include "pushmog/api/limits.hpp"
#include "pushmog/planner/perception.hpp"
#include "request_body.hpp"

namespace pushmog::server {

struct ImageLimitsConfig {
  api::Limits request;              // the JSON part and the perceived scene
  perception::ImageLimits decoded;  // the image and depth as decoded
};

struct ImageAnswer {
  std::string body;
  double perception_seconds = 0.0;  // decoding, perceiving and building the scene: for /metrics
};

// The perceived scene (api::perceived_scene_to_json).
ImageAnswer answer_perceive(const ImageParts& parts, const ImageLimitsConfig& limits, Received received);
// The plan of the perceived scene, with the perceived scene as `perceived_scene`.
ImageAnswer answer_plan_image(const ImageParts& parts, const ImageLimitsConfig& limits, Received received);

}  // namespace pushmog::server
