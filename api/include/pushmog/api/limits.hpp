// Input limits: what one request may ask of the service, so that its cost stays bounded.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pushmog::api {

struct Limits {
  std::size_t max_depth = 32;            // nesting of arrays and objects (a scene needs 5)
  std::size_t max_objects = 20'000;      // objects per scene
  std::size_t max_vertices = 64;         // vertices per polygon
  std::size_t max_id_length = 256;       // bytes in an object id
  double max_abs_coordinate = 100.0;     // every coordinate and length, metres
  std::size_t max_problems = 1'000;      // problems listed in one ValidationError
  // options.predicted_scenes lists every object after every step: O(objects^2) output.
  std::size_t max_objects_with_predicted_scenes = 500;
  // options.grid_x * grid_y * angles * (1 + robustness_samples), with the single-object fallback's
  // floors (planner::widest_grasp_search_work): the options multiply one grasp search's work.
  // 2^20 lets each of them reach its own maximum with the others at their defaults.
  std::int64_t max_grasp_search_work = 1 << 20;
  std::int64_t max_deadline_ms = 600'000;  // ten minutes: longer is a client bug, not a budget
};

}  // namespace pushmog::api
