// Reads a plan request field by field, collecting every problem with the JSON pointer of the
// field it is about, so that a client fixes its request in one round trip. The planner checks
// the scene again (build_scene, PlanOptions::validate); its findings are mapped to pointers
// too, but the api checks first so that the common mistakes get messages written for clients.
#include "pushmog/api/scene_request.hpp"

#include <algorithm>
#include <chrono>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "option_fields.hpp"
#include "problems.hpp"
#include "pushmog/api/errors.hpp"
#include "pushmog/api/json_text.hpp"
#include "pushmog/planner/geometry.hpp"
#include "scene_reader.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::json;
using detail::child;
using detail::Problems;
using planner::Vec2;

// Shortest text that reads back as the same double.
std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// One object that passed the api's own checks, remembered with its index in the request.
struct ReadObject {
  std::size_t index;
  planner::ObjectSpec spec;
  planner::ConvexPolygon polygon;
};

class RequestReader {
 public:
  RequestReader(const Limits& limits, Problems& problems) : limits_(limits), problems_(problems) {}

  SceneRequest read(const Json& request, std::initializer_list<std::string_view> extra_fields) {
    if (!request.is_object()) {
      problems_.add("", "must be an object");
      problems_.throw_if_any();
    }
    reject_unknown(request, "", {"objects", "gripper", "workspace", "bin", "policy", "options", "deadline_ms"},
                   extra_fields);
    SceneRequest result;
    const std::optional<std::vector<ReadObject>> objects = read_objects(request);
    // Objects in the request, valid or not (set only when `objects` is a usable array).
    const std::size_t object_count = objects ? member(request, "objects")->size() : 0;
    planner::Workspace workspace;
    const bool workspace_valid = read_workspace(request, workspace);
    planner::Vec2 bin = planner::Scene{}.bin;
    if (const Json* value = member(request, "bin")) read_bin(*value, bin);
    if (const Json* value = member(request, "policy")) read_policy(*value, result.options.policy);

    const std::size_t problems_before_parameters = problems_.count();
    if (const Json* value = member(request, "gripper")) read_gripper(*value, result.options.gripper);
    if (const Json* value = member(request, "options")) {
      read_options(*value, result.options, result.predicted_scenes);
    }
    if (result.predicted_scenes && object_count > limits_.max_objects_with_predicted_scenes) {
      problems_.add("/options/predicted_scenes",
                    "only for scenes of at most " +
                        std::to_string(limits_.max_objects_with_predicted_scenes) + " objects");
    }
    // The planner's own rules run only on parameters that passed the api's, so that one
    // mistake is not reported twice.
    if (problems_.count() == problems_before_parameters) check_with_planner(result.options);
    if (const Json* value = member(request, "deadline_ms")) result.deadline = read_deadline(*value);

    if (objects && workspace_valid) {
      const bool workspace_given = member(request, "workspace") != nullptr;
      result.scene = build(*objects, object_count, workspace, workspace_given, bin);
    }
    return result;
  }

 private:
  static const Json* member(const Json& object, std::string_view name) {
    const auto found = object.find(name);
    return found == object.end() ? nullptr : &*found;
  }

  void reject_unknown(const Json& object, const std::string& pointer,
                      std::initializer_list<std::string_view> known,
                      std::initializer_list<std::string_view> also_known = {}) {
    for (const auto& [key, value] : object.items()) {
      bool is_known = false;
      for (const std::string_view name : known) is_known = is_known || key == name;
      for (const std::string_view name : also_known) is_known = is_known || key == name;
      if (!is_known) problems_.add(child(pointer, key), "unknown field");
    }
  }

  bool expect_object(const Json& value, const std::string& pointer) {
    if (value.is_object()) return true;
    problems_.add(pointer, "must be an object");
    return false;
  }

  std::optional<double> number(const Json& value, const std::string& pointer) {
    if (!value.is_number()) {
      problems_.add(pointer, "must be a number");
      return std::nullopt;
    }
    const double number = value.get<double>();
    if (!std::isfinite(number)) {
      // JSON text cannot carry one (the parser refuses 1e400), but a value built in code can.
      problems_.add(pointer, "not a finite number");
      return std::nullopt;
    }
    return number;
  }

