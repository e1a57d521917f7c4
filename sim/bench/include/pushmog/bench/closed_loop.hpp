// Alg. 1 in physics: observe the table, plan, execute up to and including the plan's first trip
// (its pushes, then its grasp), observe again, until the table is clear or the trips run out.
//
// Re-planning after every trip is what the paper's robot does: the gripper leaves the camera's
// view on each trip, a new image is taken, and clustering and pushing are planned again on what
// is left (Sec. IV-C). Within a trip the grasp is executed as planned on the pushes' predicted
// poses, as the paper does, unless EpisodeOptions::reobserve (the default) has the table seen again first.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "pushmog/planner/lift_features.hpp"
#include "pushmog/planner/params.hpp"
#include "pushmog/planner/plan.hpp"
#include "pushmog/planner/scene.hpp"
#include "pushmog/sim/observer.hpp"
#include "pushmog/sim/physics_params.hpp"
#include "pushmog/sim/sim_world.hpp"
#include "pushmog/sim/step_report.hpp"

namespace pushmog::bench {

struct EpisodeOptions {
  planner::PlanOptions plan;  // the policy is plan.policy
  sim::PhysicsParams physics;
  sim::ObservationNoise noise;
  std::uint64_t noise_seed = 0;
  int max_trips = 0;          // 0: three per object
  // Observe the table again after a trip's pushes and plan its grasp on what is seen, as the cell
  // controller does; false executes the grasp on the pushes' predicted poses, as the paper did.
  bool reobserve = true;
  // With reobserve: when the grasp planned on what is seen would take fewer objects than the
  // trip's plan meant to, plan the table afresh once (its first step may push the group
  // together again) instead of grasping what can be taken.
  bool replan = true;
  // With reobserve: the table seen again is fused with what the trip's plan expected
  // (planner::fuse_positions), the camera's error taken as `noise.position`: a pushed object's
  // prior is its predicted position, known to `prediction_sigma` along its last push and to the
  // camera's error across it (where the push was planned from); any other's is where it was seen
  // before. false plans the grasp on the image alone.
  bool fuse = true;
  double prediction_sigma = 0.001;  // m; the bench's clean pushes land within 0.6 mm of it (median)
  double gate_sigmas = 3.0;
  sim::DisturbanceThresholds thresholds;
};

struct StepRecord {
  int trip = 0;         // 1-based: the trip this step was executed in
  int plan_step = 0;    // index into that trip's plan
  std::variant<planner::PushStep, planner::GraspStep> step;      // as planned, in observed indices
  std::variant<sim::PushReport, sim::GraspReport> outcome;       // as executed, in world indices
  // Grasps: how far each target's predicted centroid lies from the jaw line (m), in the order of
  // GraspReport::targets. A pad only 22 mm wide that meets an object far from its centroid
  // turns it; the evidence for why a planned grasp failed.
  std::vector<double> target_offsets;
  // Grasps: planned again on a new observation after the trip's pushes (step and offsets are then
  // in that observation's indices), not taken from the trip's plan.
  bool regrasped = false;
  // Grasps: the lift predictor's features on the table the grasp was planned against (the
  // observation moved by the trip's pushes as predicted, or the new one when regrasped).
  std::optional<planner::GraspFeatures> lift_features;
};

enum class EpisodeEnd {
  cleared,     // nothing left on the table
  trip_limit,  // max_trips reached with objects left
  error,       // the simulation or the observation failed; see EpisodeResult::error
};

// A trip whose grasp, planned on the table seen again, would have taken fewer objects than its
// plan's: the evidence of why, per target of the plan's grasp.
struct ReplanRecord {
  struct Target {
    std::string id;
    double seen_offset = 0.0;   // m, the image's centroid from the plan's prediction
    double fused_offset = 0.0;  // m, the fused centroid's (equal to seen_offset: drifted, or no fusion)
  };
  int trip = 0;  // 1-based, the trip that was planned afresh
  int planned_expected = 0;
  int seen_expected = 0;
  std::vector<Target> targets;  // the plan's, in its order; one not seen again is left out
};

struct EpisodeResult {
  std::vector<std::string> object_ids;  // by world index
  int objects = 0;
  int transported = 0;
  int trips = 0;
  int pushes = 0;
  int failed_trips = 0;     // grasps that transported nothing
  int disturbed = 0;        // objects moved by steps not meant for them, summed over steps
  int plans = 0;
  // Trips whose grasp, planned again after their pushes, would have taken fewer objects than
  // planned: the table was planned afresh instead (at most once a trip).
  int replans = 0;
  std::vector<ReplanRecord> replan_records;
  // Re-observations: objects moved toward their prior, and objects found beyond the gate (drift).
  int fused_positions = 0;
  int drifted_positions = 0;
  int fusions_kept_as_seen = 0;  // re-observations whose fused footprints could not be separated
  // Observed footprints that overlapped and were moved apart for the planner (see Observer).
  int observation_overlaps = 0;
  double largest_observation_overlap = 0.0;  // m
  EpisodeEnd end = EpisodeEnd::cleared;
  std::string error;
  std::vector<StepRecord> steps;
  double planning_seconds = 0.0;  // wall clock, in make_plan
  double simulated_seconds = 0.0;
  std::uint64_t simulation_steps = 0;
};

// What an observer of the episode sees after each executed step.
struct StepView {
  const sim::SimWorld& world;           // after the step
  const sim::Observation& observation;  // what the step's plan was made from
  const planner::Plan& plan;            // the trip's plan, in observed indices
  // The footprints the step was planned against (the observation moved by the trip's earlier
  // pushes as the plan predicted them), by observed index.
  const std::vector<planner::ConvexPolygon>& predicted;
  const StepRecord& record;
  const EpisodeResult& so_far;
};
using StepCallback = std::function<void(const StepView&)>;

// `scene` is the true initial table (ids and order become the world's). Throws
// std::invalid_argument for bad options; simulation and observation failures end the episode
// with EpisodeEnd::error instead, so a bench run reports them rather than stopping.
EpisodeResult run_episode(const planner::Scene& scene, const EpisodeOptions& options,
                          const StepCallback& on_step = {});

}  // namespace pushmog::bench
