#include "pushmog/sim/mjcf_builder.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace pushmog::sim {

std::string mjcf_names::object_body(std::size_t index) { return "object" + std::to_string(index); }

namespace {

constexpr double kGravity = 9.81;
// Contact buffers: each prism rests on the table on up to 8 posts and touches a few neighbours;
// the pads add a few dozen. Measured peak on 34-object scenes: 7.4 contacts and 24 rows per
// object. MuJoCo 2.2 allocates njmax^2 for the solver, so these are not made generous.
constexpr int kContactsPerObject = 12;
constexpr int kContactsBase = 64;
// Elliptic cones with condim 4 take up to 4 rows per contact.
constexpr int kRowsPerContact = 4;

// Collision classes (MuJoCo collides a and b when a.contype & b.conaffinity or the reverse):
// objects (slabs and posts) touch objects and pads; posts and pads touch the table; slabs do
// not, so that only the posts carry a prism.
constexpr int kPrismBit = 1;
constexpr int kPostBit = 2;
constexpr int kPadBit = 4;

// The hand's rotational inertia about each axis (kg m^2): a compact wrist; only yaw moves.
constexpr double kHandInertia = 0.005;

// Friction on all three axes of MuJoCo's triple: sliding, torsional, rolling (unused, condim 4).
std::string friction(double sliding, double torsional) {
  std::ostringstream out;
  out.precision(9);
  out << sliding << ' ' << torsional << " 0.0001";
  return out.str();
}

// Critical damping of a servo of stiffness k driving inertia m.
double critical_damping(double stiffness, double inertia) { return 2.0 * std::sqrt(stiffness * inertia); }

class Writer {
 public:
  Writer() { out_.precision(12); }
  template <typename T>
  Writer& operator<<(const T& value) {
    out_ << value;
    return *this;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

void write_options(Writer& w, const planner::Scene& scene, const PhysicsParams& p) {
  const int contacts = kContactsBase + kContactsPerObject * static_cast<int>(scene.objects.size());
  // Elliptic friction cones, as MuJoCo advises for grasping: friction is isotropic in the
  // tangent plane (pyramids favour their edge directions), and they ran faster than pyramids here.
  w << "  <option timestep=\"" << p.timestep << "\" gravity=\"0 0 " << -kGravity
    << "\" cone=\"elliptic\" impratio=\"1\"/>\n";
  w << "  <size nconmax=\"" << contacts << "\" njmax=\"" << contacts * kRowsPerContact << "\"/>\n";
  w << "  <default>\n    <geom condim=\"4\" solref=\"" << p.contact_time_constant << " 1\" solimp=\""
    << p.contact_impedance << ' ' << p.contact_impedance << " 0.001\"/>\n  </default>\n";
}

void write_meshes(Writer& w, const planner::Scene& scene, const PhysicsParams& p) {
  w << "  <asset>\n";
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const planner::Object& o = scene.objects[i];
    const planner::Vec2 c = o.polygon.centroid();
    w << "    <mesh name=\"mesh" << i << "\" vertex=\"";
    const double half_slab = 0.5 * o.height / p.object_layers;
    for (const double z : {-half_slab, half_slab}) {
      for (const planner::Vec2 v : o.polygon.vertices()) w << (v.x - c.x) << ' ' << (v.y - c.y) << ' ' << z << ' ';
    }
    w << "\"/>\n";
  }
  w << "  </asset>\n";
}

void write_pad(Writer& w, std::string_view name, double sign, const planner::Gripper& g, const PhysicsParams& p) {
  const double inner = 0.5 * g.pad_thickness;
  const double outer = 0.5 * g.max_opening + 0.5 * g.pad_thickness;
  const double lo = sign < 0 ? -outer : inner;
  const double hi = sign < 0 ? -inner : outer;
  w << "      <body name=\"" << name << "\">\n";
  w << "        <joint name=\"" << name << "\" type=\"slide\" axis=\"1 0 0\" limited=\"true\" range=\"" << lo << ' '
    << hi << "\" damping=\"" << critical_damping(p.pad_stiffness, p.pad_mass) << "\"/>\n";
  // The pad's face is a grid of tiles: MuJoCo's box-mesh collider gives one contact point per
  // geom pair, anywhere in the overlap, and a single point per pad let opposite pads press at
  // opposite corners of an object and twist it out of the grasp. One point per tile spreads
  // the contact over the face as a real pad's is. Priority 2: the pad's friction is the
  // contact's, whatever it touches.
  const int tiles = p.pad_tiles_across * p.pad_tiles_high;
  const double tile_width = g.pad_width / p.pad_tiles_across, tile_height = p.pad_height / p.pad_tiles_high;
  for (int a = 0; a < p.pad_tiles_across; ++a) {
    for (int h = 0; h < p.pad_tiles_high; ++h) {
      w << "        <geom type=\"box\" size=\"" << 0.5 * g.pad_thickness << ' ' << 0.5 * tile_width << ' '
        << 0.5 * tile_height << "\" pos=\"0 " << -0.5 * g.pad_width + (a + 0.5) * tile_width << ' '
        << (h + 0.5) * tile_height << "\" mass=\"" << p.pad_mass / tiles << "\" contype=\"" << kPadBit
        << "\" conaffinity=\"" << kPrismBit << "\" priority=\"2\" friction=\""
        << friction(p.pad_friction, p.torsional_friction) << "\" rgba=\"0.2 0.2 0.2 1\"/>\n";
    }
  }
  w << "      </body>\n";
}

void write_hand(Writer& w, const planner::Gripper& g, const PhysicsParams& p) {
  w << "    <body name=\"hand\">\n";
  w << "      <inertial pos=\"0 0 0\" mass=\"" << p.hand_mass << "\" diaginertia=\"" << kHandInertia << ' '
    << kHandInertia << ' ' << kHandInertia << "\"/>\n";
  for (const auto& [name, axis] : {std::pair{mjcf_names::hand_x, "1 0 0"}, std::pair{mjcf_names::hand_y, "0 1 0"},
                                   std::pair{mjcf_names::hand_z, "0 0 1"}}) {
    w << "      <joint name=\"" << name << "\" type=\"slide\" axis=\"" << axis << "\"/>\n";
  }
  w << "      <joint name=\"" << mjcf_names::hand_yaw << "\" type=\"hinge\" axis=\"0 0 1\"/>\n";
  write_pad(w, mjcf_names::pad_negative, -1.0, g, p);
  write_pad(w, mjcf_names::pad_positive, +1.0, g, p);
  w << "    </body>\n";
}

// Corner posts: a thin capsule inscribed in each vertical edge of each slab, tangent to the
// edge's two side faces and to the slab's rims, so it never pokes out of the prism. MuJoCo's
// convex colliders give one contact point per pair of geoms; without posts two taped faces
// pressed flat together touch at one point, which acts as a hinge, and a squeezed pair of
// objects buckles out of the jaw. With them a face touches another at the ends of the shared
// stretch, as a real face does. They also carry the prism on the table: MuJoCo's plane-mesh
// collider keeps only 3 corners of a flat face and picks others as the prism rocks by
// micrometres, so a resting prism walked (mm per second, measured); one contact per post end
// is steady, standing or toppled.
std::vector<planner::Vec2> post_positions(const planner::Object& o, double radius) {
  const std::vector<planner::Vec2>& v = o.polygon.vertices();
  const planner::Vec2 c = o.polygon.centroid();
  std::vector<planner::Vec2> posts;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const planner::Vec2 prev = v[(i + v.size() - 1) % v.size()], next = v[(i + 1) % v.size()];
    const planner::Vec2 a = (prev - v[i]) / planner::norm(prev - v[i]);
    const planner::Vec2 b = (next - v[i]) / planner::norm(next - v[i]);
    const planner::Vec2 bisector = (a + b) / planner::norm(a + b);
    const double half_angle = 0.5 * std::acos(std::clamp(planner::dot(a, b), -1.0, 1.0));
    posts.push_back(v[i] + bisector * (radius / std::sin(half_angle)) - c);
  }
  return posts;
}

void write_objects(Writer& w, const planner::Scene& scene, const PhysicsParams& p) {
  const std::string object_friction = friction(p.object_friction, p.torsional_friction);
  const double r = p.corner_radius;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const planner::Object& o = scene.objects[i];
    const planner::Vec2 c = o.polygon.centroid();
    w << "    <body name=\"" << mjcf_names::object_body(i) << "\" pos=\"" << c.x << ' ' << c.y << ' ' << 0.5 * o.height
      << "\">\n      <freejoint/>\n";
    // Stacked slabs, for the posts' reason: one contact point per touching pair of geoms, so
    // slabs let faces touch at several heights.
    const double slab = o.height / p.object_layers;
    const std::vector<planner::Vec2> posts = post_positions(o, r);
    for (int l = 0; l < p.object_layers; ++l) {
      const double bottom = -0.5 * o.height + l * slab;
      w << "      <geom type=\"mesh\" mesh=\"mesh" << i << "\" pos=\"0 0 " << bottom + 0.5 * slab << "\" contype=\""
        << kPrismBit << "\" conaffinity=\"" << kPrismBit << "\" friction=\"" << object_friction << "\" ";
      if (p.object_mass) {
        w << "mass=\"" << *p.object_mass / p.object_layers << "\"";
      } else {
        w << "density=\"" << p.object_density << "\"";
      }
      w << " rgba=\"0.8 0.5 0.2 1\"/>\n";
      const double lo = bottom + r, hi = bottom + slab - r;
      for (const planner::Vec2 post : posts) {
        w << "      <geom ";
        if (hi > lo) {
          w << "type=\"capsule\" fromto=\"" << post.x << ' ' << post.y << ' ' << lo << ' ' << post.x << ' ' << post.y
            << ' ' << hi << "\"";
        } else {
          w << "type=\"sphere\" pos=\"" << post.x << ' ' << post.y << ' ' << bottom + 0.5 * slab << "\"";
        }
        w << " size=\"" << r << "\" density=\"0\" contype=\"" << (kPrismBit | kPostBit) << "\" conaffinity=\""
          << kPrismBit << "\" friction=\"" << object_friction << "\" group=\"3\"/>\n";
      }
    }
    w << "    </body>\n";
  }
}

