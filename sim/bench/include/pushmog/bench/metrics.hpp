// The bench's figures: OpT and its bound, the cycle-time model, and summaries over scenes.
#pragma once

#include <vector>

#include "pushmog/bench/closed_loop.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::bench {

// Wall-clock time of a scene on the robot, from counts of actions. Defaults from the ISRR MOG
// experiments (UR5 + Robotiq 2F-85, 19 scenes): 12.2 s of execution per grasp attempt, bin
// trip included. A fork push is the same arm moving a shorter path without the bin trip or the
// jaw's close-and-release: about half an attempt, an estimate (the paper gives no time). Planning
// is left out: this planner takes milliseconds, where ISRR's took 2.2 s per attempt.
struct CycleTimeModel {
  double trip_seconds = 12.2;
  double push_seconds = 6.0;
  double seconds(int trips, int pushes) const { return trips * trip_seconds + pushes * push_seconds; }
};

// Objects per trip can be no better than the objects over the fewest grasps that hold them all
// by width: first-fit decreasing of the minimum grasp diameters d* into the opening gives that
// number of grasps (within 11/9 of the optimum, so objects / FFD bins is a close, slightly
// conservative estimate of the bound).
double opt_upper_bound(const planner::Scene& scene, double opening);

struct SceneResult {
  int scene = 0;  // index in the run
  EpisodeResult episode;
  double opt = 0.0;             // transported / trips
  double opt_bound = 0.0;
  double cleared = 0.0;         // fraction of the objects transported
  double seconds = 0.0;         // cycle-time model
  double picks_per_hour = 0.0;
};

SceneResult score_scene(int index, const planner::Scene& scene, EpisodeResult episode, double opening,
                        const CycleTimeModel& model);

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (n - 1); 0 for one scene
};

struct PolicySummary {
  int scenes = 0;
  MeanStd opt, trips, pushes, failed_trips, disturbed, cleared, opt_bound, seconds, picks_per_hour;
  double planning_ms_per_plan = 0.0;  // wall clock, this machine
  int errors = 0;                     // episodes that ended in a simulation or observation error
};

PolicySummary summarize(const std::vector<SceneResult>& results);

}  // namespace pushmog::bench
