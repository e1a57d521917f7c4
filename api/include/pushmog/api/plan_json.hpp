// A plan in the wire contract (shared/examples/plan-small.json): clusters, steps, metrics.
#pragma once

#include <nlohmann/json.hpp>

#include "pushmog/planner/plan.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::api {

struct PlanOutput {
  double planning_ms = 0.0;       // measured by the caller: the planner is pure
  bool predicted_scenes = false;  // add "scene_after" to every step
};

// Objects are named by their ids in `scene`, the scene the plan was made for. Beyond the
// contract's fields: pushes carry contact_travel and object_travel, grasps robustness,
// closed_width and feasible, metrics infeasible_grasps. Real numbers are rounded to 1e-6 of
// their unit (metres, radians, milliseconds).
nlohmann::ordered_json plan_to_json(const planner::Scene& scene, const planner::Plan& plan,
                                    const PlanOutput& output);

}  // namespace pushmog::api
