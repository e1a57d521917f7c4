#include "pushmog/sim/cell/physics_gripper_backend.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace pushmog::sim::cell {

PhysicsGripperBackend::PhysicsGripperBackend(std::shared_ptr<PhysicsTable> table) : table_(std::move(table)) {
  if (!table_) throw std::invalid_argument("PhysicsGripperBackend: no physics table");
}

std::optional<double> PhysicsGripperBackend::contact_opening(const robotiq::FingerStroke& stroke) {
  // The world's stroke may be shorter than the gripper's: its end stops are not a contact.
  const double target = std::clamp(stroke.to_opening_m, 0.0, table_->options().gripper.max_opening);
  const double stopped = table_->run_pads(target);
  const double shortfall = stroke.closing() ? stopped - target : target - stopped;
  if (shortfall > kShortfallM) return stopped;
  return std::nullopt;
}

bool PhysicsGripperBackend::still_holding(double opening_m) { return table_->hand().opening > opening_m - kLostM; }

}  // namespace pushmog::sim::cell
