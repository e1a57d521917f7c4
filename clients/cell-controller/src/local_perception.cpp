#include "local_perception.hpp"

#include "pushmog/cell/hardware.hpp"
#include "pushmog/planner/perception.hpp"

namespace pushmog::cell {

nlohmann::json perceive_objects(const drivers::camera::Frame& frame, const planner::Workspace& workspace) {
  perception::CalibrationInput calibration;
  calibration.markers = perception::default_marker_layout(workspace);
  perception::PerceptionOptions options;
  options.region = workspace;
  try {
    const perception::Perception seen =
        perception::perceive(frame.colour, frame.depth ? &*frame.depth : nullptr, calibration, options);
    nlohmann::json objects = nlohmann::json::array();
    for (const perception::PerceivedObject& o : seen.objects) {
      nlohmann::json polygon = nlohmann::json::array();
      for (const planner::Vec2& v : o.polygon) polygon.push_back({v.x, v.y});
      objects.push_back({{"id", o.id}, {"polygon", std::move(polygon)}, {"height", o.height}});
    }
    return objects;
  } catch (const perception::PerceptionError& e) {
    throw CellFault(FaultKind::camera, std::string("local perception: ") + e.what());
  }
}

namespace {

class LocalCounter final : public TableCounter {
 public:
  explicit LocalCounter(planner::Workspace workspace) : workspace_(workspace) {}
  std::size_t count(const drivers::camera::Frame& frame) override { return perceive_objects(frame, workspace_).size(); }

 private:
  planner::Workspace workspace_;
};

}  // namespace

std::unique_ptr<TableCounter> make_local_counter(const CellConfig& config) {
  return std::make_unique<LocalCounter>(config.table.workspace);
}

}  // namespace pushmog::cell
