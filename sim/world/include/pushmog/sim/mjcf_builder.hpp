// The MuJoCo model (MJCF text) of a table scene: the table, every object as an extruded convex
// prism, and a parallel jaw carried by position-servoed joints.
#pragma once

#include <string>
#include <string_view>

#include "pushmog/planner/gripper.hpp"
#include "pushmog/planner/scene.hpp"
#include "pushmog/sim/physics_params.hpp"

namespace pushmog::sim {

// Names in the model that the world looks up.
namespace mjcf_names {
inline constexpr std::string_view hand_x = "hand_x";
inline constexpr std::string_view hand_y = "hand_y";
inline constexpr std::string_view hand_z = "hand_z";
inline constexpr std::string_view hand_yaw = "hand_yaw";
// Velocity servos share their joint's name with this suffix.
inline constexpr std::string_view velocity_suffix = "_velocity";
// The pad on the jaw axis' negative side, and the other one.
inline constexpr std::string_view pad_negative = "pad_negative";
inline constexpr std::string_view pad_positive = "pad_positive";
// Object i's body is "object<i>", in scene order.
std::string object_body(std::size_t index);
}  // namespace mjcf_names

// Frames: the table is the plane z = 0. The hand's slide joints give the jaw centre (x, y) and
// the height of the pads' bottom faces (z); its hinge the jaw axis (yaw, the direction from the
// negative pad to the positive one). A pad's slide coordinate is its centre's offset along the
// jaw axis. Each object's body frame sits at the prism's centroid (footprint centroid, half its
// height), so its position is the centre of mass for a uniform prism.
//
// The hand is a body on four joints, not a mocap weld, so that the servos' force limits act as
// a protective stop (a hand landing on an object stalls) and the world can read the hand's
// real pose. Each joint has a stiff position servo and a critically damped velocity servo fed
// the reference velocity, so the hand follows its path without the lag plain damping causes.
// Throws std::invalid_argument from params.validate() or gripper.validate().
std::string build_mjcf(const planner::Scene& scene, const planner::Gripper& gripper, const PhysicsParams& params);

}  // namespace pushmog::sim
