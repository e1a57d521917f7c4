// What became of the physics world's objects, for the simulated cell's GET /state and tests.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushmog/sim/sim_world.hpp"

namespace pushmog::sim::cell {

enum class ObjectFate {
  on_table,  // resting inside the workspace (or pushed about in it)
  in_hand,   // its centroid more than PhysicsParams::lifted_height above the table
  in_bin,    // fell outside the workspace within the bin's square: taken away
  dropped,   // fell outside the workspace elsewhere (off the table): taken away
};
inline constexpr std::size_t kObjectFates = 4;

// "on_table", "in_hand", "in_bin", "dropped".
std::string_view fate_name(ObjectFate fate);

struct ObjectReport {
  std::string id;
  ObjectFate fate = ObjectFate::on_table;
  Vec3 position;  // the centroid, table frame; where it was taken away for in_bin and dropped
};

struct WorldSummary {
  double time = 0.0;  // simulated seconds
  std::uint64_t steps = 0;
  std::vector<ObjectReport> objects;  // scene order

  // Objects per fate, indexed by ObjectFate.
  std::array<int, kObjectFates> counts() const;
};

// {"time": s, "steps": n, "counts": {"on_table": n, ...},
//  "objects": {id: {"fate": name, "position": [x, y, z]}, ...}}
nlohmann::json summary_json(const WorldSummary& summary);

}  // namespace pushmog::sim::cell