// Position servo plus velocity servo on one joint, both force limited.
void write_servo(Writer& w, std::string_view joint, double stiffness, double damping, double force_limit) {
  w << "    <position name=\"" << joint << "\" joint=\"" << joint << "\" kp=\"" << stiffness
    << "\" forcelimited=\"true\" forcerange=\"" << -force_limit << ' ' << force_limit << "\"/>\n";
  w << "    <velocity name=\"" << joint << mjcf_names::velocity_suffix << "\" joint=\"" << joint << "\" kv=\""
    << damping << "\" forcelimited=\"true\" forcerange=\"" << -force_limit << ' ' << force_limit << "\"/>\n";
}

void write_actuators(Writer& w, const planner::Gripper& g, const PhysicsParams& p) {
  const double carried = p.hand_mass + 2.0 * p.pad_mass;
  const double pad_reach = 0.5 * g.max_opening + 0.5 * g.pad_thickness;
  const double yaw_inertia = kHandInertia + 2.0 * p.pad_mass * pad_reach * pad_reach;
  w << "  <actuator>\n";
  for (const std::string_view joint : {mjcf_names::hand_x, mjcf_names::hand_y, mjcf_names::hand_z}) {
    write_servo(w, joint, p.hand_stiffness, critical_damping(p.hand_stiffness, carried), p.hand_force_limit);
  }
  // A torque limit that matches the linear one at the pads' reach.
  write_servo(w, mjcf_names::hand_yaw, p.yaw_stiffness, critical_damping(p.yaw_stiffness, yaw_inertia),
              p.hand_force_limit * pad_reach);
  for (const std::string_view pad : {mjcf_names::pad_negative, mjcf_names::pad_positive}) {
    w << "    <position name=\"" << pad << "\" joint=\"" << pad << "\" kp=\"" << p.pad_stiffness
      << "\" forcelimited=\"true\" forcerange=\"" << -p.jaw_force_limit << ' ' << p.jaw_force_limit << "\"/>\n";
  }
  w << "  </actuator>\n";
}

}  // namespace

std::string build_mjcf(const planner::Scene& scene, const planner::Gripper& gripper, const PhysicsParams& params) {
  params.validate();
  gripper.validate();
  Writer w;
  w << "<mujoco model=\"pushmog-bench\">\n  <compiler angle=\"radian\"/>\n";
  write_options(w, scene, params);
  write_meshes(w, scene, params);
  w << "  <worldbody>\n";
  // Priority 1: object-table contacts take the table's friction, not the taped objects'.
  w << "    <geom name=\"table\" type=\"plane\" size=\"5 5 0.1\" condim=\"3\" priority=\"1\" contype=\"0\" conaffinity=\""
    << (kPostBit | kPadBit) << "\" friction=\"" << friction(params.table_friction, params.torsional_friction)
    << "\"/>\n";
  write_hand(w, gripper, params);
  write_objects(w, scene, params);
  w << "  </worldbody>\n";
  write_actuators(w, gripper, params);
  w << "</mujoco>\n";
  return w.str();
}

}  // namespace pushmog::sim
