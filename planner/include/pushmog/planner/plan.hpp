// The plan: clusters, then the ordered steps (fork pushes and grasps) and summary figures.
// Object references are indices into Scene::objects.
#pragma once

#include <cstddef>
#include <variant>
#include <vector>

#include "pushmog/planner/geometry.hpp"
#include "pushmog/planner/params.hpp"

namespace pushmog::planner {

struct Pose {
  Vec2 position;     // centroid
  double yaw = 0.0;  // rotation from the input pose (rad)
};

struct Cluster {
  int id = 0;
  std::vector<int> objects;
  double grasp_diameter = 0.0;  // sum of the members' minimum widths d*
};

struct PushStep {
  int cluster = 0;
  int object = 0;
  Vec2 start;               // gripper centre where the push begins
  Vec2 end;                 // gripper centre where it ends
  double jaw_axis = 0.0;    // perpendicular to end - start, in [0, pi)
  double jaw_opening = 0.0; // between the pads' inner faces
  double contact_travel = 0.0;  // jaws travel this far before touching the object
  double object_travel = 0.0;   // then the object moves this far along the push
  Pose object_pose_after;
};

struct GraspStep {
  int cluster = 0;
  std::vector<int> objects;  // what the grasp is meant to lift
  Vec2 center;
  double jaw_axis = 0.0;     // closing axis in [0, pi)
  double jaw_opening = 0.0;  // opening before closing
  int expected_count = 0;    // objects the squeeze model predicts lifted
  double robustness = 0.0;   // fraction of perturbed poses in which all of them still are
  double closed_width = 0.0; // predicted distance between the pads once the chain clamps
  // False when no candidate passed the filters and this is the least bad one (its pads may
  // touch a neighbour); expected_count is then 0.
  bool feasible = true;
};

using Step = std::variant<PushStep, GraspStep>;

struct PlanMetrics {
  int clusters = 0;
  int pushes = 0;
  int trips = 0;
  double expected_opt = 0.0;  // sum of expected counts / trips
  int infeasible_grasps = 0;
};

struct Plan {
  Policy policy = Policy::push_mog;
  std::vector<Cluster> clusters;  // in execution order
  std::vector<Step> steps;
  PlanMetrics metrics;
};

}  // namespace pushmog::planner
