#include "pushmog/planner/scene.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "pushmog/planner/spatial_grid.hpp"

namespace pushmog::planner {

namespace {

std::string summarize(const std::vector<SceneDefect>& defects) {
  std::ostringstream out;
  out << "invalid scene: ";
  for (std::size_t i = 0; i < defects.size() && i < 3; ++i) {
    const SceneDefect& d = defects[i];
    if (i) out << "; ";
    if (d.object_index >= 0) out << "object '" << d.object_id << "' (index " << d.object_index << ") ";
    out << d.field << ": " << d.message;
  }
  if (defects.size() > 3) out << "; and " << defects.size() - 3 << " more";
  return out.str();
}

bool finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

}  // namespace

InvalidScene::InvalidScene(std::vector<SceneDefect> defects)
    : std::invalid_argument(summarize(defects)), defects_(std::move(defects)) {}

Scene build_scene(const std::vector<ObjectSpec>& specs, const Workspace& workspace, Vec2 bin,
                  std::size_t max_defects) {
  std::vector<SceneDefect> defects;
  auto report = [&](std::ptrdiff_t index, const std::string& id, std::string field, std::string message) {
    if (defects.size() < max_defects) defects.push_back({index, id, std::move(field), std::move(message)});
  };

  const bool workspace_ok = finite(workspace.min) && finite(workspace.max) && workspace.min.x < workspace.max.x &&
                            workspace.min.y < workspace.max.y;
  if (!workspace_ok) report(-1, "", "workspace", "min must be finite and below max on both axes");
  if (!finite(bin)) report(-1, "", "bin", "position must be finite");

  Scene scene{{}, workspace, bin};
  std::vector<std::ptrdiff_t> spec_of;  // scene index -> spec index, for naming defects
  std::unordered_map<std::string, std::ptrdiff_t> seen_ids;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const ObjectSpec& spec = specs[k];
    const auto index = static_cast<std::ptrdiff_t>(k);
    bool ok = true;
    if (spec.id.empty()) {
      report(index, spec.id, "id", "must be a non-empty string");
      ok = false;
    } else if (auto [it, fresh] = seen_ids.emplace(spec.id, index); !fresh) {
      report(index, spec.id, "id", "duplicate of object " + std::to_string(it->second));
      ok = false;
    }
    if (!std::isfinite(spec.height) || spec.height <= 0.0) {
      report(index, spec.id, "height", "must be a positive number (metres)");
      ok = false;
    }
    std::optional<ConvexPolygon> polygon;
    try {
      polygon = ConvexPolygon::from_points(spec.polygon);
    } catch (const InvalidPolygon& e) {
      const bool per_vertex = e.defect() == PolygonDefect::not_finite;
      report(index, spec.id, per_vertex ? "polygon/" + std::to_string(e.vertex()) : "polygon", e.what());
      ok = false;
    }
    if (polygon && workspace_ok && !inside_box(*polygon, workspace.min, workspace.max)) {
      report(index, spec.id, "polygon", "outside the workspace");
      ok = false;
    }
    if (ok) {
      scene.objects.push_back({spec.id, std::move(*polygon), spec.height});
      spec_of.push_back(index);
    }
  }

  if (defects.empty() && !scene.objects.empty()) {
    Aabb domain;
    double extent = 0.0;
    for (const Object& o : scene.objects) {
      domain.expand(o.polygon.bounds());
      extent = std::max({extent, o.polygon.bounds().max.x - o.polygon.bounds().min.x,
                         o.polygon.bounds().max.y - o.polygon.bounds().min.y});
    }
    SpatialGrid grid(domain, extent, 4 * scene.objects.size() + 16);
    std::vector<int> near;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const ConvexPolygon& p = scene.objects[i].polygon;
      grid.query(p.bounds(), near);
      for (int j : near) {
        const Object& other = scene.objects[static_cast<std::size_t>(j)];
        if (overlaps(p, other.polygon)) {
          report(spec_of[i], scene.objects[i].id, "polygon",
                 "overlaps object '" + other.id + "' (index " + std::to_string(spec_of[static_cast<std::size_t>(j)]) +
                     ")");
        }
      }
      grid.insert(static_cast<int>(i), p.bounds());
    }
  }
  if (!defects.empty()) throw InvalidScene(std::move(defects));
  return scene;
}

}  // namespace pushmog::planner
