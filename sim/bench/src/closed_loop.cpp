#include "pushmog/bench/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "pushmog/planner/clustering.hpp"
#include "pushmog/planner/policy.hpp"
#include "pushmog/planner/position_fusion.hpp"
#include "pushmog/planner/world.hpp"
#include "pushmog/sim/actions.hpp"

namespace pushmog::bench {

namespace {

constexpr int kTripsPerObject = 3;

// Perpendicular distance of each target's predicted centroid from the grasp's jaw line.
std::vector<double> offsets_from_jaw_line(const planner::GraspStep& grasp, const sim::Observation& seen,
                                          const std::vector<planner::ConvexPolygon>& predicted) {
  std::vector<std::pair<std::size_t, double>> by_world;
  const planner::Vec2 across = planner::perp(planner::unit_vector(grasp.jaw_axis));
  for (const int k : grasp.objects) {
    const auto i = static_cast<std::size_t>(k);
    by_world.emplace_back(seen.world_index.at(i), std::abs(planner::dot(predicted.at(i).centroid() - grasp.center, across)));
  }
  std::sort(by_world.begin(), by_world.end());
  std::vector<double> out;
  for (const auto& [world, offset] : by_world) out.push_back(offset);
  return out;
}

planner::GraspFeatures features_as_planned(const planner::GraspStep& grasp, const sim::Observation& seen,
                                           const std::vector<planner::ConvexPolygon>& predicted,
                                           const planner::Gripper& gripper) {
  planner::Scene scene = seen.scene;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) scene.objects[k].polygon = predicted.at(k);
  return planner::grasp_features(planner::World(scene), grasp, planner::minimum_grasp_diameters(scene), gripper);
}

std::vector<planner::ConvexPolygon> footprints(const sim::Observation& seen) {
  std::vector<planner::ConvexPolygon> out;
  for (const planner::Object& o : seen.scene.objects) out.push_back(o.polygon);
  return out;
}

// Where world object `world` is in `seen` (nullopt: not on the table when it was observed).
std::optional<std::size_t> observed_index(const sim::Observation& seen, std::size_t world) {
  const auto at = std::find(seen.world_index.begin(), seen.world_index.end(), world);
  if (at == seen.world_index.end()) return std::nullopt;
  return static_cast<std::size_t>(at - seen.world_index.begin());
}

// The table seen again after a trip's pushes, fused with where the trip's plan put each object:
// `predicted` (seen's indices) for the pushed ones, along `pushed_along` (their last push; zero for
// an object not pushed), `seen` for the rest.
sim::Observation fused(const sim::Observation& seen, const std::vector<planner::ConvexPolygon>& predicted,
                       const std::vector<planner::Vec2>& pushed_along, sim::Observation again,
                       const EpisodeOptions& options, EpisodeResult& result) {
  const double camera = options.noise.position;
  std::vector<std::optional<planner::PositionPrior>> priors(again.scene.objects.size());
  for (std::size_t j = 0; j < priors.size(); ++j) {
    const auto i = observed_index(seen, again.world_index[j]);
    if (!i) continue;
    priors[j] = pushed_along[*i] == planner::Vec2{}
                    ? planner::PositionPrior::isotropic(predicted[*i].centroid(), camera)
                    : planner::PositionPrior::after_push(predicted[*i].centroid(), pushed_along[*i],
                                                         options.prediction_sigma, camera);
  }
  planner::FusedTable table = planner::fuse_positions(again.scene, priors, {camera, options.gate_sigmas});
  result.fused_positions += table.fused;
  result.drifted_positions += table.gated;
  result.fusions_kept_as_seen += table.kept_as_seen ? 1 : 0;
  again.scene = std::move(table.scene);
  return again;
}

ReplanRecord replan_record(int trip, const planner::GraspStep& planned, int seen_expected, const sim::Observation& seen,
                           const std::vector<planner::ConvexPolygon>& predicted, const sim::Observation& image,
                           const sim::Observation& fused_table, const std::vector<std::string>& ids) {
  ReplanRecord r{trip, planned.expected_count, seen_expected, {}};
  for (const int k : planned.objects) {
    const std::size_t w = seen.world_index.at(static_cast<std::size_t>(k));
    const auto j = observed_index(image, w);
    if (!j) continue;
    const planner::Vec2 expected = predicted.at(static_cast<std::size_t>(k)).centroid();
    r.targets.push_back({ids.at(w), planner::norm(image.scene.objects[*j].polygon.centroid() - expected),
                         planner::norm(fused_table.scene.objects[*j].polygon.centroid() - expected)});
  }
  return r;
}

// The grasp of `grasp`'s targets planned again on a new observation, as the cell does once its
// pushes are done: the targets' observed indices in `again`, and the grasps for them alone
// (the first is executed). nullopt when none of the targets is on the table any more.
std::optional<planner::Plan> regrasp(const planner::GraspStep& grasp, const sim::Observation& seen,
                                     const sim::Observation& again, const planner::PlanOptions& options) {
  std::vector<int> group;
  for (const int k : grasp.objects) {
    const auto j = observed_index(again, seen.world_index.at(static_cast<std::size_t>(k)));
    if (j) group.push_back(static_cast<int>(*j));
  }
  if (group.empty()) return std::nullopt;
  planner::Plan plan = planner::plan_grasps(again.scene, {group}, options);
  for (planner::Cluster& c : plan.clusters) c.id = grasp.cluster;
  for (planner::Step& step : plan.steps) std::visit([&](auto& s) { s.cluster = grasp.cluster; }, step);
  return plan;
}

enum class TripEnd { grasped, replan };

// Executes the plan's steps up to and including its first grasp; with `options.reobserve`, a
// grasp after pushes is planned again on the table as it is then observed. When that grasp
// would not take all that the plan's did and `may_replan`, nothing is grasped: the table is to
// be planned afresh (the pushes left the group where another push can mend it).
TripEnd execute_first_trip(sim::SimWorld& world, sim::Observer& observer, const sim::Observation& seen,
                           const planner::Plan& plan, const EpisodeOptions& options, bool may_replan,
                           EpisodeResult& result, const StepCallback& on_step) {
  const int trip = result.trips + 1;
  std::vector<planner::ConvexPolygon> predicted = footprints(seen);
  std::vector<planner::Vec2> pushed_along(predicted.size());
  bool pushed = false;
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    StepRecord record{trip, static_cast<int>(k), {}, {}, {}, false, {}};
    const std::vector<planner::ConvexPolygon> planned_against = predicted;
    bool trip_done = false;
    if (const auto* grasp = std::get_if<planner::GraspStep>(&plan.steps[k]); grasp && pushed && options.reobserve) {
      const sim::Observation image = observer.observe(world);
      result.observation_overlaps += image.overlaps_resolved;
      result.largest_observation_overlap = std::max(result.largest_observation_overlap, image.largest_overlap);
      const sim::Observation again = options.fuse ? fused(seen, predicted, pushed_along, image, options, result) : image;
      if (const auto replanned = regrasp(*grasp, seen, again, options.plan)) {
        const auto& first = std::get<planner::GraspStep>(replanned->steps.front());
        if (options.replan && may_replan && first.expected_count < grasp->expected_count) {
          ++result.replans;
          result.replan_records.push_back(replan_record(trip, *grasp, first.expected_count, seen, predicted, image,
                                                        again, result.object_ids));
          return TripEnd::replan;
        }
        sim::GraspReport report = sim::execute_grasp(world, again, first, options.thresholds);
        ++result.trips;
        result.transported += static_cast<int>(report.lifted.size());
        if (report.lifted.empty()) ++result.failed_trips;
        result.disturbed += static_cast<int>(report.disturbed.size());
        const std::vector<planner::ConvexPolygon> observed = footprints(again);
        record.step = first;
        record.outcome = std::move(report);
        record.target_offsets = offsets_from_jaw_line(first, again, observed);
        record.regrasped = true;
        record.lift_features = features_as_planned(first, again, observed, options.plan.gripper);
        result.steps.push_back(std::move(record));
        if (on_step) on_step({world, again, *replanned, observed, result.steps.back(), result});
        return TripEnd::grasped;
      }
    }
    if (const auto* push = std::get_if<planner::PushStep>(&plan.steps[k])) {
      pushed = true;
      sim::PushReport report = sim::execute_push(world, seen, *push, options.thresholds);
      ++result.pushes;
      result.disturbed += static_cast<int>(report.disturbed.size());
      record.step = *push;
      record.outcome = std::move(report);
      pushed_along.at(static_cast<std::size_t>(push->object)) = push->end - push->start;
      const planner::ConvexPolygon& before = predicted.at(static_cast<std::size_t>(push->object));
      predicted.at(static_cast<std::size_t>(push->object)) =
          before.rotated(push->object_pose_after.yaw, before.centroid())
              .translated(push->object_pose_after.position - before.centroid());
    } else {
      const auto& grasp = std::get<planner::GraspStep>(plan.steps[k]);
      sim::GraspReport report = sim::execute_grasp(world, seen, grasp, options.thresholds);
      ++result.trips;
      result.transported += static_cast<int>(report.lifted.size());
      if (report.lifted.empty()) ++result.failed_trips;
      result.disturbed += static_cast<int>(report.disturbed.size());
      record.step = grasp;
      record.outcome = std::move(report);
      record.target_offsets = offsets_from_jaw_line(grasp, seen, predicted);
      record.lift_features = features_as_planned(grasp, seen, predicted, options.plan.gripper);
      trip_done = true;
    }
    result.steps.push_back(std::move(record));
    if (on_step) on_step({world, seen, plan, planned_against, result.steps.back(), result});
    if (trip_done) return TripEnd::grasped;
  }
  return TripEnd::grasped;
}

}  // namespace

