#include "pushmog/api/plan_json.hpp"

#include <string>
#include <variant>

#include "pushmog/planner/policy.hpp"
#include "wire_number.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::ordered_json;
using detail::wire_number;
using detail::wire_point;

class PlanWriter {
 public:
  PlanWriter(const planner::Scene& scene, const planner::Plan& plan)
      : scene_(scene), plan_(plan) {}

  Json write(const PlanOutput& output) const {
    Json clusters = Json::array();
    for (const planner::Cluster& cluster : plan_.clusters) {
      clusters.push_back({{"id", cluster.id},
                          {"objects", ids(cluster.objects)},
                          {"grasp_diameter", wire_number(cluster.grasp_diameter)}});
    }
    Json steps = Json::array();
    const planner::PredictedScenes predicted =
        output.predicted_scenes ? planner::predict_scenes(scene_, plan_) : planner::PredictedScenes{};
    for (std::size_t k = 0; k < plan_.steps.size(); ++k) {
      Json step = std::visit([this](const auto& s) { return step_json(s); }, plan_.steps[k]);
      if (output.predicted_scenes) step["scene_after"] = scene_after(predicted, k);
      steps.push_back(std::move(step));
    }
    const planner::PlanMetrics& m = plan_.metrics;
    return {
        {"policy", std::string(planner::to_string(plan_.policy))},
        {"clusters", std::move(clusters)},
        {"steps", std::move(steps)},
        {"metrics",
         {{"clusters", m.clusters},
          {"pushes", m.pushes},
          {"trips", m.trips},
          {"expected_opt", wire_number(m.expected_opt)},
          {"planning_ms", wire_number(output.planning_ms)},
          {"infeasible_grasps", m.infeasible_grasps}}},
    };
  }

 private:
  const std::string& id(int object) const {
    return scene_.objects.at(static_cast<std::size_t>(object)).id;
  }

  Json ids(const std::vector<int>& objects) const {
    Json json = Json::array();
    for (const int object : objects) json.push_back(id(object));
    return json;
  }

  Json step_json(const planner::PushStep& push) const {
    return {{"kind", "push"},
            {"cluster", push.cluster},
            {"object", id(push.object)},
            {"start", wire_point(push.start)},
            {"end", wire_point(push.end)},
            {"jaw_axis", wire_number(push.jaw_axis)},
            {"jaw_opening", wire_number(push.jaw_opening)},
            {"object_pose_after", pose_json(push.object_pose_after)},
            {"contact_travel", wire_number(push.contact_travel)},
            {"object_travel", wire_number(push.object_travel)}};
  }

  Json step_json(const planner::GraspStep& grasp) const {
    return {{"kind", "grasp"},
            {"cluster", grasp.cluster},
            {"objects", ids(grasp.objects)},
            {"center", wire_point(grasp.center)},
            {"jaw_axis", wire_number(grasp.jaw_axis)},
            {"jaw_opening", wire_number(grasp.jaw_opening)},
            {"expected_count", grasp.expected_count},
            {"robustness", wire_number(grasp.robustness)},
            {"closed_width", wire_number(grasp.closed_width)},
            {"feasible", grasp.feasible}};
  }

  static Json pose_json(const planner::Pose& pose) {
    return {{"position", wire_point(pose.position)}, {"yaw", wire_number(pose.yaw)}};
  }

  // The objects still on the table after step k, where the plan predicts them.
  Json scene_after(const planner::PredictedScenes& predicted, std::size_t k) const {
    Json objects = Json::array();
    const std::vector<planner::Pose>& poses = predicted.poses.at(k);
    const std::vector<bool>& removed = predicted.removed.at(k);
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
      if (removed.at(i)) continue;
      const planner::Pose& pose = poses.at(i);
      objects.push_back({{"id", scene_.objects[i].id},
                         {"position", wire_point(pose.position)},
                         {"yaw", wire_number(pose.yaw)}});
    }
    return objects;
  }

  const planner::Scene& scene_;
  const planner::Plan& plan_;
};

}  // namespace

Json plan_to_json(const planner::Scene& scene, const planner::Plan& plan, const PlanOutput& output) {
  return PlanWriter(scene, plan).write(output);
}

}  // namespace pushmog::api
