#include "pushmog/cell/planning_request.hpp"

namespace pushmog::cell {

nlohmann::json planning_request(const CellConfig& config) {
  nlohmann::json request = config.planner.request;
  const planner::Workspace& w = config.table.workspace;
  request["workspace"] = {{"min", {w.min.x, w.min.y}}, {"max", {w.max.x, w.max.y}}};
  request["bin"] = {{"position", {config.table.bin.x, config.table.bin.y}}};
  request["policy"] = config.planner.policy;
  return request;
}

nlohmann::json scene_request(const CellConfig& config) {
  nlohmann::json request = planning_request(config);
  request.erase("calibration");
  request.erase("perception");
  return request;
}

api::PerceptionRequest perception_request(const CellConfig& config) {
  return api::parse_perception_request(planning_request(config));
}

}  // namespace pushmog::cell
