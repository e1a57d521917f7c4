#include "pushmog/sim/cell/physics_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace pushmog::sim::cell {

namespace {

PhysicsTableOptions checked(PhysicsTableOptions options) {
  if (!(std::isfinite(options.bin_half_size) && options.bin_half_size > 0.0)) {
    throw std::invalid_argument("physics: bin_half_size must be > 0 and finite");
  }
  return options;
}

bool inside(const planner::Workspace& w, const Vec3& p) {
  return p.x >= w.min.x && p.x <= w.max.x && p.y >= w.min.y && p.y <= w.max.y;
}

}  // namespace

PhysicsTable::PhysicsTable(const planner::Scene& scene, PhysicsTableOptions options)
    : options_(checked(std::move(options))),
      workspace_(scene.workspace),
      bin_(scene.bin),
      world_(scene, options_.gripper, options_.params),
      taken_(scene.objects.size()) {}

void PhysicsTable::place_hand(const TableTcp& tcp) {
  std::lock_guard lock(mutex_);
  world_.set_hand_pose({tcp.x, tcp.y, tcp.z}, tcp.jaw_yaw);
}

void PhysicsTable::drive_hand(const TableTcp& target, double dt) {
  std::lock_guard lock(mutex_);
  world_.drive_hand({target.x, target.y, target.z}, target.jaw_yaw, dt);
  take_fallen();
}

bool PhysicsTable::try_drive_hand(const TableTcp& target, double dt) {
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock) return false;
  world_.drive_hand({target.x, target.y, target.z}, target.jaw_yaw, dt);
  take_fallen();
  return true;
}

double PhysicsTable::run_pads(double opening) {
  std::lock_guard lock(mutex_);
  world_.set_opening(opening);
  take_fallen();
  return world_.hand().opening;
}

HandState PhysicsTable::hand() const {
  std::lock_guard lock(mutex_);
  return world_.hand();
}

Observation PhysicsTable::observe() const {
  std::lock_guard lock(mutex_);
  Observer observer({}, 0);
  Observation seen = observer.observe(world_);
  Observation out;
  out.scene.workspace = workspace_;
  out.scene.bin = bin_;
  out.largest_overlap = seen.largest_overlap;
  out.overlaps_resolved = seen.overlaps_resolved;
  for (std::size_t k = 0; k < seen.world_index.size(); ++k) {
    if (fate_locked(seen.world_index[k]) != ObjectFate::on_table) continue;
    out.scene.objects.push_back(std::move(seen.scene.objects[k]));
    out.world_index.push_back(seen.world_index[k]);
  }
  return out;
}

std::uint64_t PhysicsTable::steps() const {
  std::lock_guard lock(mutex_);
  return world_.steps();
}

std::size_t PhysicsTable::object_count() const { return taken_.size(); }

ObjectFate PhysicsTable::fate(std::size_t i) const {
  std::lock_guard lock(mutex_);
  return fate_locked(i);
}

WorldSummary PhysicsTable::summary() const {
  std::lock_guard lock(mutex_);
  WorldSummary out;
  out.time = world_.time();
  out.steps = world_.steps();
  for (std::size_t i = 0; i < taken_.size(); ++i) {
    const ObjectFate fate = fate_locked(i);
    const bool away = fate == ObjectFate::in_bin || fate == ObjectFate::dropped;
    out.objects.push_back({world_.object_id(i), fate, away ? taken_[i].position : world_.object_pose(i).position});
  }
  return out;
}

ObjectFate PhysicsTable::fate_locked(std::size_t i) const {
  if (taken_.at(i).fate != ObjectFate::on_table) return taken_[i].fate;
  return world_.object_pose(i).position.z > options_.params.lifted_height ? ObjectFate::in_hand : ObjectFate::on_table;
}

void PhysicsTable::take_fallen() {
  for (std::size_t i = 0; i < taken_.size(); ++i) {
    if (!world_.on_table(i)) continue;
    const Vec3 at = world_.object_pose(i).position;
    // Low and outside the box: it has come down beside the table, the bin or the floor.
    if (inside(workspace_, at) || at.z >= options_.params.lifted_height) continue;
    const bool in_bin = std::abs(at.x - bin_.x) <= options_.bin_half_size &&
                        std::abs(at.y - bin_.y) <= options_.bin_half_size;
    taken_[i] = {in_bin ? ObjectFate::in_bin : ObjectFate::dropped, at};
    world_.park(i);
  }
}

}  // namespace pushmog::sim::cell
