#include "pushmog/sim/physics_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pushmog::sim {

namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("physics.") + field + ": " + rule);
}
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

void PhysicsParams::validate() const {
  require(positive(object_density), "object_density", "must be a positive number (kg/m^3)");
  require(!object_mass || positive(*object_mass), "object_mass", "must be a positive number (kg)");
  require(positive(corner_radius) && corner_radius < 0.005, "corner_radius", "must be in (0, 0.005) m");
  require(object_layers >= 1 && object_layers <= 16, "object_layers", "must be an integer in [1, 16]");
  require(pad_tiles_across >= 1 && pad_tiles_across <= 16, "pad_tiles_across", "must be an integer in [1, 16]");
  require(pad_tiles_high >= 1 && pad_tiles_high <= 16, "pad_tiles_high", "must be an integer in [1, 16]");
  require(non_negative(table_friction), "table_friction", "must be a non-negative number");
  require(non_negative(object_friction), "object_friction", "must be a non-negative number");
  require(non_negative(pad_friction), "pad_friction", "must be a non-negative number");
  require(non_negative(torsional_friction), "torsional_friction", "must be a non-negative number (m)");
  require(positive(jaw_force_limit), "jaw_force_limit", "must be a positive number (N)");
  require(positive(jaw_speed), "jaw_speed", "must be a positive number (m/s)");
  require(positive(pad_mass), "pad_mass", "must be a positive number (kg)");
  require(positive(pad_height), "pad_height", "must be a positive number (m)");
  require(positive(pad_stiffness), "pad_stiffness", "must be a positive number (N/m)");
  require(positive(hand_mass), "hand_mass", "must be a positive number (kg)");
  require(positive(hand_stiffness), "hand_stiffness", "must be a positive number (N/m)");
  require(positive(yaw_stiffness), "yaw_stiffness", "must be a positive number (N m/rad)");
  require(positive(hand_force_limit), "hand_force_limit", "must be a positive number (N)");
  require(positive(hand_speed), "hand_speed", "must be a positive number (m/s)");
  require(positive(push_speed), "push_speed", "must be a positive number (m/s)");
  require(positive(hand_acceleration), "hand_acceleration", "must be a positive number (m/s^2)");
  require(positive(yaw_speed), "yaw_speed", "must be a positive number (rad/s)");
  require(positive(yaw_acceleration), "yaw_acceleration", "must be a positive number (rad/s^2)");
  require(non_negative(table_clearance), "table_clearance", "must be a non-negative number (m)");
  require(positive(transit_clearance), "transit_clearance", "must be a positive number (m)");
  require(positive(lift_height), "lift_height", "must be a positive number (m)");
  require(positive(lifted_height) && lifted_height < lift_height, "lifted_height",
          "must be positive and below lift_height (m)");
  require(positive(timestep) && timestep <= 0.01, "timestep", "must be in (0, 0.01] s");
  require(std::isfinite(contact_time_constant) && contact_time_constant >= 2.0 * timestep, "contact_time_constant",
          "must be at least two timesteps (s)");
  require(std::isfinite(contact_impedance) && contact_impedance > 0.9 && contact_impedance < 1.0, "contact_impedance",
          "must be in (0.9, 1)");
  require(non_negative(settle_time), "settle_time", "must be a non-negative number (s)");
}

}  // namespace pushmog::sim
