// The camera of Alg. 1: what is on the table now, as the next planner::Scene.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "pushmog/planner/scene.hpp"
#include "pushmog/sim/random.hpp"
#include "pushmog/sim/sim_world.hpp"

namespace pushmog::sim {

// Gaussian pose error of the perception, per object and observation (standard deviations).
struct ObservationNoise {
  double position = 0.0;  // m, on each of x and y
  double yaw = 0.0;       // rad, about the footprint's centroid
};

struct Observation {
  planner::Scene scene;                  // objects still on the table, same ids, world order
  std::vector<std::size_t> world_index;  // scene.objects[k] is world object world_index[k]
  // Footprints that overlapped (objects pressed together, leaning, or noise) were moved apart
  // to give the planner a valid scene; this is the deepest such overlap (m).
  double largest_overlap = 0.0;
  int overlaps_resolved = 0;
};

// The observed footprints could not be made a valid scene; carries the planner's message.
class ObservationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Observer {
 public:
  Observer(ObservationNoise noise, std::uint64_t seed);
  // Each object's footprint is the convex hull of its prism's corners projected on the table,
  // so a tilted or toppled object still gives a convex polygon; its height is its top above the
  // table. Overlapping footprints are separated along their shallowest axis, and the workspace
  // grows to hold objects that physics left outside it. Throws ObservationError.
  Observation observe(const SimWorld& world);

 private:
  ObservationNoise noise_;
  Random random_;
};

}  // namespace pushmog::sim
