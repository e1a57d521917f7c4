// Reads the JSON part of an image request. The scene fields go through the scene request's own
// reader, so that they are checked in the same words; `calibration` and `perception` are read
// here, into the same list of problems.
#include "pushmog/api/perception_request.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "field_reader.hpp"
#include "problems.hpp"
#include "pushmog/api/json_text.hpp"
#include "scene_reader.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::json;
using detail::child;
using detail::format_number;
using detail::Problems;

constexpr std::int64_t kMaxPixels = 1'000'000;  // focal lengths and principal points, pixels
constexpr double kRotationTolerance = 1e-6;
constexpr std::int64_t kMaxMarkerId = 999;  // the largest predefined ArUco dictionary has 1000
constexpr std::size_t kMaxDictionaryName = 64;

class PerceptionReader : detail::FieldReader {
 public:
  PerceptionReader(const Limits& limits, Problems& problems) : FieldReader(limits, problems) {}

  void read(const Json& request, PerceptionRequest& result) {
    const planner::Workspace& workspace = result.scene.scene.workspace;
    // An unusable workspace is reported by the scene reader already; no markers go around it.
    if (workspace.max.x > workspace.min.x && workspace.max.y > workspace.min.y) {
      result.calibration.markers = perception::default_marker_layout(workspace);
    }
    result.options.region = workspace;
    result.options.max_objects = std::min(result.options.max_objects, limits().max_objects);
    if (const Json* value = member(request, "calibration")) read_calibration(*value, result.calibration);
    if (const Json* value = member(request, "perception")) read_options(*value, result.options);
  }

 private:
  void read_calibration(const Json& value, perception::CalibrationInput& calibration) {
    const std::string pointer = "/calibration";
    if (!expect_object(value, pointer)) return;
    reject_unknown(value, pointer, {"markers", "image_to_table", "intrinsics", "table_pose"});
    if (const Json* field = member(value, "image_to_table")) {
      calibration.image_to_table = homography(*field, child(pointer, "image_to_table"));
    }
    if (const Json* field = member(value, "intrinsics")) {
      calibration.intrinsics = intrinsics(*field, child(pointer, "intrinsics"));
    }
    const Json* pose = member(value, "table_pose");
    if (pose != nullptr) calibration.table_pose = table_pose(*pose, child(pointer, "table_pose"));
    if (pose != nullptr && member(value, "image_to_table") != nullptr) {
      problems().add(child(pointer, "table_pose"), "give image_to_table or table_pose, not both");
    } else if (pose != nullptr && member(value, "intrinsics") == nullptr) {
      problems().add(child(pointer, "table_pose"), "needs intrinsics: a pose alone does not say how pixels map");
    }
    if (const Json* field = member(value, "markers")) {
      if (pose != nullptr || member(value, "image_to_table") != nullptr) {
        problems().add(child(pointer, "markers"),
                       "not used when image_to_table or table_pose is given: leave it out, or leave those out");
      } else {
        read_markers(*field, child(pointer, "markers"), calibration.markers);
      }
    }
  }

  // What is not given stays as default_marker_layout(workspace) has it.
  void read_markers(const Json& value, const std::string& pointer, perception::MarkerLayout& layout) {
    if (!expect_object(value, pointer)) return;
    reject_unknown(value, pointer, {"dictionary", "size", "placements"});
    if (const Json* field = member(value, "dictionary")) {
      const std::string field_pointer = child(pointer, "dictionary");
      if (!field->is_string() || field->get_ref<const std::string&>().empty() ||
          field->get_ref<const std::string&>().size() > kMaxDictionaryName) {
        problems().add(field_pointer, "must be the name of an ArUco dictionary, such as \"4X4_50\"");
      } else {
        layout.dictionary = field->get<std::string>();
      }
    }
    if (const Json* field = member(value, "size")) {
      if (const auto size = positive_length(*field, child(pointer, "size"))) layout.size = *size;
    }
    if (const Json* field = member(value, "placements")) read_placements(*field, child(pointer, "placements"), layout);
  }

