#include "pushmog/cell/plan_view.hpp"

#include <algorithm>
#include <cmath>

namespace pushmog::cell {

namespace {

using nlohmann::json;

const json& at(const json& node, const std::string& key, const std::string& pointer) {
  if (!node.is_object() || !node.contains(key)) throw PlanFormatError(pointer + "/" + key + ": missing");
  return node.at(key);
}

double number(const json& node, const std::string& key, const std::string& pointer) {
  const json& v = at(node, key, pointer);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw PlanFormatError(pointer + "/" + key + ": not a finite number");
  }
  return v.get<double>();
}

planner::Vec2 point(const json& v, const std::string& pointer) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
    throw PlanFormatError(pointer + ": not a point [x, y]");
  }
  return {v[0].get<double>(), v[1].get<double>()};
}

std::string text(const json& node, const std::string& key, const std::string& pointer) {
  const json& v = at(node, key, pointer);
  if (!v.is_string()) throw PlanFormatError(pointer + "/" + key + ": not a string");
  return v.get<std::string>();
}

SeenObject read_object(const json& o, const std::string& pointer) {
  return {text(o, "id", pointer), read_footprint(o, pointer).centroid(), number(o, "height", pointer)};
}

PlanStep read_step(const json& s, const std::string& pointer) {
  const std::string kind = text(s, "kind", pointer);
  if (kind == "push") {
    PushMove p;
    p.cluster = static_cast<int>(number(s, "cluster", pointer));
    p.object = text(s, "object", pointer);
    p.start = point(at(s, "start", pointer), pointer + "/start");
    p.end = point(at(s, "end", pointer), pointer + "/end");
    p.jaw_axis = number(s, "jaw_axis", pointer);
    p.jaw_opening = number(s, "jaw_opening", pointer);
    const json& after = at(s, "object_pose_after", pointer);
    p.predicted_position = point(at(after, "position", pointer + "/object_pose_after"), pointer + "/object_pose_after/position");
    p.predicted_yaw = number(after, "yaw", pointer + "/object_pose_after");
    return p;
  }
  if (kind == "grasp") {
    GraspMove g;
    g.cluster = static_cast<int>(number(s, "cluster", pointer));
    const json& objects = at(s, "objects", pointer);
    if (!objects.is_array()) throw PlanFormatError(pointer + "/objects: not an array");
    for (const json& id : objects) {
      if (!id.is_string()) throw PlanFormatError(pointer + "/objects: not an array of ids");
      g.objects.push_back(id.get<std::string>());
    }
    g.center = point(at(s, "center", pointer), pointer + "/center");
    g.jaw_axis = number(s, "jaw_axis", pointer);
    g.jaw_opening = number(s, "jaw_opening", pointer);
    g.expected_count = static_cast<int>(number(s, "expected_count", pointer));
    return g;
  }
  throw PlanFormatError(pointer + "/kind: unknown step kind \"" + kind + "\"");
}

}  // namespace

planner::ConvexPolygon read_footprint(const json& object, const std::string& pointer) {
  const json& polygon = at(object, "polygon", pointer);
  if (!polygon.is_array() || polygon.empty()) throw PlanFormatError(pointer + "/polygon: not a polygon");
  std::vector<planner::Vec2> vertices;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    vertices.push_back(point(polygon[i], pointer + "/polygon/" + std::to_string(i)));
  }
  if (vertices.size() < 3) throw PlanFormatError(pointer + "/polygon: fewer than 3 vertices");
  return planner::ConvexPolygon::from_points(vertices);
}

const SeenObject& PlanView::object(const std::string& id) const {
  const auto it = std::find_if(objects.begin(), objects.end(), [&](const SeenObject& o) { return o.id == id; });
  if (it == objects.end()) throw PlanFormatError("plan names object \"" + id + "\", which the scene does not have");
  return *it;
}

double PlanView::tallest() const {
  double top = 0.0;
  for (const SeenObject& o : objects) top = std::max(top, o.height);
  return top;
}

std::vector<PlanStep> PlanView::first_trip() const {
  std::vector<PlanStep> trip;
  for (const PlanStep& step : steps) {
    trip.push_back(step);
    if (std::holds_alternative<GraspMove>(step)) break;
  }
  return trip;
}

std::vector<SeenObject> read_objects(const json& objects) {
  if (!objects.is_array()) throw PlanFormatError("/objects: not an array");
  std::vector<SeenObject> seen;
  for (std::size_t i = 0; i < objects.size(); ++i) seen.push_back(read_object(objects[i], "/objects/" + std::to_string(i)));
  return seen;
}

PlanView read_plan(const json& answer, const json& objects) {
  PlanView view;
  view.objects = read_objects(objects);
  const json& steps = at(answer, "steps", "");
  if (!steps.is_array()) throw PlanFormatError("/steps: not an array");
  for (std::size_t i = 0; i < steps.size(); ++i) view.steps.push_back(read_step(steps[i], "/steps/" + std::to_string(i)));
  const json& metrics = at(answer, "metrics", "");
  view.clusters = static_cast<int>(number(metrics, "clusters", "/metrics"));
  view.expected_opt = number(metrics, "expected_opt", "/metrics");
  view.planning_ms = number(metrics, "planning_ms", "/metrics");
  for (const PlanStep& step : view.steps) {
    if (const auto* p = std::get_if<PushMove>(&step)) view.object(p->object);
    if (const auto* g = std::get_if<GraspMove>(&step)) {
      for (const std::string& id : g->objects) view.object(id);
    }
  }
  const bool grasps = std::any_of(view.steps.begin(), view.steps.end(),
                                  [](const PlanStep& s) { return std::holds_alternative<GraspMove>(s); });
  if (!view.objects.empty() && !grasps) throw PlanFormatError("/steps: no grasp for a table with objects");
  return view;
}

}  // namespace pushmog::cell
