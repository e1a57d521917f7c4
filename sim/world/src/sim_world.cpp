#include "pushmog/sim/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "pushmog/sim/mjcf_builder.hpp"
#include "pushmog/sim/motion_profile.hpp"

namespace pushmog::sim {

namespace {

// A move is done when the hand is this close to its reference and this slow.
constexpr double kArrivedDistance = 1e-4;  // m
constexpr double kArrivedSpeed = 1e-3;     // m/s
constexpr double kArrivalTimeout = 0.3;    // s: a hand stalled against something gives up waiting
// The pads count as stopped below this speed, held for kPadStoppedTime.
constexpr double kPadStoppedSpeed = 1e-3;  // m/s
constexpr double kPadStoppedTime = 0.05;   // s
constexpr double kPadTimeout = 0.5;        // s after the pads' references arrived
// Where taken objects go: far from the table and from each other.
constexpr double kParkingDistance = 1000.0;  // m

int require_id(const mjModel& m, mjtObj type, std::string_view name) {
  const int id = mj_name2id(&m, type, std::string(name).c_str());
  if (id < 0) throw ModelError("MuJoCo model lacks '" + std::string(name) + "'");
  return id;
}

double square(double v) { return v * v; }

}  // namespace

double BodyPose::yaw() const { return std::atan2(rotation[3], rotation[0]); }
double BodyPose::tilt() const { return std::acos(std::clamp(rotation[8], -1.0, 1.0)); }

SimWorld::SimWorld(const planner::Scene& scene, const planner::Gripper& gripper, const PhysicsParams& params)
    : params_(params),
      gripper_(gripper),
      workspace_(scene.workspace),
      bin_(scene.bin),
      model_(load_model(build_mjcf(scene, gripper, params))),
      data_(make_data(*model_)) {
  const mjModel& m = *model_;
  const auto servo = [&](std::string_view joint, bool with_velocity) {
    const int j = require_id(m, mjOBJ_JOINT, joint);
    Servo s{m.jnt_qposadr[j], m.jnt_dofadr[j], require_id(m, mjOBJ_ACTUATOR, joint), -1};
    if (with_velocity) {
      s.velocity_actuator = require_id(m, mjOBJ_ACTUATOR, std::string(joint) + std::string(mjcf_names::velocity_suffix));
    }
    return s;
  };
  hand_servos_ = {servo(mjcf_names::hand_x, true), servo(mjcf_names::hand_y, true), servo(mjcf_names::hand_z, true),
                  servo(mjcf_names::hand_yaw, true)};
  pad_servos_ = {servo(mjcf_names::pad_negative, false), servo(mjcf_names::pad_positive, false)};
  pad_bodies_ = {require_id(m, mjOBJ_BODY, mjcf_names::pad_negative), require_id(m, mjOBJ_BODY, mjcf_names::pad_positive)};

  objects_.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const planner::Object& o = scene.objects[i];
    ObjectEntry e;
    e.id = o.id;
    e.body = require_id(m, mjOBJ_BODY, mjcf_names::object_body(i));
    e.first_geom = m.body_geomadr[e.body];
    e.geoms = m.body_geomnum[e.body];
    const int joint = m.body_jntadr[e.body];
    e.qpos = m.jnt_qposadr[joint];
    e.dof = m.jnt_dofadr[joint];
    const planner::Vec2 c = o.polygon.centroid();
    for (const double z : {-0.5 * o.height, 0.5 * o.height}) {
      for (const planner::Vec2 v : o.polygon.vertices()) e.local_vertices.push_back({v.x - c.x, v.y - c.y, z});
    }
    objects_.push_back(std::move(e));
  }

  // The arm holds the hand's weight; the z servo only has to hold what the hand carries.
  const double carried = params_.hand_mass + 2.0 * params_.pad_mass;
  data_->qfrc_applied[hand_servos_[2].joint_dof] = -m.opt.gravity[2] * carried;

  mj_forward(model_.get(), data_.get());  // object poses, which transit_height() reads
  const double open = 0.5 * gripper_.max_opening + 0.5 * gripper_.pad_thickness;
  hand_reference_ = {0.5 * (workspace_.min.x + workspace_.max.x), 0.5 * (workspace_.min.y + workspace_.max.y),
                     transit_height(), 0.0};
  pad_reference_ = {-open, open};
  place_hand();
  wait(params_.settle_time);
}

BodyPose SimWorld::object_pose(std::size_t i) const {
  const int b = objects_[i].body;
  BodyPose pose;
  pose.position = {data_->xpos[3 * b], data_->xpos[3 * b + 1], data_->xpos[3 * b + 2]};
  std::copy_n(data_->xmat + 9 * b, 9, pose.rotation.begin());
  return pose;
}

