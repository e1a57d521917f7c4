#include "pushmog/cell/group_fusion.hpp"

#include <algorithm>
#include <optional>

namespace pushmog::cell {

GroupFusion fuse_group(nlohmann::json& objects, const GroupMatch& match, const std::vector<PredictedObject>& group,
                       const planner::FusionParams& camera, double prediction_sigma) {
  if (!objects.is_array()) throw PlanFormatError("/objects: not an array");
  planner::Scene seen;
  std::vector<std::optional<planner::PositionPrior>> priors(objects.size());
  for (std::size_t k = 0; k < objects.size(); ++k) {
    seen.objects.push_back(
        {objects[k].value("id", std::string()), read_footprint(objects[k], "/objects/" + std::to_string(k)), 0.0});
  }
  for (const FoundObject& f : match.found) {
    const auto member = std::find_if(group.begin(), group.end(), [&](const PredictedObject& p) { return p.id == f.id; });
    const auto object = std::find_if(seen.objects.begin(), seen.objects.end(),
                                     [&](const planner::Object& o) { return o.id == f.seen_id; });
    if (member == group.end() || object == seen.objects.end()) continue;
    priors[static_cast<std::size_t>(object - seen.objects.begin())] =
        member->pushed_along == planner::Vec2{}
            ? planner::PositionPrior::isotropic(member->centroid, camera.observation_sigma)
            : planner::PositionPrior::after_push(member->centroid, member->pushed_along, prediction_sigma,
                                                 camera.observation_sigma);
  }
  const planner::FusedTable fused = planner::fuse_positions(seen, priors, camera);
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const planner::Vec2 by = fused.scene.objects[k].polygon.centroid() - seen.objects[k].polygon.centroid();
    if (by.x == 0.0 && by.y == 0.0) continue;
    for (nlohmann::json& v : objects[k]["polygon"]) v = {v[0].get<double>() + by.x, v[1].get<double>() + by.y};
  }
  return {fused.fused, fused.gated, fused.kept_as_seen};
}

}  // namespace pushmog::cell
