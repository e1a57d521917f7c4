// What the controller needs of a planning answer (the wire contract of api/openapi.yaml): the
// objects seen, and each step's geometry. Kept to plain values so that the trip's moves are a
// pure function of it.
#pragma once

#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::cell {

// The answer does not have the contract's shape; what() names the JSON pointer.
class PlanFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SeenObject {
  std::string id;
  planner::Vec2 centroid;
  double height = 0.0;
};

struct PushMove {
  int cluster = 0;
  std::string object;
  planner::Vec2 start;
  planner::Vec2 end;
  double jaw_axis = 0.0;
  double jaw_opening = 0.0;
  planner::Vec2 predicted_position;  // the object's centroid after the push
  double predicted_yaw = 0.0;
};

struct GraspMove {
  int cluster = 0;
  std::vector<std::string> objects;
  planner::Vec2 center;
  double jaw_axis = 0.0;
  double jaw_opening = 0.0;
  int expected_count = 0;
};

using PlanStep = std::variant<PushMove, GraspMove>;

struct PlanView {
  std::vector<SeenObject> objects;
  std::vector<PlanStep> steps;
  int clusters = 0;
  double expected_opt = 0.0;
  double planning_ms = 0.0;

  const SeenObject& object(const std::string& id) const;  // PlanFormatError when not seen
  double tallest() const;                                 // 0 for an empty table
  // The steps of the first cluster in the plan's order: its pushes and its grasp.
  std::vector<PlanStep> first_trip() const;
};

// `objects` is the scene's object array (the perceived scene's or the posted one's), `answer`
// the plan. Throws PlanFormatError.
PlanView read_plan(const nlohmann::json& answer, const nlohmann::json& objects);
// The object array alone (a table seen again). Throws PlanFormatError.
std::vector<SeenObject> read_objects(const nlohmann::json& objects);
// An object's `polygon` (`pointer` names the object, "/objects/3"). Throws PlanFormatError.
planner::ConvexPolygon read_footprint(const nlohmann::json& object, const std::string& pointer);

}  // namespace pushmog::cell