  void read_placements(const Json& value, const std::string& pointer, perception::MarkerLayout& layout) {
    if (!value.is_array() || value.empty()) {
      problems().add(pointer, "must be a non-empty array of {id, centre}");
      return;
    }
    if (value.size() > static_cast<std::size_t>(kMaxMarkerId) + 1) {
      problems().add(pointer, "too many markers (" + std::to_string(value.size()) + ", limit " +
                                  std::to_string(kMaxMarkerId + 1) + ")");
      return;
    }
    layout.markers.clear();
    std::unordered_map<std::int64_t, std::size_t> first_with_id;
    for (std::size_t k = 0; k < value.size(); ++k) {
      const std::string placement_pointer = child(pointer, k);
      const Json& placement = value[k];
      if (!expect_object(placement, placement_pointer)) continue;
      reject_unknown(placement, placement_pointer, {"id", "centre"});
      std::optional<std::int64_t> id;
      if (const Json* field = required(placement, placement_pointer, "id")) {
        id = integer(*field, child(placement_pointer, "id"), 0, kMaxMarkerId);
      }
      if (id) {
        const auto [first, inserted] = first_with_id.emplace(*id, k);
        if (!inserted) {
          problems().add(child(placement_pointer, "id"), "duplicate marker id " + std::to_string(*id) + " (first at " +
                                                             child(pointer, first->second) + ")");
        }
      }
      std::optional<planner::Vec2> centre;
      if (const Json* field = required(placement, placement_pointer, "centre")) {
        centre = point(*field, child(placement_pointer, "centre"));
      }
      if (id && centre) layout.markers.push_back({static_cast<int>(*id), *centre});
    }
  }

  std::optional<planner::Matrix3> matrix(const Json& value, const std::string& pointer) {
    if (!value.is_array() || value.size() != 3) {
      problems().add(pointer, "must be a 3x3 matrix: 3 rows of 3 numbers");
      return std::nullopt;
    }
    planner::Matrix3 m{};
    bool valid = true;
    for (std::size_t r = 0; r < 3; ++r) {
      const auto row = numbers(value[r], child(pointer, r), 3, "a row of 3 numbers",
                               [this](const Json& v, const std::string& p) { return number(v, p); });
      valid = valid && row.has_value();
      if (row) std::copy(row->begin(), row->end(), m.begin() + static_cast<std::ptrdiff_t>(3 * r));
    }
    if (!valid) return std::nullopt;
    return m;
  }

  std::optional<planner::Matrix3> homography(const Json& value, const std::string& pointer) {
    const std::optional<planner::Matrix3> h = matrix(value, pointer);
    if (!h) return std::nullopt;
    try {
      planner::inverse(*h);
    } catch (const std::invalid_argument&) {
      problems().add(pointer, "is singular: it does not map the image onto the table plane");
      return std::nullopt;
    }
    return h;
  }

  std::optional<double> pixels(const Json& value, const std::string& pointer, bool positive) {
    const std::optional<double> x = number(value, pointer);
    if (!x) return std::nullopt;
    const auto max = static_cast<double>(kMaxPixels);
    const bool in_range = positive ? *x > 0 && *x <= max : std::abs(*x) <= max;
    if (!in_range) {
      const std::string bound = std::to_string(kMaxPixels);
      problems().add(pointer, positive ? "must be a positive number of at most " + bound + " (pixels)"
                                       : "must be between -" + bound + " and " + bound + " (pixels)");
      return std::nullopt;
    }
    return x;
  }

  std::optional<planner::Intrinsics> intrinsics(const Json& value, const std::string& pointer) {
    if (!expect_object(value, pointer)) return std::nullopt;
    reject_unknown(value, pointer, {"fx", "fy", "cx", "cy"});
    std::array<std::optional<double>, 4> read;
    constexpr std::array<std::string_view, 4> kNames{"fx", "fy", "cx", "cy"};
    for (std::size_t k = 0; k < kNames.size(); ++k) {
      if (const Json* field = required(value, pointer, kNames[k])) {
        read[k] = pixels(*field, child(pointer, kNames[k]), k < 2);
      }
    }
    for (const auto& x : read) {
      if (!x) return std::nullopt;
    }
    return planner::Intrinsics{*read[0], *read[1], *read[2], *read[3]};
  }

