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

// Objects are written by their ids in the scene the plan was made for.
class PlanWriter {
 public:
  explicit PlanWriter(const planner::Scene& scene) : scene_(scene) {}

  Json write(const planner::Plan& plan, const PlanOutput& output) const {
    Json steps = Json::array();
    const planner::PredictedScenes predicted =
        output.predicted_scenes ? planner::predict_scenes(scene_, plan) : planner::PredictedScenes{};
    for (std::size_t k = 0; k < plan.steps.size(); ++k) {
      Json step = std::visit([this](const auto& s) { return step_json(s); }, plan.steps[k]);
      if (output.predicted_scenes) step["scene_after"] = scene_after(predicted, k);
      steps.push_back(std::move(step));
    }
    const planner::PlanMetrics& m = plan.metrics;
    return {
        {"policy", std::string(planner::to_string(plan.policy))},
        {"clusters", clusters_json(plan.clusters)},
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

  Json write_clusters(planner::Policy policy, const std::vector<planner::Cluster>& clusters,
                      double planning_ms) const {
    return {
        {"policy", std::string(planner::to_string(policy))},
        {"clusters", clusters_json(clusters)},
        {"metrics", {{"clusters", clusters.size()}, {"planning_ms", wire_number(planning_ms)}}},
    };
  }

  Json write_pushes(planner::Policy policy, const planner::Plan& plan, double planning_ms) const {
    Json pushes = Json::array();
    for (const planner::Step& step : plan.steps) {
      if (const auto* push = std::get_if<planner::PushStep>(&step)) pushes.push_back(step_json(*push));
    }
    const std::size_t push_count = pushes.size();
    return {
        {"policy", std::string(planner::to_string(policy))},
        {"clusters", clusters_json(plan.clusters)},
        {"pushes", std::move(pushes)},
        {"metrics",
         {{"clusters", plan.clusters.size()},
          {"pushes", push_count},
          {"planning_ms", wire_number(planning_ms)}}},
    };
  }

 private:
  const std::string& id(int object) const {
    return scene_.objects.at(static_cast<std::size_t>(object)).id;
  }

  Json clusters_json(const std::vector<planner::Cluster>& clusters) const {
    Json json = Json::array();
    for (const planner::Cluster& cluster : clusters) {
      json.push_back({{"id", cluster.id},
                      {"objects", ids(cluster.objects)},
                      {"grasp_diameter", wire_number(cluster.grasp_diameter)}});
    }
    return json;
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
};

}  // namespace

Json plan_to_json(const planner::Scene& scene, const planner::Plan& plan, const PlanOutput& output) {
  return PlanWriter(scene).write(plan, output);
}

Json clusters_to_json(const planner::Scene& scene, planner::Policy policy,
                      const std::vector<planner::Cluster>& clusters, double planning_ms) {
  return PlanWriter(scene).write_clusters(policy, clusters, planning_ms);
}

Json pushes_to_json(const planner::Scene& scene, planner::Policy policy, const planner::Plan& plan,
                    double planning_ms) {
  return PlanWriter(scene).write_pushes(policy, plan, planning_ms);
}

}  // namespace pushmog::api
