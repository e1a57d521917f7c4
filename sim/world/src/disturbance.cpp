#include "pushmog/sim/disturbance.hpp"

#include <algorithm>
#include <cmath>

namespace pushmog::sim {

std::vector<BodyPose> snapshot(const SimWorld& world) {
  std::vector<BodyPose> poses;
  poses.reserve(world.object_count());
  for (std::size_t i = 0; i < world.object_count(); ++i) poses.push_back(world.object_pose(i));
  return poses;
}

ObjectMotion motion_of(std::size_t object, const BodyPose& before, const BodyPose& after) {
  // trace(R_before^T R_after) = 1 + 2 cos(angle of the relative rotation).
  double trace = 0.0;
  for (std::size_t k = 0; k < 9; ++k) trace += before.rotation[k] * after.rotation[k];
  return {object, std::hypot(after.position.x - before.position.x, after.position.y - before.position.y),
          std::acos(std::clamp(0.5 * (trace - 1.0), -1.0, 1.0))};
}

std::vector<ObjectMotion> moved_objects(const SimWorld& world, const std::vector<BodyPose>& before,
                                        const std::vector<std::size_t>& exempt,
                                        const DisturbanceThresholds& thresholds) {
  std::vector<ObjectMotion> moved;
  for (std::size_t i = 0; i < world.object_count(); ++i) {
    if (!world.on_table(i) || std::binary_search(exempt.begin(), exempt.end(), i)) continue;
    const ObjectMotion m = motion_of(i, before[i], world.object_pose(i));
    if (m.displacement > thresholds.displacement || m.rotation > thresholds.rotation) {
      moved.push_back(m);
    }
  }
  return moved;
}

}  // namespace pushmog::sim
