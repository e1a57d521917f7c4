#include "pushmog/bench/report_json.hpp"

#include <cmath>

#include "pushmog/bench/bench_run.hpp"
#include "pushmog/bench/disagreement.hpp"
#include "pushmog/bench/grasp_log.hpp"

namespace pushmog::bench {

namespace {

using Json = nlohmann::ordered_json;

// Micrometres and microradians: what the planner's wire format keeps.
double rounded(double v) { return std::round(v * 1e6) / 1e6; }
Json point(planner::Vec2 p) { return Json::array({rounded(p.x), rounded(p.y)}); }

Json id_list(const std::vector<std::size_t>& objects, const std::vector<std::string>& ids) {
  Json out = Json::array();
  for (const std::size_t i : objects) out.push_back(ids.at(i));
  return out;
}

Json motions(const std::vector<sim::ObjectMotion>& list, const std::vector<std::string>& ids) {
  Json out = Json::array();
  for (const sim::ObjectMotion& m : list) {
    out.push_back({{"id", ids.at(m.object)}, {"displacement", rounded(m.displacement)}, {"rotation", rounded(m.rotation)}});
  }
  return out;
}

Json physics_json(const sim::PhysicsParams& p) {
  Json j = {{"object_density", p.object_density}};
  j["object_mass"] = p.object_mass ? Json(*p.object_mass) : Json(nullptr);
  j.update(Json{{"corner_radius", p.corner_radius},
                {"object_layers", p.object_layers},
                {"pad_tiles_across", p.pad_tiles_across},
                {"pad_tiles_high", p.pad_tiles_high},
                {"table_friction", p.table_friction},
                {"object_friction", p.object_friction},
                {"pad_friction", p.pad_friction},
                {"torsional_friction", p.torsional_friction},
                {"jaw_force_limit", p.jaw_force_limit},
                {"jaw_speed", p.jaw_speed},
                {"pad_mass", p.pad_mass},
                {"pad_height", p.pad_height},
                {"pad_stiffness", p.pad_stiffness},
                {"hand_mass", p.hand_mass},
                {"hand_stiffness", p.hand_stiffness},
                {"yaw_stiffness", p.yaw_stiffness},
                {"hand_force_limit", p.hand_force_limit},
                {"hand_speed", p.hand_speed},
                {"push_speed", p.push_speed},
                {"hand_acceleration", p.hand_acceleration},
                {"yaw_speed", p.yaw_speed},
                {"yaw_acceleration", p.yaw_acceleration},
                {"table_clearance", p.table_clearance},
                {"transit_clearance", p.transit_clearance},
                {"lift_height", p.lift_height},
                {"lifted_height", p.lifted_height},
                {"timestep", p.timestep},
                {"contact_time_constant", p.contact_time_constant},
                {"contact_impedance", p.contact_impedance},
                {"settle_time", p.settle_time}});
  return j;
}

Json position(const sim::Vec3& p) { return Json::array({rounded(p.x), rounded(p.y), rounded(p.z)}); }

Json step_time_json(const StepTime& t) {
  return {{"seconds", rounded(t.total())}, {"arm", rounded(t.arm)}, {"jaw", rounded(t.jaw)},
          {"commands", rounded(t.commands)}};
}

Json hand_json(const sim::HandPath& path) {
  return {{"from", position(path.before.position)},
          {"to", position(path.after.position)},
          {"transit_height", rounded(path.transit_height)},
          {"work_height", rounded(path.work_height)}};
}

Json step_json(const StepRecord& r, const std::vector<std::string>& ids, const CycleTimeModel& cycle,
               const sim::PhysicsParams& physics) {
  Json j = {{"trip", r.trip}, {"plan_step", r.plan_step}};
  if (const auto* push = std::get_if<sim::PushReport>(&r.outcome)) {
    const auto& planned = std::get<planner::PushStep>(r.step);
    j["kind"] = "push";
    j["object"] = ids.at(push->object);
    j["planned"] = {{"start", point(planned.start)},
                    {"end", point(planned.end)},
                    {"jaw_axis", rounded(planned.jaw_axis)},
                    {"jaw_opening", rounded(planned.jaw_opening)},
                    {"displacement", point(push->predicted_displacement)},
                    {"rotation", rounded(push->predicted_rotation)}};
    j["physics"] = {{"displacement", point(push->displacement)},
                    {"rotation", rounded(push->rotation)},
                    {"tilt", rounded(push->tilt_after)},
                    {"disturbed", motions(push->disturbed, ids)}};
    j["hand"] = hand_json(push->path);
  } else {
    const auto& grasp = std::get<sim::GraspReport>(r.outcome);
    const auto& planned = std::get<planner::GraspStep>(r.step);
    j["kind"] = "grasp";
    j["planned"] = {{"objects", id_list(grasp.targets, ids)},
                    {"expected_count", grasp.expected_count},
                    {"feasible", grasp.feasible},
                    {"robustness", rounded(planned.robustness)},
                    {"center", point(planned.center)},
                    {"jaw_axis", rounded(planned.jaw_axis)},
                    {"jaw_opening", rounded(planned.jaw_opening)},
                    {"closed_width", rounded(planned.closed_width)},
                    {"regrasped", r.regrasped},
                    {"target_offsets", [&] {
                       Json offsets = Json::array();
                       for (const double d : r.target_offsets) offsets.push_back(rounded(d));
                       return offsets;
                     }()}};
    if (r.lift_features) j["planned"]["lift_features"] = features_json(*r.lift_features);
    j["physics"] = {{"lifted", id_list(grasp.lifted, ids)}, {"disturbed", motions(grasp.disturbed, ids)}};
    j["hand"] = hand_json(grasp.path);
  }
  j["time"] = step_time_json(step_time(r, cycle, physics));
  j["disagreements"] = disagreements(r, ids);
  return j;
}

std::string end_name(EpisodeEnd end) {
  switch (end) {
    case EpisodeEnd::cleared: return "cleared";
    case EpisodeEnd::trip_limit: return "trip_limit";
    case EpisodeEnd::error: return "error";
  }
  return "error";
}

// What --randomise-physics draws, per scene (the defaults when it is off).
Json drawn_physics_json(const sim::PhysicsParams& p) {
  return {{"table_friction", rounded(p.table_friction)},
          {"object_friction", rounded(p.object_friction)},
          {"pad_friction", rounded(p.pad_friction)},
          {"object_density", rounded(p.object_density)},
          {"jaw_speed", rounded(p.jaw_speed)}};
}

Json scene_json(const SceneResult& s, std::uint64_t run_seed, const CycleTimeModel& cycle) {
  const EpisodeResult& e = s.episode;
  Json steps = Json::array();
  int disagreeing = 0;
  for (const StepRecord& r : e.steps) {
    steps.push_back(step_json(r, e.object_ids, cycle, s.physics));
    if (!steps.back()["disagreements"].empty()) ++disagreeing;
  }
  Json j = {{"scene", s.scene},
            {"seed", scene_seed(run_seed, s.scene)},
            {"objects", e.objects},
            {"transported", e.transported},
            {"trips", e.trips},
            {"pushes", e.pushes},
            {"failed_trips", e.failed_trips},
            {"disturbed", e.disturbed},
            {"steps_disagreeing", disagreeing},
            {"opt", rounded(s.opt)},
            {"opt_bound", rounded(s.opt_bound)},
            {"cleared", rounded(s.cleared)},
            {"seconds", rounded(s.seconds)},
            {"time", {{"trips", step_time_json(s.time.trips)},
                      {"pushes", step_time_json(s.time.pushes)},
                      {"return", step_time_json(s.time.ret)}}},
            {"picks_per_hour", rounded(s.picks_per_hour)},
            {"physics", drawn_physics_json(s.physics)},
            {"end", end_name(e.end)}};
  if (e.end == EpisodeEnd::error) j["error"] = e.error;
  j["plans"] = e.plans;
  j["replans"] = e.replans;
  Json replans = Json::array();
  for (const ReplanRecord& r : e.replan_records) {
    Json targets = Json::array();
    for (const ReplanRecord::Target& t : r.targets) {
      targets.push_back({{"object", t.id}, {"seen_offset", rounded(t.seen_offset)}, {"fused_offset", rounded(t.fused_offset)}});
    }
    replans.push_back({{"trip", r.trip},
                       {"planned_expected", r.planned_expected},
                       {"seen_expected", r.seen_expected},
                       {"targets", std::move(targets)}});
  }
  j["replan_records"] = std::move(replans);
  j["fused_positions"] = e.fused_positions;
  j["drifted_positions"] = e.drifted_positions;
  j["fusions_kept_as_seen"] = e.fusions_kept_as_seen;
  j["observation_overlaps"] = e.observation_overlaps;
  j["largest_observation_overlap"] = rounded(e.largest_observation_overlap);
  j["simulated_seconds"] = rounded(e.simulated_seconds);
  j["simulation_steps"] = e.simulation_steps;
  j["wall_clock"] = {{"planning_seconds", e.planning_seconds}};
  j["steps"] = std::move(steps);
  return j;
}

Json mean_std(const MeanStd& m) { return {{"mean", rounded(m.mean)}, {"std", rounded(m.std)}}; }

Json summary_json(const PolicySummary& s) {
  return {{"scenes", s.scenes},
          {"opt", mean_std(s.opt)},
          {"trips", mean_std(s.trips)},
          {"pushes", mean_std(s.pushes)},
          {"failed_trips", mean_std(s.failed_trips)},
          {"disturbed", mean_std(s.disturbed)},
          {"cleared", mean_std(s.cleared)},
          {"opt_bound", mean_std(s.opt_bound)},
          {"seconds", mean_std(s.seconds)},
          {"seconds_per_trip", rounded(s.seconds_per_trip)},
          {"seconds_per_push", rounded(s.seconds_per_push)},
          {"picks_per_hour", mean_std(s.picks_per_hour)},
          {"errors", s.errors},
          {"wall_clock", {{"planning_ms_per_plan", s.planning_ms_per_plan}}}};
}

Json noise_json(const NoiseSet& set) {
  return {{"name", set.name}, {"position", set.noise.position}, {"yaw", set.noise.yaw}};
}

Json noise_sets_json(const std::vector<NoiseSet>& sets) {
  Json out = Json::array();
  for (const NoiseSet& set : sets) out.push_back(noise_json(set));
  return out;
}

Json ranges_json(const PhysicsRanges& r) {
  const auto range = [](const Range& x) { return Json::array({x.lo, x.hi}); };
  return {{"table_friction", range(r.table_friction)},
          {"object_friction", range(r.object_friction)},
          {"pad_friction", range(r.pad_friction)},
          {"object_density", range(r.object_density)},
          {"jaw_speed", range(r.jaw_speed)}};
}

}  // namespace

nlohmann::ordered_json run_to_json(const RunSettings& settings, const std::vector<PolicyRun>& runs) {
  const EpisodeOptions& o = settings.episode;
  Json j;
  j["settings"] = {{"seed", settings.seed},
                   {"scenes", settings.scenes},
                   {"objects", settings.objects},
                   {"noise_sets", noise_sets_json(settings.noise_sets)},
                   {"max_trips", o.max_trips},
                   {"closed_loop", {{"reobserve", o.reobserve},
                                    {"replan", o.replan},
                                    {"fuse", o.fuse},
                                    {"prediction_sigma", o.prediction_sigma},
                                    {"gate_sigmas", o.gate_sigmas}}},
                   {"disturbance", {{"displacement", o.thresholds.displacement}, {"rotation", o.thresholds.rotation}}},
                   {"cycle_time", {{"transit_speed", settings.cycle.transit_speed},
                                   {"approach_speed", settings.cycle.approach_speed},
                                   {"acceleration", settings.cycle.acceleration},
                                   {"yaw_speed", settings.cycle.yaw_speed},
                                   {"command_seconds", settings.cycle.command_seconds}}},
                   {"randomise_physics", settings.randomise_physics ? ranges_json(*settings.randomise_physics)
                                                                     : Json(nullptr)},
                   {"gripper", {{"max_opening", o.plan.gripper.max_opening},
                                {"pad_width", o.plan.gripper.pad_width},
                                {"pad_thickness", o.plan.gripper.pad_thickness},
                                {"push_opening_fraction", o.plan.gripper.push_opening_fraction}}},
                   {"planner", {{"linkage", std::string(planner::to_string(o.plan.clustering.linkage))},
                                {"cut_height", o.plan.clustering.cut_height},
                                {"grasp_angles", o.plan.grasp.angles},
                                {"robustness_samples", o.plan.grasp.robustness_samples}}},
                   {"physics", physics_json(o.physics)}};
  Json policies = Json::array();
  for (const PolicyRun& run : runs) {
    Json scenes = Json::array();
    for (const SceneResult& s : run.scenes) scenes.push_back(scene_json(s, settings.seed, settings.cycle));
    policies.push_back({{"policy", std::string(planner::to_string(run.policy))},
                        {"noise", noise_json(run.noise)},
                        {"summary", summary_json(run.summary)},
                        {"scenes", std::move(scenes)}});
  }
  j["policies"] = std::move(policies);
  return j;
}

}  // namespace pushmog::bench
