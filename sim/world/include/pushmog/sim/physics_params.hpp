// Every number of the physics bench's world, with its default and where the default comes from.
#pragma once

#include <optional>

namespace pushmog::sim {

struct PhysicsParams {
  // --- Objects -------------------------------------------------------------------------------
  // Wood-like, so the set's prisms weigh 9 to 34 g (median 20 g), hand-sized blocks as in the
  // paper. The ISRR simulation's 2 kg objects would be 6 kg in a 3-object grasp: beyond what 20 N
  // of grip holds with any friction, and not what the physical experiments lifted.
  double object_density = 700.0;         // kg/m^3
  std::optional<double> object_mass;     // kg per object; when set it replaces the density

  // Radius of the posts inscribed in the prism's vertical edges (see build_mjcf): small, so that
  // the support polygon is the footprint to within a millimetre.
  double corner_radius = 0.0005;  // m

  // MuJoCo's convex colliders give one contact point per pair of geoms: each prism is this many
  // stacked slabs with posts in its edges, and each pad face a grid of tiles, so that contacts
  // spread over a face as real ones do (see build_mjcf).
  int object_layers = 3;
  int pad_tiles_across = 3;
  int pad_tiles_high = 3;

  // --- Friction (MuJoCo takes one coefficient per contact: the table's for object-table
  // contacts, the pads' for pad-anything, the objects' own for object-object) -------------------
  // Plastic or wood on a table. ISRR's 0.05 idealised a frictionless table; the paper's objects
  // were pushed on a real one, and a fork push is stable with moderate friction.
  double table_friction = 0.3;
  // The paper wraps the objects' graspable faces in frictional tape, so objects grip each other
  // in a multi-object grasp (the middle object hangs from its neighbours' friction).
  double object_friction = 0.6;
  // Rubber pads against taped faces.
  double pad_friction = 1.0;
  // Torsional friction: the radius of a contact's patch (m), the resistance to turning about the
  // contact normal that MuJoCo's point contacts otherwise lack. A few millimetres, as for a
  // rubber pad pressed on a taped face; the bench's OpT was the same at 0.005 and 0.01.
  double torsional_friction = 0.005;

  // --- Jaw -------------------------------------------------------------------------------------
  // Robotiq 2F-85: 20 to 235 N grip force, 20 to 150 mm/s closing. The low end of both: 20 N
  // holds 3 light objects, and a slow squeeze lets a pair of objects slide into line instead of
  // buckling out of the jaw (at 100 mm/s push-mog's OpT fell from 1.27 to 1.19 on 5 scenes).
  double jaw_force_limit = 20.0;   // N per pad
  double jaw_speed = 0.02;         // m/s per pad (40 mm/s closing)
  double pad_mass = 0.1;           // kg per pad
  // The pads' contact face is planner::Gripper's pad_width across the jaw and this tall (2F-85).
  double pad_height = 0.0375;      // m
  double pad_stiffness = 1.0e4;    // N/m: the finger's position servo (saturates at the limit after 2 mm)

  // --- Hand (carried on slide x, y, z and hinge yaw joints by stiff position servos) ------------
  double hand_mass = 1.0;          // kg, the moving wrist without the pads
  double hand_stiffness = 2.0e4;   // N/m on x, y, z; stiff enough that a push deflects it < 0.1 mm
  double yaw_stiffness = 50.0;     // N m/rad
  // The UR5's protective stop, roughly: a hand landing on an object stalls instead of crushing
  // it into the table.
  double hand_force_limit = 40.0;  // N per axis
  double hand_speed = 0.5;         // m/s for moves in free space
  double push_speed = 0.05;        // m/s along a push: slow enough to be quasi-static
  double hand_acceleration = 2.0;  // m/s^2 at the start and end of every move
  double yaw_speed = 3.0;          // rad/s
  double yaw_acceleration = 12.0;  // rad/s^2
  // Pad bottoms this far above the table when grasping (and at the lowest when pushing).
  double table_clearance = 0.002;  // m
  // Moves in free space go this far above the tallest thing on the table.
  double transit_clearance = 0.02;  // m
  double lift_height = 0.1;        // m, the paper's lift before carrying to the bin
  // An object whose centroid is this far above the table while the hand is lifted went up with it.
  double lifted_height = 0.05;     // m

  // --- Simulation ------------------------------------------------------------------------------
  double timestep = 0.002;         // s
  // Contacts: time constant (>= 2 timesteps) and impedance (flat, not rising with depth). With
  // the impedance rising from MuJoCo's default 0.95, a 20 N squeeze sank a pad 1.5 to 3 mm into
  // a 30 g object, which then slipped out (measured); MuJoCo's default 0.02 s is softer still.
  double contact_time_constant = 0.004;  // s
  double contact_impedance = 0.99;
  double settle_time = 0.3;        // s of waiting after each action for things to come to rest

  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

}  // namespace pushmog::sim