std::vector<Vec3> SimWorld::object_vertices(std::size_t i) const {
  const BodyPose pose = object_pose(i);
  const auto& r = pose.rotation;
  std::vector<Vec3> out;
  out.reserve(objects_[i].local_vertices.size());
  for (const Vec3& v : objects_[i].local_vertices) {
    out.push_back({pose.position.x + r[0] * v.x + r[1] * v.y + r[2] * v.z,
                   pose.position.y + r[3] * v.x + r[4] * v.y + r[5] * v.z,
                   pose.position.z + r[6] * v.x + r[7] * v.y + r[8] * v.z});
  }
  return out;
}

void SimWorld::park(std::size_t i) {
  ObjectEntry& e = objects_[i];
  if (e.parked) return;
  e.parked = true;
  for (int g = e.first_geom; g < e.first_geom + e.geoms; ++g) {
    model_->geom_contype[g] = 0;
    model_->geom_conaffinity[g] = 0;
  }
  mjtNum* q = data_->qpos + e.qpos;
  const double far = kParkingDistance + static_cast<double>(i);
  const mjtNum parked[7] = {far, kParkingDistance, 1.0, 1.0, 0.0, 0.0, 0.0};
  std::copy_n(parked, 7, q);
  std::fill_n(data_->qvel + e.dof, 6, 0.0);
  // Held up against gravity so that it floats where it was left instead of falling forever.
  data_->xfrc_applied[6 * e.body + 2] = -model_->opt.gravity[2] * model_->body_mass[e.body];
  mj_forward(model_.get(), data_.get());
}

HandState SimWorld::hand() const {
  const auto q = [&](const Servo& s) { return data_->qpos[s.joint_qpos]; };
  return {{q(hand_servos_[0]), q(hand_servos_[1]), q(hand_servos_[2])},
          q(hand_servos_[3]),
          q(pad_servos_[1]) - q(pad_servos_[0]) - gripper_.pad_thickness};
}

void SimWorld::step() {
  for (std::size_t k = 0; k < hand_servos_.size(); ++k) {
    data_->ctrl[hand_servos_[k].position_actuator] = hand_reference_[k];
    data_->ctrl[hand_servos_[k].velocity_actuator] = hand_reference_velocity_[k];
  }
  for (std::size_t k = 0; k < pad_servos_.size(); ++k) data_->ctrl[pad_servos_[k].position_actuator] = pad_reference_[k];
  mj_step(model_.get(), data_.get());
  ++steps_;
  for (const auto& [warning, what] : {std::pair{mjWARN_BADQACC, "diverged (bad acceleration)"},
                                      std::pair{mjWARN_BADQVEL, "diverged (bad velocity)"},
                                      std::pair{mjWARN_BADQPOS, "diverged (bad position)"},
                                      std::pair{mjWARN_CONTACTFULL, "ran out of contacts"},
                                      std::pair{mjWARN_CNSTRFULL, "ran out of constraint rows"}}) {
    if (data_->warning[warning].number > 0) {
      throw SimulationError("MuJoCo simulation " + std::string(what) + " at t = " + std::to_string(time()) + " s");
    }
  }
}

bool SimWorld::pads_touch_anything() const {
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& contact = data_->contact[c];
    for (const int pad : pad_bodies_) {
      if (model_->geom_bodyid[contact.geom1] == pad || model_->geom_bodyid[contact.geom2] == pad) return true;
    }
  }
  return false;
}

bool SimWorld::in_free_space(double target_z) const {
  const double transit = transit_height();
  return hand_reference_[2] >= transit && target_z >= transit && !pads_touch_anything();
}

void SimWorld::place_hand() {
  for (std::size_t k = 0; k < hand_servos_.size(); ++k) {
    data_->qpos[hand_servos_[k].joint_qpos] = hand_reference_[k];
    data_->qvel[hand_servos_[k].joint_dof] = 0.0;
  }
  for (std::size_t k = 0; k < pad_servos_.size(); ++k) {
    data_->qpos[pad_servos_[k].joint_qpos] = pad_reference_[k];
    data_->qvel[pad_servos_[k].joint_dof] = 0.0;
  }
  hand_reference_velocity_ = {};
  mj_forward(model_.get(), data_.get());
}

void SimWorld::move_hand(Vec3 target, double yaw, double speed) {
  if (in_free_space(target.z)) {
    hand_reference_ = {target.x, target.y, target.z, yaw};
    place_hand();
    return;
  }
  const std::array<double, 4> start = hand_reference_;
  const std::array<double, 4> delta = {target.x - start[0], target.y - start[1], target.z - start[2], yaw - start[3]};
  const MotionProfile linear(std::sqrt(square(delta[0]) + square(delta[1]) + square(delta[2])), speed,
                             params_.hand_acceleration);
  const MotionProfile turn(std::abs(delta[3]), params_.yaw_speed, params_.yaw_acceleration);
  // One progress for every axis keeps the path a straight line; the slower axis sets the pace.
  const MotionProfile& pace = linear.duration() >= turn.duration() ? linear : turn;
  const double dt = model_->opt.timestep;
  const auto ticks = static_cast<long>(std::ceil(pace.duration() / dt));
  for (long k = 1; k <= ticks; ++k) {
    const Progress p = pace.at(static_cast<double>(k) * dt);
    for (std::size_t a = 0; a < 4; ++a) {
      hand_reference_[a] = start[a] + p.fraction * delta[a];
      hand_reference_velocity_[a] = p.rate * delta[a];
    }
    step();
  }
  hand_reference_ = {target.x, target.y, target.z, yaw};
  hand_reference_velocity_ = {};
  settle_hand();
}