EpisodeResult run_episode(const planner::Scene& scene, const EpisodeOptions& options, const StepCallback& on_step) {
  options.plan.validate();
  if (options.max_trips < 0) throw std::invalid_argument("max_trips: must be >= 0 (0: three per object)");
  if (!std::isfinite(options.prediction_sigma) || options.prediction_sigma < 0.0) {
    throw std::invalid_argument("prediction_sigma: must be a non-negative number (m)");
  }
  if (!std::isfinite(options.gate_sigmas) || options.gate_sigmas <= 0.0) {
    throw std::invalid_argument("gate_sigmas: must be a positive number");
  }
  EpisodeResult result;
  result.objects = static_cast<int>(scene.objects.size());
  for (const planner::Object& o : scene.objects) result.object_ids.push_back(o.id);
  const int max_trips = options.max_trips > 0 ? options.max_trips : kTripsPerObject * result.objects;

  sim::SimWorld world(scene, options.plan.gripper, options.physics);
  sim::Observer observer(options.noise, options.noise_seed);
  bool may_replan = true;
  try {
    for (;;) {
      const sim::Observation seen = observer.observe(world);
      result.observation_overlaps += seen.overlaps_resolved;
      result.largest_observation_overlap = std::max(result.largest_observation_overlap, seen.largest_overlap);
      if (seen.scene.objects.empty()) {
        result.end = EpisodeEnd::cleared;
        break;
      }
      if (result.trips >= max_trips) {
        result.end = EpisodeEnd::trip_limit;
        break;
      }
      const auto started = std::chrono::steady_clock::now();
      const planner::Plan plan = planner::make_plan(seen.scene, options.plan);
      result.planning_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      ++result.plans;
      const int trips_before = result.trips;
      if (execute_first_trip(world, observer, seen, plan, options, may_replan, result, on_step) == TripEnd::replan) {
        may_replan = false;  // one fresh plan per trip: the next grasp after pushes is made as seen
        continue;
      }
      may_replan = true;
      if (result.trips == trips_before) {
        // make_plan gives every object on the table a grasp; a plan without one is a planner bug.
        throw std::logic_error("plan for " + std::to_string(seen.scene.objects.size()) + " objects has no grasp");
      }
    }
  } catch (const sim::SimulationError& e) {
    result.end = EpisodeEnd::error;
    result.error = e.what();
  } catch (const sim::ObservationError& e) {
    result.end = EpisodeEnd::error;
    result.error = e.what();
  }
  result.simulated_seconds = world.time();
  result.simulation_steps = world.steps();
  return result;
}

}  // namespace pushmog::bench
