// What perception saw, as a scene the planner takes: the perceived objects validated like the
// objects of a sent scene (planner::build_scene), those that cannot be planned for left out
// and listed with the reason. A camera routinely sees objects partly outside the workspace, or
// two outlines that touch: the rest of the table is still planned for.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pushmog/api/limits.hpp"
#include "pushmog/api/perception_request.hpp"
#include "pushmog/planner/perception.hpp"

namespace pushmog::api {

struct RejectedObject {
  std::string id;
  std::vector<planner::Vec2> polygon;
  std::string reason;
};

struct PerceivedScene {
  SceneRequest request;               // the JSON part's fields with the objects kept
  perception::Perception perception;  // every object perceived, kept or not
  // Per object of request.scene, its index in perception.objects.
  std::vector<std::size_t> kept;
  std::vector<RejectedObject> rejected;  // in image order
};

// Polygons and heights are rounded to the wire's precision first (1e-6 m), so that the scene
// planned is the one the answer writes: posted back as JSON, it plans the same. Left out: an
// unusable polygon or height, an object not wholly inside the workspace, an object that
// overlaps one found before it in the image. Throws ValidationError (/options/predicted_scenes)
// when predicted scenes are asked for and more objects are kept than they allow.
PerceivedScene perceived_scene(const PerceptionRequest& request, perception::Perception perception,
                               const Limits& limits = {});

}  // namespace pushmog::api
