// Which objects a step moved: poses before, compared with poses after.
#pragma once

#include <cstddef>
#include <vector>

#include "pushmog/sim/sim_world.hpp"
#include "pushmog/sim/step_report.hpp"

namespace pushmog::sim {

// Every object's pose (parked ones too, so indices stay world indices).
std::vector<BodyPose> snapshot(const SimWorld& world);

ObjectMotion motion_of(std::size_t object, const BodyPose& before, const BodyPose& after);

// Objects on the table that moved beyond the thresholds since `before` (from snapshot()),
// skipping those in `exempt` (sorted).
std::vector<ObjectMotion> moved_objects(const SimWorld& world, const std::vector<BodyPose>& before,
                                        const std::vector<std::size_t>& exempt,
                                        const DisturbanceThresholds& thresholds);

}  // namespace pushmog::sim
