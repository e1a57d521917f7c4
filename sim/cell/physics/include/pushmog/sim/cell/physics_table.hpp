// The simulated cell's physics: one SimWorld behind a mutex, shared by the arm (which drives the
// world's hand every control cycle), the gripper (which runs the pads) and the camera (which
// observes the table), each from its own thread. After every advance of the world, objects that
// have fallen outside the workspace are taken away (SimWorld::park) and their fate recorded:
// in the bin when they landed within its square, else dropped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "pushmog/planner/gripper.hpp"
#include "pushmog/planner/scene.hpp"
#include "pushmog/sim/cell/table_placement.hpp"
#include "pushmog/sim/cell/world_summary.hpp"
#include "pushmog/sim/observer.hpp"
#include "pushmog/sim/physics_params.hpp"
#include "pushmog/sim/sim_world.hpp"

namespace pushmog::sim::cell {

struct PhysicsTableOptions {
  PhysicsParams params;
  planner::Gripper gripper;
  // An object that falls within this square's half-size (m) of scene.bin, in x and y, is in
  // the bin.
  double bin_half_size = 0.1;
};

class PhysicsTable {
 public:
  // Builds the world of the scene and lets it settle. Throws std::invalid_argument (bad
  // options) or ModelError.
  explicit PhysicsTable(const planner::Scene& scene, PhysicsTableOptions options = {});

  // Puts the hand at rest at `tcp` at once (table frame), the pads as they are.
  void place_hand(const TableTcp& tcp);
  // The hand's references run straight to `target` over dt seconds while the world steps
  // (SimWorld::drive_hand: time stays exact to a timestep). Throws SimulationError.
  void drive_hand(const TableTcp& target, double dt);
  // drive_hand unless another call holds the world (the pads running a stroke): then nothing,
  // and false, so that a control cycle never waits for the gripper.
  bool try_drive_hand(const TableTcp& target, double dt);
  // The pads move at the world's jaw speed to `opening` (clamped to the stroke), pressing with
  // at most its force limit, the hand held still; returns the opening where they stopped.
  // Throws SimulationError.
  double run_pads(double opening);

  HandState hand() const;
  // Objects on the table only (not in the hand, not taken away), observed with no noise, in a
  // scene with the original workspace and bin (so that the camera's markers stay put).
  Observation observe() const;
  // Grows with every step of the world: a frame of the same count is of the same table.
  std::uint64_t steps() const;
  std::size_t object_count() const;
  ObjectFate fate(std::size_t i) const;
  WorldSummary summary() const;

  const PhysicsTableOptions& options() const { return options_; }
  const planner::Workspace& workspace() const { return workspace_; }
  planner::Vec2 bin() const { return bin_; }

  // Runs `f` on the world under the lock, for what the calls above do not cover (tests reading
  // object poses); f must not keep the reference.
  template <class F>
  decltype(auto) with_world(F&& f) const {
    std::lock_guard lock(mutex_);
    return f(static_cast<const SimWorld&>(world_));
  }

 private:
  struct Taken {
    ObjectFate fate = ObjectFate::on_table;  // on_table: still in the world
    Vec3 position;
  };

  void take_fallen();
  ObjectFate fate_locked(std::size_t i) const;

  PhysicsTableOptions options_;
  planner::Workspace workspace_;
  planner::Vec2 bin_;
  mutable std::mutex mutex_;
  SimWorld world_;
  std::vector<Taken> taken_;
};

}  // namespace pushmog::sim::cell
