// The simulated UR5 with the physics world's hand at its tool: a KinematicArm plans and streams
// the motion (joints, TCP, speeds stay the kinematic arm's), and every control step the world's
// hand is driven to the arm's TCP (table_placement.hpp's convention) for the same time, so that
// what the arm's path runs into moves. The hand's x, y, z and yaw servos are stiff but
// force-limited: a TCP commanded into the table or onto an object stalls the hand there while
// the arm's state goes on to the target, as an arm with a compliant wrist would report it.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "pushmog/sim/cell/physics_table.hpp"
#include "pushmog/sim/cell/table_placement.hpp"
#include "pushmog/sim/program/arm_backend.hpp"
#include "pushmog/sim/program/kinematic_arm.hpp"

namespace pushmog::sim::cell {

class PhysicsArm final : public program::ArmBackend {
 public:
  // Puts the world's hand at the arm's initial TCP. Throws std::invalid_argument (as
  // KinematicArm) or for a null table.
  PhysicsArm(std::shared_ptr<PhysicsTable> table, TablePlacement placement, program::KinematicArmOptions options = {});

  program::ArmState state() const override;
  void move_j(const program::Vector6d& q, double speed, double acceleration) override;
  void move_l(const program::Vector6d& pose, double speed, double acceleration) override;
  void stop_l(double deceleration) override;
  void stop_j(double deceleration) override;
  void halt() override;
  // The arm's step, then the hand driven to its TCP over dt. While the gripper's pads hold the
  // world (a stroke runs at once, in world time), the cycle does not wait: the hand catches up
  // over the missed time at the next cycle that gets the world. A SimulationError of the world
  // halts the arm and is its fault (take_fault).
  void step(double dt) override;
  std::optional<std::string> take_fault() override;

  const std::shared_ptr<program::KinematicArm>& kinematic_arm() const { return arm_; }
  const std::shared_ptr<PhysicsTable>& table() const { return table_; }
  const TablePlacement& placement() const { return placement_; }
  // The arm's TCP in the table frame, the jaw yaw unwrapped as the hand was last driven.
  TableTcp tcp_in_table() const;

 private:
  // The arm's TCP in the table frame, its jaw yaw the one nearest the last (the hinge must
  // never turn a whole turn because the heading passed +-pi).
  TableTcp unwrapped_tcp() const;

  std::shared_ptr<PhysicsTable> table_;
  TablePlacement placement_;
  std::shared_ptr<program::KinematicArm> arm_;
  mutable std::mutex mutex_;
  double jaw_yaw_ = 0.0;
  double missed_ = 0.0;  // s of arm time the hand has not been driven for yet
  std::optional<std::string> fault_;
};

}  // namespace pushmog::sim::cell
