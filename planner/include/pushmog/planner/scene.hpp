// A table scene: validated objects, the workspace box and the bin.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::planner {

struct Object {
  std::string id;
  ConvexPolygon polygon;
  double height = 0.0;
};

struct Workspace {
  Vec2 min{0.0, 0.0};
  Vec2 max{0.6, 0.4};
};

struct Scene {
  std::vector<Object> objects;
  Workspace workspace;
  Vec2 bin{0.75, 0.2};
};

// An object as it arrives, before validation.
struct ObjectSpec {
  std::string id;
  std::vector<Vec2> polygon;
  double height = 0.0;
};

// One thing wrong with an input scene. `field` is relative to the object ("polygon",
// "polygon/3", "height", "id") or, for scene-wide defects, names the scene field ("workspace").
struct SceneDefect {
  std::ptrdiff_t object_index = -1;  // -1 when the defect is not about one object
  std::string object_id;
  std::string field;
  std::string message;
};

class InvalidScene : public std::invalid_argument {
 public:
  explicit InvalidScene(std::vector<SceneDefect> defects);
  const std::vector<SceneDefect>& defects() const { return defects_; }

 private:
  std::vector<SceneDefect> defects_;
};

// Validates every object (polygon, height, unique non-empty id), the workspace (finite,
// min < max), that objects lie inside the workspace and that no two objects overlap. Collects
// every defect it finds (overlaps: up to `max_defects` in total) and throws InvalidScene.
Scene build_scene(const std::vector<ObjectSpec>& objects, const Workspace& workspace, Vec2 bin,
                  std::size_t max_defects = 100);

}  // namespace pushmog::planner
