// The simulated 2F-85's fingers in the physics world: a stroke runs the world's pads, so the
// gripper reports an object (gOBJ 2 or 1) exactly when the pads met one, and gOBJ 3 once it has
// slipped out of them.
#pragma once

#include <memory>
#include <optional>

#include "pushmog/sim/cell/physics_table.hpp"
#include "pushmog/sim/robotiq/backend.hpp"

namespace pushmog::sim::cell {

class PhysicsGripperBackend final : public robotiq::GripperBackend {
 public:
  // Throws std::invalid_argument for a null table.
  explicit PhysicsGripperBackend(std::shared_ptr<PhysicsTable> table);

  // Runs the world's pads to stroke.to_opening_m with the hand held still, and returns where
  // they stopped when that is short of the target by more than kShortfallM in the stroke's
  // direction (an object between the pads while closing, or against them while opening), else
  // nullopt. The pads move at the world's own jaw speed and press with its force limit
  // (PhysicsParams): the stroke's register speed and force are not used, the gripper model
  // still times the fingers by them. The world's time runs on by the stroke's duration.
  std::optional<double> contact_opening(const robotiq::FingerStroke& stroke) override;
  // The pads keep pressing toward closed after a contact, so an object that slips out of them
  // lets them close: held while they are still within kLostM of where they stopped on it.
  bool still_holding(double opening_m) override;

  // Pads stopped closer to their target than this reached it: a pad's servo stops that short
  // of its reference against nothing but friction and rounding.
  static constexpr double kShortfallM = 0.001;
  // More than the creep of a held squeeze into the taped faces (soft contacts, about 1 mm).
  static constexpr double kLostM = 0.003;

 private:
  std::shared_ptr<PhysicsTable> table_;
};

}  // namespace pushmog::sim::cell
