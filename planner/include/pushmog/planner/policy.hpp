// The whole plan for a scene under one policy: clusters, pushes, grasps.
#pragma once

#include <vector>

#include "pushmog/planner/params.hpp"
#include "pushmog/planner/plan.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::planner {

// sog: one best single-object grasp per object. mog: clusters grasped where they lie. push-mog:
// clusters, fork pushes toward each cluster's central object, then grasps over the predicted
// poses. Pure and deterministic: the same scene and options give the same plan.
Plan make_plan(const Scene& scene, const PlanOptions& options);

// Object poses after each step: poses[k][i] is object i after step k, or nullopt-like
// `removed[k][i] == true` once a grasp has taken it. Replays the plan's own predictions.
struct PredictedScenes {
  std::vector<std::vector<Pose>> poses;
  std::vector<std::vector<bool>> removed;
};
PredictedScenes predict_scenes(const Scene& scene, const Plan& plan);

}  // namespace pushmog::planner
