#include "pushmog/cell/cell_config.hpp"

#include "pushmog/api/errors.hpp"
#include "pushmog/api/policy_names.hpp"
#include "pushmog/cell/planning_request.hpp"
#include "pushmog/client/client_options.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace pushmog::cell {

namespace {

using nlohmann::json;

std::string join(const std::vector<std::string>& problems) {
  std::string out = "bad cell configuration:";
  for (const std::string& p : problems) out += "\n  " + p;
  return out;
}

// One object of the file: reads the keys it knows, remembers them, and at the end names every
// key it did not know, so that a misspelt key is an error rather than a silent default.
class Section {
 public:
  Section(const json* node, std::string pointer, std::vector<std::string>& problems)
      : node_(node), pointer_(std::move(pointer)), problems_(problems) {
    if (node_ != nullptr && !node_->is_object()) {
      fail("", "must be an object");
      node_ = nullptr;
    }
  }
  ~Section() {
    if (node_ == nullptr) return;
    for (const auto& [key, value] : node_->items()) {
      if (!known_.contains(key)) fail(key, "unknown key");
    }
  }
  Section(const Section&) = delete;
  Section& operator=(const Section&) = delete;

  bool has(const std::string& key) const { return node_ != nullptr && node_->contains(key); }

  Section child(const std::string& key, bool required = false) {
    known_.insert(key);
    if (!has(key)) {
      if (required) require(key);
      return Section(nullptr, pointer_ + "/" + key, problems_);
    }
    return Section(&node_->at(key), pointer_ + "/" + key, problems_);
  }

  void number(const std::string& key, double& out, double lo, double hi) {
    const json* v = value(key);
    if (v == nullptr) return;
    if (!v->is_number() || !std::isfinite(v->get<double>())) return fail(key, "must be a finite number");
    const double x = v->get<double>();
    if (x < lo || x > hi) return fail(key, "must be in [" + text(lo) + ", " + text(hi) + "]");
    out = x;
  }
  template <typename Int>
  void integer(const std::string& key, Int& out, long long lo, long long hi) {
    const json* v = value(key);
    if (v == nullptr) return;
    if (!v->is_number_integer()) return fail(key, "must be an integer");
    const auto x = v->get<long long>();
    if (x < lo || x > hi) return fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = static_cast<Int>(x);
  }
  void seconds(const std::string& key, std::chrono::milliseconds& out, double lo, double hi) {
    double s = std::chrono::duration<double>(out).count();
    const std::size_t before = problems_.size();
    number(key, s, lo, hi);
    if (problems_.size() == before) out = std::chrono::milliseconds(std::llround(s * 1000.0));
  }
  void string(const std::string& key, std::string& out, bool required = false) {
    const json* v = value(key);
    if (v == nullptr) {
      if (required) require(key);
      return;
    }
    if (!v->is_string() || v->get<std::string>().empty()) return fail(key, "must be a non-empty string");
    out = v->get<std::string>();
  }
  void boolean(const std::string& key, bool& out) {
    const json* v = value(key);
    if (v == nullptr) return;
    if (!v->is_boolean()) return fail(key, "must be true or false");
    out = v->get<bool>();
  }
  template <std::size_t N>
  void vector(const std::string& key, std::array<double, N>& out, bool required = false) {
    const json* v = value(key);
    if (v == nullptr) {
      if (required) require(key);
      return;
    }
    if (!v->is_array() || v->size() != N) return fail(key, "must be an array of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) {
      if (!(*v)[i].is_number() || !std::isfinite((*v)[i].get<double>())) {
        return fail(key + "/" + std::to_string(i), "must be a finite number");
      }
      out[i] = (*v)[i].get<double>();
    }
  }
  void point(const std::string& key, planner::Vec2& out, bool required = false) {
    std::array<double, 2> xy{out.x, out.y};
    vector(key, xy, required);
    out = {xy[0], xy[1]};
  }
  template <typename Enum>
  void choice(const std::string& key, Enum& out, std::initializer_list<std::pair<const char*, Enum>> options) {
    const json* v = value(key);
    if (v == nullptr) return;
    std::string names;
    for (const auto& [name, e] : options) {
      if (v->is_string() && v->get<std::string>() == name) {
        out = e;
        return;
      }
      names += std::string(names.empty() ? "" : ", ") + "\"" + name + "\"";
    }
    fail(key, "must be one of " + names);
  }
  const json* raw(const std::string& key) { return value(key); }

