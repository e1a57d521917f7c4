#include "pushmog/bench/object_set.hpp"

#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

namespace pushmog::bench {

std::vector<ObjectShape> load_object_set(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ObjectSetError("object set " + path + ": cannot be read");
  const auto fail = [&](const std::string& where, const std::string& what) {
    throw ObjectSetError("object set " + path + ": " + where + ": " + what);
  };
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    fail("", e.what());
  }
  if (!doc.is_object() || !doc.contains("objects") || !doc["objects"].is_array()) fail("/objects", "must be an array");
  std::vector<ObjectShape> shapes;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < doc["objects"].size(); ++i) {
    const nlohmann::json& o = doc["objects"][i];
    const std::string where = "/objects/" + std::to_string(i);
    if (!o.is_object()) fail(where, "must be an object");
    if (!o.contains("id") || !o["id"].is_string() || o["id"].get<std::string>().empty()) {
      fail(where + "/id", "must be a non-empty string");
    }
    if (!o.contains("height") || !o["height"].is_number() || !(o["height"].get<double>() > 0.0)) {
      fail(where + "/height", "must be a positive number (m)");
    }
    if (!o.contains("polygon") || !o["polygon"].is_array()) fail(where + "/polygon", "must be an array of [x, y]");
    ObjectShape shape{o["id"].get<std::string>(), {}, o["height"].get<double>()};
    if (!ids.insert(shape.id).second) fail(where + "/id", "repeats '" + shape.id + "'");
    for (const nlohmann::json& v : o["polygon"]) {
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
        fail(where + "/polygon", "every vertex must be [x, y]");
      }
      shape.footprint.push_back({v[0].get<double>(), v[1].get<double>()});
    }
    try {
      shape.footprint = planner::ConvexPolygon::from_points(shape.footprint).vertices();
    } catch (const planner::InvalidPolygon& e) {
      fail(where + "/polygon", e.what());
    }
    shapes.push_back(std::move(shape));
  }
  return shapes;
}

}  // namespace pushmog::bench