  std::optional<planner::CameraPose> table_pose(const Json& value, const std::string& pointer) {
    if (!expect_object(value, pointer)) return std::nullopt;
    reject_unknown(value, pointer, {"rotation", "translation"});
    std::optional<planner::Matrix3> rotation;
    if (const Json* field = required(value, pointer, "rotation")) {
      rotation = matrix(*field, child(pointer, "rotation"));
      if (rotation && !is_rotation(*rotation)) {
        problems().add(child(pointer, "rotation"), "must be a rotation matrix (orthonormal, determinant +1)");
        rotation.reset();
      }
    }
    std::optional<std::vector<double>> translation;
    if (const Json* field = required(value, pointer, "translation")) {
      translation = numbers(*field, child(pointer, "translation"), 3, "an [x, y, z] triple (metres)",
                            [this](const Json& v, const std::string& p) { return coordinate(v, p); });
    }
    if (!rotation || !translation) return std::nullopt;
    return planner::CameraPose{*rotation, {(*translation)[0], (*translation)[1], (*translation)[2]}};
  }

  static bool is_rotation(const planner::Matrix3& r) {
    const planner::Matrix3 product = planner::multiply(r, planner::transpose(r));
    for (std::size_t k = 0; k < 9; ++k) {
      const double identity = k % 4 == 0 ? 1.0 : 0.0;
      if (std::abs(product[k] - identity) > kRotationTolerance) return false;
    }
    const double determinant = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                               r[2] * (r[3] * r[7] - r[4] * r[6]);
    return determinant > 0;
  }

  std::optional<std::int64_t> integer(const Json& value, const std::string& pointer, std::int64_t min,
                                      std::int64_t max) {
    // Text gives non-negative integers as unsigned; a value built in code may hold a signed one.
    const bool in_range = value.is_number_integer() &&
                          (value.is_number_unsigned() ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(max)
                                                      : value.get<std::int64_t>() <= max) &&
                          value.get<std::int64_t>() >= min;
    if (!in_range) {
      problems().add(pointer, "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
      return std::nullopt;
    }
    return value.get<std::int64_t>();
  }

  // A number in (0, max].
  std::optional<double> bounded_positive(const Json& value, const std::string& pointer, double max,
                                         std::string_view unit) {
    const std::optional<double> x = number(value, pointer);
    if (x && (*x <= 0 || *x > max)) {
      problems().add(pointer, "must be a number in (0, " + format_number(max) + "] (" + std::string(unit) + ")");
      return std::nullopt;
    }
    return x;
  }

  void read_options(const Json& value, perception::PerceptionOptions& options) {
    const std::string pointer = "/perception";
    if (!expect_object(value, pointer)) return;
    reject_unknown(value, pointer, {"depth_scale", "default_height", "min_area", "max_objects"});
    if (const Json* field = member(value, "depth_scale")) {
      if (const auto x = bounded_positive(*field, child(pointer, "depth_scale"), 1.0, "metres per depth unit")) {
        options.depth_scale = *x;
      }
    }
    if (const Json* field = member(value, "default_height")) {
      if (const auto x = positive_length(*field, child(pointer, "default_height"))) options.default_height = *x;
    }
    if (const Json* field = member(value, "min_area")) {
      if (const auto x = bounded_positive(*field, child(pointer, "min_area"), 1.0, "square metres")) {
        options.min_area = *x;
      }
    }
    if (const Json* field = member(value, "max_objects")) {
      const auto max = static_cast<std::int64_t>(limits().max_objects);
      if (const auto n = integer(*field, child(pointer, "max_objects"), 1, max)) {
        options.max_objects = static_cast<std::size_t>(*n);
      }
    }
  }
};

}  // namespace

PerceptionRequest parse_perception_request(const Json& request, const Limits& limits) {
  Problems problems(limits.max_problems);
  PerceptionRequest result;
  result.scene = detail::read_scene_request(request, limits, problems, {"calibration", "perception"},
                                            detail::ObjectSource::image);
  PerceptionReader(limits, problems).read(request, result);
  problems.throw_if_any();
  return result;
}

PerceptionRequest parse_perception_request_text(std::string_view text, const Limits& limits) {
  return parse_perception_request(parse_json_text(text, limits), limits);
}

}  // namespace pushmog::api
