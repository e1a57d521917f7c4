#include "local_perception.hpp"

#include "pushmog/cell/hardware.hpp"
#include "pushmog/cell/planning_request.hpp"
#include "pushmog/planner/perception.hpp"

namespace pushmog::cell {

nlohmann::json perceive_objects(const drivers::camera::Frame& frame, const api::PerceptionRequest& request) {
  try {
    const perception::Perception seen = perception::perceive(frame.colour, frame.depth ? &*frame.depth : nullptr,
                                                             request.calibration, request.options);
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
  explicit LocalCounter(api::PerceptionRequest request) : request_(std::move(request)) {}
  std::size_t count(const drivers::camera::Frame& frame) override { return perceive_objects(frame, request_).size(); }

 private:
  api::PerceptionRequest request_;
};

}  // namespace

std::unique_ptr<TableCounter> make_local_counter(const CellConfig& config) {
  return std::make_unique<LocalCounter>(perception_request(config));
}

}  // namespace pushmog::cell
