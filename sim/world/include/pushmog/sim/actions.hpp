// Plan steps executed in the world the way the paper's robot executes them (Sec. V-A).
#pragma once

#include "pushmog/planner/plan.hpp"
#include "pushmog/sim/observer.hpp"
#include "pushmog/sim/sim_world.hpp"
#include "pushmog/sim/step_report.hpp"

namespace pushmog::sim {

// `observation` is what the plan was made from: it maps the step's object indices to world
// objects and gives the pushed object's height. Both throw SimulationError.

// 1) open the jaws to the push opening, 2) move above the start, 3) lower until the pads'
// centre is at the object's mid-height (pad bottoms no lower than the table clearance),
// 4) move along the line to the end at the push speed, 5) lift; then let things settle.
PushReport execute_push(SimWorld& world, const Observation& observation, const planner::PushStep& push,
                        const DisturbanceThresholds& thresholds = {});

// 2) move above the centre, 3) open to the plan's opening, 4) lower until the pad bottoms are
// just above the table, 5) close with the force limit, 6) lift, carry out of the workspace to
// the bin; what went up with the hand is transported (taken off the table), then the jaws open.
GraspReport execute_grasp(SimWorld& world, const Observation& observation, const planner::GraspStep& grasp,
                          const DisturbanceThresholds& thresholds = {});

}  // namespace pushmog::sim
