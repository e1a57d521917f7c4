// A trip's group, found again after its pushes, moved toward where the plan has it
// (planner::fuse_positions): the camera's error per image is noise, a pushed object's place is
// mostly where the pads put it, so the two together locate the group better than either alone.
#pragma once

#include <nlohmann/json.hpp>

#include "pushmog/cell/group_match.hpp"
#include "pushmog/planner/position_fusion.hpp"

namespace pushmog::cell {

struct GroupFusion {
  int fused = 0;    // found objects moved toward their prior
  int drifted = 0;  // found objects further from their prior than the gate: left as seen
  bool kept_as_seen = false;  // the moved footprints could not be separated: the image as it is
};

// `objects` is the new image's object array (perception's answer: id, polygon, height); each
// found object's polygon is translated in place. The prior of a pushed member is its predicted
// position, known to `prediction_sigma` (m) along its push and as well as the camera sees across
// it; of any other, where the plan's image saw it, known as well as the camera sees. Objects not
// in the group stay as seen, unless a fused neighbour had to be separated from them.
// PlanFormatError for an object array perception should not have given.
GroupFusion fuse_group(nlohmann::json& objects, const GroupMatch& match, const std::vector<PredictedObject>& group,
                       const planner::FusionParams& camera, double prediction_sigma);

}  // namespace pushmog::cell