  std::optional<double> coordinate(const Json& value, const std::string& pointer) {
    const std::optional<double> x = number(value, pointer);
    if (x && std::abs(*x) > limits_.max_abs_coordinate) {
      const std::string bound = format_number(limits_.max_abs_coordinate);
      problems_.add(pointer, "must be between -" + bound + " and " + bound + " (metres)");
      return std::nullopt;
    }
    return x;
  }

  std::optional<Vec2> point(const Json& value, const std::string& pointer) {
    if (!value.is_array() || value.size() != 2) {
      problems_.add(pointer, "must be an [x, y] pair");
      return std::nullopt;
    }
    const std::optional<double> x = coordinate(value[0], child(pointer, 0));
    const std::optional<double> y = coordinate(value[1], child(pointer, 1));
    if (!x || !y) return std::nullopt;
    return Vec2{*x, *y};
  }

  std::optional<double> positive_length(const Json& value, const std::string& pointer) {
    const std::optional<double> length = number(value, pointer);
    if (!length) return std::nullopt;
    if (*length <= 0) {
      problems_.add(pointer, "must be a positive number (metres)");
      return std::nullopt;
    }
    if (*length > limits_.max_abs_coordinate) {
      problems_.add(pointer, "must be at most " + format_number(limits_.max_abs_coordinate) + " (metres)");
      return std::nullopt;
    }
    return length;
  }

  std::optional<std::vector<ReadObject>> read_objects(const Json& request) {
    const Json* objects = member(request, "objects");
    if (objects == nullptr) {
      problems_.add("/objects", "required field missing");
      return std::nullopt;
    }
    if (!objects->is_array()) {
      problems_.add("/objects", "must be an array");
      return std::nullopt;
    }
    if (objects->size() > limits_.max_objects) {
      problems_.add("/objects", "too many objects (" + std::to_string(objects->size()) +
                                    ", limit " + std::to_string(limits_.max_objects) + ")");
      return std::nullopt;
    }
    std::vector<ReadObject> read;
    read.reserve(objects->size());
    for (std::size_t i = 0; i < objects->size(); ++i) {
      if (std::optional<ReadObject> object = read_object((*objects)[i], i)) {
        read.push_back(*std::move(object));
      }
    }
    return read;
  }

  std::optional<ReadObject> read_object(const Json& value, std::size_t index) {
    const std::string pointer = child("/objects", index);
    if (!expect_object(value, pointer)) return std::nullopt;
    reject_unknown(value, pointer, {"id", "polygon", "height"});
    std::optional<std::string> id = read_id(value, pointer);
    if (id && !register_id(*id, pointer, index)) id.reset();
    std::optional<std::vector<Vec2>> points;
    std::optional<planner::ConvexPolygon> polygon;
    if (const Json* polygon_field = required(value, pointer, "polygon")) {
      points = read_points(*polygon_field, child(pointer, "polygon"));
      if (points) polygon = convex_polygon(*points, child(pointer, "polygon"));
    }
    std::optional<double> height;
    if (const Json* height_field = required(value, pointer, "height")) {
      height = positive_length(*height_field, child(pointer, "height"));
    }
    if (!id || !polygon || !height) return std::nullopt;
    return ReadObject{index, {*std::move(id), *std::move(points), *height}, *std::move(polygon)};
  }

  // False (and a problem) when an earlier object has the same id.
  bool register_id(const std::string& id, const std::string& pointer, std::size_t index) {
    const auto [first, inserted] = first_with_id_.emplace(id, index);
    if (!inserted) {
      problems_.add(child(pointer, "id"), "duplicate id \"" + id + "\" (first at " +
                                              child("/objects", first->second) + ")");
    }
    return inserted;
  }

  const Json* required(const Json& object, const std::string& pointer, std::string_view name) {
    const Json* value = member(object, name);
    if (value == nullptr) problems_.add(child(pointer, name), "required field missing");
    return value;
  }

