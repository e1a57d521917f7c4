// A trip's group found again in a new image of the table. Perception names what it sees afresh
// each time (p1, p2, ...), so the group's objects are found by where they should be: each
// object's centroid as the trip's pushes predicted it (or where it was seen, if not pushed)
// against the centroids seen now.
#pragma once

#include <string>
#include <vector>

#include "pushmog/cell/plan_view.hpp"
#include "pushmog/planner/geometry.hpp"

namespace pushmog::cell {

struct PredictedObject {
  std::string id;           // in the plan's image
  planner::Vec2 centroid;   // where the plan has it now
  // The trip's last push of it, end minus start; zero when not pushed (then `centroid` is where
  // the plan's image saw it).
  planner::Vec2 pushed_along;
};

struct FoundObject {
  std::string id;        // in the plan's image
  std::string seen_id;   // in the new image
  double distance = 0.0; // between the predicted and the seen centroid (m)
};

struct GroupMatch {
  std::vector<FoundObject> found;    // in the group's order
  std::vector<std::string> missing;  // nothing seen within the tolerance of where it should be
};

// Nearest pairs first: every (group object, seen object) pair whose centroids lie within
// `tolerance` (m), taken in order of distance, each object of either side at most once. So an
// object that drifted is not taken for its partner when the partner itself is where it should
// be. Throws std::invalid_argument for a tolerance that is not positive.
GroupMatch match_group(const std::vector<PredictedObject>& group, const std::vector<SeenObject>& seen,
                       double tolerance);

}  // namespace pushmog::cell