  void fail(const std::string& key, const std::string& what) {
    problems_.push_back((key.empty() ? pointer_ : pointer_ + "/" + key) + ": " + what);
  }
  const std::string& pointer() const { return pointer_; }

 private:
  // Inside a section that is itself missing, its own absence is the one problem to report.
  void require(const std::string& key) {
    if (node_ != nullptr) fail(key, "is required");
  }
  const json* value(const std::string& key) {
    known_.insert(key);
    return has(key) ? &node_->at(key) : nullptr;
  }
  static std::string text(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  const json* node_;
  std::string pointer_;
  std::vector<std::string>& problems_;
  std::set<std::string> known_;
};

constexpr double kHour = 3600.0;

void read_planner(Section s, PlannerConfig& c) {
  s.string("url", c.url, true);
  try {
    client::parse_base_url(c.url);
  } catch (const std::invalid_argument& e) {
    s.fail("url", e.what());
  }
  s.choice("input", c.input, {{"image", PlanInput::image}, {"object-map", PlanInput::object_map}});
  s.string("policy", c.policy);
  if (const std::vector<std::string> known = api::policy_names();
      std::find(known.begin(), known.end(), c.policy) == known.end()) {
    s.fail("policy", api::policy_choices());
  }
  if (const json* r = s.raw("request")) {
    if (!r->is_object()) {
      s.fail("request", "must be an object");
    } else {
      for (const char* owned : {"workspace", "bin", "policy", "objects"}) {
        if (r->contains(owned)) s.fail(std::string("request/") + owned, "comes from the table and planner keys");
      }
      c.request = *r;
    }
  }
  s.seconds("connect_timeout_s", c.connect_timeout, 0.001, kHour);
  s.seconds("read_timeout_s", c.read_timeout, 0.001, kHour);
  s.integer("retries", c.retries, 0, 100);
  s.seconds("retry_delay_s", c.retry_delay, 0.0, kHour);
  if (s.has("bearer_token")) {
    std::string token;
    s.string("bearer_token", token);
    c.bearer_token = token;
  }
}

void read_robot(Section s, RobotConfig& c) {
  s.string("host", c.host, true);
  s.integer("rtde_port", c.rtde_port, 1, 65535);
  s.integer("dashboard_port", c.dashboard_port, 1, 65535);
  s.integer("script_port", c.script_port, 1, 65535);
  s.seconds("connect_timeout_s", c.connect_timeout, 0.001, kHour);
}

void read_gripper(Section s, GripperConfig& c) {
  s.string("device", c.device, true);
  s.integer("slave_id", c.slave_id, 1, 247);
  s.integer("speed", c.speed, 0, 255);
  s.integer("force", c.force, 0, 255);
  s.seconds("motion_timeout_s", c.motion_timeout, 0.01, kHour);
  s.seconds("response_timeout_s", c.response_timeout, 0.001, 60.0);
  Section cal = s.child("calibration");
  cal.integer("open_position", c.open_position, 0, 255);
  cal.number("open_opening", c.open_opening, 0.0, 1.0);
  cal.integer("closed_position", c.closed_position, 0, 255);
  cal.number("closed_opening", c.closed_opening, 0.0, 1.0);
  if (!(c.open_position < c.closed_position && c.open_opening > c.closed_opening)) {
    cal.fail("", "open_position < closed_position and open_opening > closed_opening are required");
  }
}

void read_camera(Section s, CameraConfig& c) {
  s.string("source", c.source, true);
  s.integer("retries", c.retries, 0, 100);
  s.seconds("retry_delay_s", c.retry_delay, 0.0, kHour);
}

void read_table(Section s, TableConfig& c) {
  {
    Section w = s.child("workspace", true);
    w.point("min", c.workspace.min, true);
    w.point("max", c.workspace.max, true);
    if (!(c.workspace.min.x < c.workspace.max.x && c.workspace.min.y < c.workspace.max.y)) {
      w.fail("", "min must be below max on both axes");
    }
  }
  s.point("bin", c.bin, true);
  Section t = s.child("to_robot", true);
  t.vector("translation", c.to_robot.translation, true);
  t.vector("rpy", c.to_robot.rpy);
}

void read_heights(Section s, HeightConfig& c) {
  s.number("approach", c.approach, 0.0, 2.0);
  s.number("clearance", c.clearance, 0.0, 1.0);
  s.number("table_clearance", c.table_clearance, 0.0, 0.1);
  s.number("pad_height", c.pad_height, 0.001, 0.5);
  s.number("lift", c.lift, 0.0, 2.0);
  s.number("carry", c.carry, 0.0, 2.0);
  if (c.lift <= c.table_clearance) s.fail("lift", "must be above table_clearance");
}

void read_speeds(Section s, SpeedConfig& c) {
  // The control program's moveL limits (docs/ur-control-program.md).
  s.number("transit", c.transit, 1e-4, 3.0);
  s.number("approach", c.approach, 1e-4, 3.0);
  s.number("push", c.push, 1e-4, 3.0);
  s.number("acceleration", c.acceleration, 1e-4, 150.0);
}

void read_safety(Section s, SafetyConfig& c) {
  {
    Section b = s.child("workspace_box", true);
    b.vector("min", c.box.min, true);
    b.vector("max", c.box.max, true);
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(c.box.min[i] < c.box.max[i])) b.fail("", "min must be below max on every axis");
    }
  }
  s.choice("on_safety_stop", c.on_safety_stop, {{"wait", SafetyStopPolicy::wait}, {"stop", SafetyStopPolicy::stop}});
  s.boolean("auto_unlock", c.auto_unlock);
  s.seconds("operator_timeout_s", c.operator_timeout, 0.0, 24 * kHour);
  s.seconds("poll_interval_s", c.poll_interval, 0.001, 60.0);
}