  std::optional<std::string> read_id(const Json& object, const std::string& pointer) {
    const Json* id = required(object, pointer, "id");
    if (id == nullptr) return std::nullopt;
    const std::string id_pointer = child(pointer, "id");
    if (!id->is_string()) {
      problems_.add(id_pointer, "must be a string");
      return std::nullopt;
    }
    const auto& text = id->get_ref<const std::string&>();
    if (text.empty()) {
      problems_.add(id_pointer, "must not be empty");
      return std::nullopt;
    }
    if (text.size() > limits_.max_id_length) {
      problems_.add(id_pointer, "longer than " + std::to_string(limits_.max_id_length) + " bytes");
      return std::nullopt;
    }
    return text;
  }

  std::optional<std::vector<Vec2>> read_points(const Json& polygon, const std::string& pointer) {
    if (!polygon.is_array()) {
      problems_.add(pointer, "must be an array");
      return std::nullopt;
    }
    if (polygon.size() < 3) {
      problems_.add(pointer, "fewer than 3 vertices (" + std::to_string(polygon.size()) + ")");
      return std::nullopt;
    }
    if (polygon.size() > limits_.max_vertices) {
      problems_.add(pointer, "too many vertices (" + std::to_string(polygon.size()) + ", limit " +
                                 std::to_string(limits_.max_vertices) + ")");
      return std::nullopt;
    }
    std::vector<Vec2> points;
    points.reserve(polygon.size());
    bool all_valid = true;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const std::optional<Vec2> p = point(polygon[k], child(pointer, k));
      all_valid = all_valid && p.has_value();
      if (p) points.push_back(*p);
    }
    if (!all_valid) return std::nullopt;
    return points;
  }

  std::optional<planner::ConvexPolygon> convex_polygon(const std::vector<Vec2>& points,
                                                       const std::string& pointer) {
    try {
      return planner::ConvexPolygon::from_points(points);
    } catch (const planner::InvalidPolygon& invalid) {
      problems_.add(pointer, invalid.what());
      return std::nullopt;
    }
  }

  void read_gripper(const Json& value, planner::Gripper& gripper) {
    const std::string pointer = "/gripper";
    if (!expect_object(value, pointer)) return;
    reject_unknown(value, pointer, {"max_opening", "pad_width", "pad_thickness", "push_opening_fraction"});
    const auto length = [&](std::string_view name, double& target) {
      if (const Json* field = member(value, name)) {
        if (const auto read = positive_length(*field, child(pointer, name))) target = *read;
      }
    };
    length("max_opening", gripper.max_opening);
    length("pad_width", gripper.pad_width);
    length("pad_thickness", gripper.pad_thickness);
    if (const Json* field = member(value, "push_opening_fraction")) {
      const std::string field_pointer = child(pointer, "push_opening_fraction");
      const std::optional<double> fraction = number(*field, field_pointer);
      if (fraction && (*fraction <= 0 || *fraction > 1)) {
        problems_.add(field_pointer, "must be a number in (0, 1]");
      } else if (fraction) {
        gripper.push_opening_fraction = *fraction;
      }
    }
  }

  // False when the workspace is unusable, so that nothing is checked against it.
  bool read_workspace(const Json& request, planner::Workspace& workspace) {
    const Json* value = member(request, "workspace");
    if (value == nullptr) return true;
    const std::string pointer = "/workspace";
    if (!expect_object(*value, pointer)) return false;
    reject_unknown(*value, pointer, {"min", "max"});
    bool valid = true;
    const auto corner = [&](std::string_view name, Vec2& target) {
      if (const Json* field = member(*value, name)) {
        const std::optional<Vec2> p = point(*field, child(pointer, name));
        valid = valid && p.has_value();
        if (p) target = *p;
      }
    };
    corner("min", workspace.min);
    corner("max", workspace.max);
    if (!valid) return false;
    if (workspace.max.x <= workspace.min.x) {
      problems_.add("/workspace/max/0", "must be greater than min x (" + format_number(workspace.min.x) + ")");
      valid = false;
    }
    if (workspace.max.y <= workspace.min.y) {
      problems_.add("/workspace/max/1", "must be greater than min y (" + format_number(workspace.min.y) + ")");
      valid = false;
    }
    return valid;
  }

  void read_bin(const Json& value, Vec2& bin) {
    const std::string pointer = "/bin";
    if (!expect_object(value, pointer)) return;
    reject_unknown(value, pointer, {"position"});
    if (const Json* position = member(value, "position")) {
      if (const std::optional<Vec2> p = point(*position, child(pointer, "position"))) bin = *p;
    }
  }

  std::optional<std::chrono::milliseconds> read_deadline(const Json& value) {
    const std::int64_t max = limits_.max_deadline_ms;
    // Text gives non-negative integers as unsigned; a value built in code may hold a signed one.
    const bool in_range =
        value.is_number_integer() &&
        (value.is_number_unsigned() ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(max)
                                    : value.get<std::int64_t>() <= max) &&
        value.get<std::int64_t>() >= 1;
    if (!in_range) {
      problems_.add("/deadline_ms", "must be an integer in [1, " + std::to_string(max) + "] (milliseconds)");
      return std::nullopt;
    }
    return std::chrono::milliseconds(value.get<std::int64_t>());
  }

  void read_policy(const Json& value, planner::Policy& policy) {
    if (!value.is_string()) {
      problems_.add("/policy", "must be a string");
      return;
    }
    const std::optional<planner::Policy> read =
        planner::policy_from_string(value.get_ref<const std::string&>());
    if (read) {
      policy = *read;
    } else {
      problems_.add("/policy", "must be one of \"sog\", \"mog\", \"push-mog\"");
    }
  }

  void read_options(const Json& value, planner::PlanOptions& options, bool& predicted_scenes) {
    const std::string pointer = "/options";
    if (!expect_object(value, pointer)) return;
    for (const auto& [key, field] : value.items()) {
      const std::string field_pointer = child(pointer, key);
      if (key == "seed") {
        read_seed(field, field_pointer, options.seed);
      } else if (key == "linkage") {
        read_linkage(field, field_pointer, options.clustering.linkage);
      } else if (key == "predicted_scenes") {
        if (field.is_boolean()) {
          predicted_scenes = field.get<bool>();
        } else {
          problems_.add(field_pointer, "must be a boolean");
        }
      } else if (!read_table_option(key, field, field_pointer, options)) {
        problems_.add(field_pointer, "unknown field");
      }
    }
  }

  void read_seed(const Json& value, const std::string& pointer, std::uint64_t& seed) {
    // Integers up to 2^64 - 1 arrive as unsigned; beyond that nlohmann makes them doubles.
    if (value.is_number_unsigned()) {
      seed = value.get<std::uint64_t>();
    } else {
      problems_.add(pointer, "must be a non-negative integer");
    }
  }

  void read_linkage(const Json& value, const std::string& pointer, planner::Linkage& linkage) {
    if (!value.is_string()) {
      problems_.add(pointer, "must be a string");
      return;
    }
    const std::optional<planner::Linkage> read =
        planner::linkage_from_string(value.get_ref<const std::string&>());
    if (read) {
      linkage = *read;
    } else {
      problems_.add(pointer, "must be one of \"complete\", \"single\"");
    }
  }

  // "[0, 0.1] (metres)": interval notation, brackets for included ends.
  static std::string range_text(const detail::RealOption& option) {
    std::string text = option.min_inclusive ? "[" : "(";
    text.append(format_number(option.min)).append(", ").append(format_number(option.max));
    text.append(option.max_inclusive ? "] (" : ") (").append(option.unit).append(")");
    return text;
  }

  // False when `key` is not one of the table's options.
  bool read_table_option(const std::string& key, const Json& value, const std::string& pointer,
                         planner::PlanOptions& options) {
    for (const detail::RealOption& option : detail::kRealOptions) {
      if (key != option.name) continue;
      const std::string expected = "must be a number in " + range_text(option);
      if (!value.is_number()) {
        problems_.add(pointer, expected);
        return true;
      }
      const std::optional<double> read = number(value, pointer);
      if (!read) return true;
      const bool above_min = option.min_inclusive ? *read >= option.min : *read > option.min;
      const bool below_max = option.max_inclusive ? *read <= option.max : *read < option.max;
      if (above_min && below_max) {
        option.field(options) = *read;
      } else {
        problems_.add(pointer, expected);
      }
      return true;
    }
    for (const detail::IntegerOption& option : detail::kIntegerOptions) {
      if (key != option.name) continue;
      const bool in_range =
          value.is_number_integer() &&
          (value.is_number_unsigned() ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(option.max)
                                      : value.get<std::int64_t>() <= option.max) &&
          value.get<std::int64_t>() >= option.min;
      if (in_range) {
        option.field(options) = static_cast<int>(value.get<std::int64_t>());
      } else {
        problems_.add(pointer, "must be an integer in [" + std::to_string(option.min) + ", " +
                                   std::to_string(option.max) + "]");
      }
      return true;
    }
    return false;
  }

  // The planner's own rules, for whatever relation between parameters the api does not know
  // (the centroid margin must fit the push opening).
  void check_with_planner(const planner::PlanOptions& options) {
    try {
      options.validate();
    } catch (const std::invalid_argument& invalid) {
      add_planner_message(invalid.what());
    }
  }

  // The planner names a field as "options.cut_height: rule" or "gripper.pad_width: rule";
  // its request fields have the same names, so the dotted path is the pointer.
  void add_planner_message(const std::string& text) {
    const auto colon = text.find(": ");
    const std::string path = colon == std::string::npos ? "" : text.substr(0, colon);
    const bool is_path = !path.empty() && path.find_first_not_of("abcdefghijklmnopqrstuvwxyz_.") ==
                                              std::string::npos;
    if (!is_path) {
      problems_.add("", text);
      return;
    }
    std::string pointer = "/" + path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    problems_.add(pointer, text.substr(colon + 2));
  }

  // Overlaps are checked by the planner once every object is valid on its own: its messages
  // then name the other object by its index in the request.
  planner::Scene build(const std::vector<ReadObject>& objects, std::size_t request_objects,
                       const planner::Workspace& workspace, bool workspace_given, Vec2 bin) {
    bool all_inside = true;
    for (const ReadObject& object : objects) {
      if (!planner::inside_box(object.polygon, workspace.min, workspace.max)) {
        problems_.add(child(child("/objects", object.index), "polygon"),
                      outside_message(workspace, workspace_given));
        all_inside = false;
      }
    }
    if (!all_inside || objects.size() != request_objects) return {};
    std::vector<planner::ObjectSpec> specs;
    specs.reserve(objects.size());
    for (const ReadObject& object : objects) specs.push_back(object.spec);
    try {
      return planner::build_scene(specs, workspace, bin, limits_.max_problems);
    } catch (const planner::InvalidScene& invalid) {
      for (const planner::SceneDefect& defect : invalid.defects()) {
        problems_.add(defect_pointer(defect), defect.message);
      }
    }
    return {};
  }

  static std::string outside_message(const planner::Workspace& workspace, bool workspace_given) {
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + std::string + ... here.
    const auto append_point = [](std::string& text, Vec2 p) {
      text.append("[").append(format_number(p.x)).append(", ").append(format_number(p.y)).append("]");
    };
    std::string text = "outside the workspace ";
    append_point(text, workspace.min);
    text += "..";
    append_point(text, workspace.max);
    if (!workspace_given) text += " (the default; send \"workspace\" to change it)";
    return text;
  }

  static std::string defect_pointer(const planner::SceneDefect& defect) {
    const std::string object =
        defect.object_index >= 0 ? child("/objects", static_cast<std::size_t>(defect.object_index)) : "";
    return defect.field.empty() ? object : object + "/" + defect.field;
  }

  const Limits& limits_;
  Problems& problems_;
  std::unordered_map<std::string, std::size_t> first_with_id_;
};

}  // namespace

namespace detail {

SceneRequest read_scene_request(const Json& request, const Limits& limits, Problems& problems,
                                std::initializer_list<std::string_view> extra_fields) {
  return RequestReader(limits, problems).read(request, extra_fields);
}

}  // namespace detail

SceneRequest parse_scene_request(const Json& request, const Limits& limits) {
  Problems problems(limits.max_problems);
  SceneRequest result = detail::read_scene_request(request, limits, problems);
  problems.throw_if_any();
  return result;
}

SceneRequest parse_scene_request_text(std::string_view text, const Limits& limits) {
  return parse_scene_request(parse_json_text(text, limits), limits);
}

}  // namespace pushmog::api
