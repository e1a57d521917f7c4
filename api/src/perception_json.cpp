#include "pushmog/api/perception_json.hpp"

#include <string_view>

#include "pushmog/api/scene_json.hpp"
#include "wire_number.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::ordered_json;
using detail::wire_number;
using detail::wire_point;

std::string_view source_name(perception::Calibration::Source source) {
  switch (source) {
    case perception::Calibration::Source::markers: return "markers";
    case perception::Calibration::Source::homography: return "homography";
    case perception::Calibration::Source::camera_pose: return "camera_pose";
  }
  return "markers";
}

std::string_view height_source_name(perception::PerceivedObject::HeightSource source) {
  switch (source) {
    case perception::PerceivedObject::HeightSource::depth: return "depth";
    case perception::PerceivedObject::HeightSource::parallax: return "parallax";
    case perception::PerceivedObject::HeightSource::assumed: return "assumed";
  }
  return "assumed";
}

Json points_json(const std::vector<planner::Vec2>& points) {
  Json json = Json::array();
  for (const planner::Vec2 p : points) json.push_back(wire_point(p));
  return json;
}

// In the shape the JSON part's calibration.image_to_table is read in, so that a client can
// send it back to skip the marker search.
Json matrix_json(const planner::Matrix3& m) {
  Json rows = Json::array();
  for (std::size_t r = 0; r < 3; ++r) rows.push_back(Json::array({m[3 * r], m[3 * r + 1], m[3 * r + 2]}));
  return rows;
}

Json calibration_json(const perception::Calibration& calibration) {
  const planner::Intrinsics& k = calibration.camera.intrinsics;
  const planner::Vec3 centre = calibration.camera.centre();
  return {
      {"source", source_name(calibration.source)},
      {"image_to_table", matrix_json(calibration.image_to_table)},
      {"intrinsics", {{"fx", wire_number(k.fx)}, {"fy", wire_number(k.fy)}, {"cx", wire_number(k.cx)},
                      {"cy", wire_number(k.cy)}}},
      {"intrinsics_given", calibration.intrinsics_given},
      {"camera_centre", Json::array({wire_number(centre.x), wire_number(centre.y), wire_number(centre.z)})},
      {"marker_ids", calibration.marker_ids},
      {"reprojection_error_px", wire_number(calibration.reprojection_error_px)},
  };
}

}  // namespace

Json perceived_scene_to_json(const PerceivedScene& scene, const PerceptionOutput& output) {
  Json json = scene_request_to_json(scene.request);
  json.erase("deadline_ms");  // the request's own budget, not part of the scene
  Json& objects = json["objects"];
  for (std::size_t k = 0; k < scene.kept.size(); ++k) {
    const perception::PerceivedObject& perceived = scene.perception.objects[scene.kept[k]];
    objects[k]["confidence"] = wire_number(perceived.confidence);
    objects[k]["height_source"] = height_source_name(perceived.height_source);
    objects[k]["contour_px"] = points_json(perceived.contour_px);
  }
  Json rejected = Json::array();
  for (const RejectedObject& object : scene.rejected) {
    rejected.push_back({{"id", object.id}, {"polygon", points_json(object.polygon)}, {"reason", object.reason}});
  }
  json["rejected"] = std::move(rejected);
  json["calibration"] = calibration_json(scene.perception.calibration);
  json["image"] = {{"width", output.image_width}, {"height", output.image_height}};
  json["perception_ms"] = wire_number(output.perception_ms);
  return json;
}

}  // namespace pushmog::api
