// The physical table: a MuJoCo simulation of the scene's objects and the parallel jaw, driven by
// hand moves and jaw commands that each run the simulation until they are done.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushmog/planner/gripper.hpp"
#include "pushmog/planner/scene.hpp"
#include "pushmog/sim/mujoco_model.hpp"
#include "pushmog/sim/physics_params.hpp"

namespace pushmog::sim {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// MuJoCo reported a diverging or overfull simulation; the message names the warning.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BodyPose {
  Vec3 position;                    // the prism's centroid
  std::array<double, 9> rotation{}; // row-major, body to world
  // Turn about the vertical of the body's x axis (rad): the yaw of an upright object.
  double yaw() const;
  // Angle between the body's axis and the vertical (rad): 0 upright, pi/2 on its side.
  double tilt() const;
};

struct HandState {
  Vec3 position;         // jaw centre over the table; z is the pads' bottom height
  double yaw = 0.0;      // jaw axis angle (rad), unwrapped
  double opening = 0.0;  // between the pads' inner faces (m)
};

class SimWorld {
 public:
  // Builds and loads the model, puts the open hand above the workspace and lets the objects
  // settle. Throws std::invalid_argument (bad parameters) or ModelError.
  SimWorld(const planner::Scene& scene, const planner::Gripper& gripper, const PhysicsParams& params);

  const PhysicsParams& params() const { return params_; }
  const planner::Gripper& gripper() const { return gripper_; }
  const planner::Workspace& workspace() const { return workspace_; }
  planner::Vec2 bin() const { return bin_; }

  std::size_t object_count() const { return objects_.size(); }
  const std::string& object_id(std::size_t i) const { return objects_[i].id; }
  // False once the object has been taken away (parked).
  bool on_table(std::size_t i) const { return !objects_[i].parked; }
  BodyPose object_pose(std::size_t i) const;
  // The prism's corners in the world: the footprint at the bottom, then at the top.
  std::vector<Vec3> object_vertices(std::size_t i) const;
  // Removes an object from the table for good: it is moved far away and stops colliding.
  void park(std::size_t i);

  HandState hand() const;
  // Straight line from the current reference to `target` (turning the jaw to `yaw` on the way)
  // at up to `speed`, then until the hand has caught up. Throws SimulationError.
  //
  // A move in free space (pads touching nothing, start and end at or above transit_height()) is
  // not stepped: nothing on the table can change during it, so the hand is put at its end. Its
  // duration belongs to the bench's cycle-time model, not to simulated time. The same holds
  // for set_opening() there.
  void move_hand(Vec3 target, double yaw, double speed);
  // Pads move at the jaw speed to `opening` (clamped to the stroke), then the jaw waits for them.
  // The hand holds still at its reference meanwhile (as after every move).
  void set_opening(double opening);
  // Pads close at the jaw speed toward fully closed, pressing with at most the force limit on
  // whatever they meet; returns once the pads have stopped and keeps squeezing afterwards.
  void close_jaws();
  void wait(double seconds);

  // For an outside controller that streams the hand's path (the simulated cell's arm), one
  // control cycle at a time:
  // Puts the hand at rest at the pose at once, the pads where they are (a starting pose).
  void set_hand_pose(Vec3 position, double yaw);
  // The hand's references run along a straight line from where they are to `target` over
  // `duration` seconds, fed the line's velocity, and the world steps meanwhile. Whatever part
  // of the duration is shorter than a timestep is carried to the next call, so that the world's
  // time stays within one timestep of the sum of the durations. The velocity references stay
  // at the line's velocity afterwards (the path is expected to go on); a call with the target
  // where the hand already is holds it still. Throws SimulationError.
  void drive_hand(Vec3 target, double yaw, double duration);

  // Height for moves in free space: the pads' bottoms clear everything on the table.
  double transit_height() const;

  double time() const;
  std::uint64_t steps() const { return steps_; }

 private:
  struct ObjectEntry {
    std::string id;
    int body = -1;
    int first_geom = -1;  // the body's geoms: slabs and corner spheres
    int geoms = 0;
    int qpos = -1;  // address of the free joint's 7 coordinates
    int dof = -1;   // and of its 6 velocities
    std::vector<Vec3> local_vertices;
    bool parked = false;
  };
  struct Servo {
    int joint_qpos = -1;
    int joint_dof = -1;
    int position_actuator = -1;
    int velocity_actuator = -1;  // -1 for the pads, which have none
  };

  void step();
  void ramp_pads(double target_opening);
  void settle_hand();
  bool in_free_space(double target_z) const;
  bool pads_touch_anything() const;
  void place_hand();

  PhysicsParams params_;
  planner::Gripper gripper_;
  planner::Workspace workspace_;
  planner::Vec2 bin_;
  ModelPtr model_;
  DataPtr data_;
  std::vector<ObjectEntry> objects_;
  std::array<Servo, 4> hand_servos_;  // x, y, z, yaw
  std::array<Servo, 2> pad_servos_;   // negative side, positive side
  std::array<int, 2> pad_bodies_{};
  std::array<double, 4> hand_reference_{};
  std::array<double, 4> hand_reference_velocity_{};
  std::array<double, 2> pad_reference_{};
  double undriven_time_ = 0.0;  // drive_hand()'s carry: less than one timestep
  std::uint64_t steps_ = 0;
};

}  // namespace pushmog::sim
