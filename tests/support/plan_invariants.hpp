// An independent check of a plan against the scene it was made for: what the planner
// promises, re-derived with CGAL's exact geometry rather than the planner's own fast code.
#pragma once

#include <string>
#include <vector>

#include "pushmog/planner/params.hpp"
#include "pushmog/planner/plan.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::testing {

// Every violated promise, one line each; empty when the plan keeps them all.
std::vector<std::string> plan_violations(const planner::Scene& scene, const planner::PlanOptions& options,
                                         const planner::Plan& plan);

// Field-by-field equality, doubles compared exactly: "same seed, same plan".
bool same_plan(const planner::Plan& a, const planner::Plan& b);

}  // namespace pushmog::testing