void read_run(Section s, RunConfig& c) {
  s.integer("max_trips", c.max_trips, 0, 100000);
  s.boolean("reobserve", c.reobserve);
  s.number("match_tolerance", c.match_tolerance, 0.001, 0.1);
  s.number("camera_sigma", c.camera_sigma, 0.0, 0.02);
  s.number("prediction_sigma", c.prediction_sigma, 0.0, 0.02);
  s.number("fusion_gate", c.fusion_gate, 0.5, 10.0);
  s.integer("arm_reconnects", c.arm_reconnects, 0, 100);
  s.seconds("reconnect_delay_s", c.reconnect_delay, 0.0, kHour);
  s.seconds("motion_timeout_margin_s", c.motion_timeout_margin, 0.0, kHour);
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error(join(problems)), problems_(std::move(problems)) {}

CellConfig parse_cell_config(const nlohmann::json& json) {
  std::vector<std::string> problems;
  CellConfig c;
  {
    Section root(&json, "", problems);
    read_planner(root.child("planner", true), c.planner);
    read_robot(root.child("robot", true), c.robot);
    read_gripper(root.child("gripper", true), c.gripper);
    read_camera(root.child("camera", true), c.camera);
    read_table(root.child("table", true), c.table);
    read_heights(root.child("heights"), c.heights);
    {
      Section home = root.child("home", true);
      home.vector("position", c.home.position, true);
      home.number("yaw", c.home.yaw, -7.0, 7.0);
    }
    read_speeds(root.child("speeds"), c.speeds);
    read_safety(root.child("safety", true), c.safety);
    read_run(root.child("run"), c.run);
  }
  if (problems.empty()) {
    // planner.request is checked now the way the service will read it, not at the first plan.
    try {
      perception_request(c);
    } catch (const api::ValidationError& e) {
      for (const api::FieldError& f : e.errors()) problems.push_back("/planner/request" + f.pointer + ": " + f.message);
    }
  }
  if (!problems.empty()) throw ConfigError(std::move(problems));
  return c;
}

CellConfig load_cell_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path.string() + ": cannot be read"});
  try {
    return parse_cell_config(nlohmann::json::parse(in));
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError({path.string() + ": not JSON (" + e.what() + ")"});
  }
}

}  // namespace pushmog::cell