void SimWorld::settle_hand() {
  const double dt = model_->opt.timestep;
  for (double waited = 0.0; waited < kArrivalTimeout; waited += dt) {
    bool arrived = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const Servo& s = hand_servos_[a];
      arrived = arrived && std::abs(data_->qpos[s.joint_qpos] - hand_reference_[a]) < kArrivedDistance &&
                std::abs(data_->qvel[s.joint_dof]) < kArrivedSpeed;
    }
    if (arrived) return;
    step();
  }
}

void SimWorld::ramp_pads(double target_opening) {
  const double offset = 0.5 * target_opening + 0.5 * gripper_.pad_thickness;
  const std::array<double, 2> target = {-offset, offset};
  hand_reference_velocity_ = {};  // the hand holds still while the jaw works
  if (in_free_space(hand_reference_[2])) {
    pad_reference_ = target;
    place_hand();
    return;
  }
  const double stride = params_.jaw_speed * model_->opt.timestep;
  // A pad whose reference has run further ahead than the servo's saturation distance presses
  // with the force limit, and would keep pressing with it however far the reference runs on.
  const double saturation = params_.jaw_force_limit / params_.pad_stiffness;
  const auto blocked = [&](std::size_t k) {
    const Servo& s = pad_servos_[k];
    return std::abs(pad_reference_[k] - data_->qpos[s.joint_qpos]) > saturation &&
           std::abs(data_->qvel[s.joint_dof]) < kPadStoppedSpeed;
  };
  while (pad_reference_ != target) {
    if (blocked(0) && blocked(1)) {
      pad_reference_ = target;  // the rest of the ramp would change nothing: skip it
      break;
    }
    for (std::size_t k = 0; k < 2; ++k) {
      const double gap = target[k] - pad_reference_[k];
      pad_reference_[k] = std::abs(gap) <= stride ? target[k] : pad_reference_[k] + std::copysign(stride, gap);
    }
    step();
  }
  const double dt = model_->opt.timestep;
  double still = 0.0;
  for (double waited = 0.0; waited < kPadTimeout && still < kPadStoppedTime; waited += dt) {
    step();
    const bool stopped = std::all_of(pad_servos_.begin(), pad_servos_.end(), [&](const Servo& s) {
      return std::abs(data_->qvel[s.joint_dof]) < kPadStoppedSpeed;
    });
    still = stopped ? still + dt : 0.0;
  }
}

void SimWorld::set_opening(double opening) { ramp_pads(std::clamp(opening, 0.0, gripper_.max_opening)); }

void SimWorld::close_jaws() { ramp_pads(0.0); }

void SimWorld::wait(double seconds) {
  const auto ticks = static_cast<long>(std::ceil(seconds / model_->opt.timestep));
  for (long k = 0; k < ticks; ++k) step();
}

void SimWorld::set_hand_pose(Vec3 position, double yaw) {
  hand_reference_ = {position.x, position.y, position.z, yaw};
  for (std::size_t k = 0; k < pad_servos_.size(); ++k) pad_reference_[k] = data_->qpos[pad_servos_[k].joint_qpos];
  place_hand();
}

void SimWorld::drive_hand(Vec3 target, double yaw, double duration) {
  if (!(duration > 0.0)) return;
  const double dt = model_->opt.timestep;
  const std::array<double, 4> start = hand_reference_;
  const std::array<double, 4> end = {target.x, target.y, target.z, yaw};
  // Steps that would end within a rounding error of the duration's end belong to this call.
  const double available = undriven_time_ + duration + 1e-9 * dt;
  const auto ticks = static_cast<long>(std::floor(available / dt));
  for (std::size_t a = 0; a < 4; ++a) hand_reference_velocity_[a] = (end[a] - start[a]) / duration;
  for (long k = 1; k <= ticks; ++k) {
    const double fraction = std::min(1.0, (static_cast<double>(k) * dt - undriven_time_) / duration);
    for (std::size_t a = 0; a < 4; ++a) hand_reference_[a] = start[a] + fraction * (end[a] - start[a]);
    step();
  }
  undriven_time_ = std::max(0.0, undriven_time_ + duration - static_cast<double>(ticks) * dt);
  hand_reference_ = end;
}

double SimWorld::transit_height() const {
  double top = 0.0;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].parked) continue;
    for (const Vec3& v : object_vertices(i)) top = std::max(top, v.z);
  }
  return top + params_.transit_clearance;
}

double SimWorld::time() const { return data_->time; }

}  // namespace pushmog::sim
