#include "pushmog/planner/scene_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::planner {
namespace {

// Exact equality of everything a scene file holds.
void expect_same_scene(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  EXPECT_EQ(a.workspace.min, b.workspace.min);
  EXPECT_EQ(a.workspace.max, b.workspace.max);
  EXPECT_EQ(a.bin, b.bin);
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].id, b.objects[i].id);
    EXPECT_EQ(a.objects[i].height, b.objects[i].height);
    EXPECT_EQ(a.objects[i].polygon.vertices(), b.objects[i].polygon.vertices()) << "object " << i;
  }
}

bool same_vertices(const Scene& a, const Scene& b) {
  if (a.objects.size() != b.objects.size()) return false;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    if (a.objects[i].polygon.vertices() != b.objects[i].polygon.vertices()) return false;
  }
  return true;
}

double circumradius(const ConvexPolygon& polygon) {
  double radius = 0.0;
  for (const Vec2 v : polygon.vertices()) radius = std::max(radius, norm(v - polygon.centroid()));
  return radius;
}

bool on_micrometre_grid(double x) { return std::round(x * 1e6) / 1e6 == x; }

SceneGeneratorParams with_seed(std::uint64_t seed, int objects = 34) {
  SceneGeneratorParams params;
  params.seed = seed;
  params.objects = objects;
  return params;
}

TEST(SceneGenerator, SameSeedSameScene) {
  expect_same_scene(generate_scene(with_seed(7)), generate_scene(with_seed(7)));
}

TEST(SceneGenerator, DifferentSeedDifferentScene) {
  EXPECT_FALSE(same_vertices(generate_scene(with_seed(1)), generate_scene(with_seed(2))));
}

// Pinned so that a change of the generator (or of the standard library) shows up: scene
// files and benchmark tables are reproduced from seeds.
TEST(SceneGenerator, SeedOneIsPinned) {
  const Scene scene = generate_scene(with_seed(1));
  const Vec2 first = scene.objects.front().polygon.vertices().front();
  const Vec2 last = scene.objects.back().polygon.vertices().back();
  EXPECT_TRUE(on_micrometre_grid(first.x) && on_micrometre_grid(last.y));
  // Recorded from this implementation; update deliberately, with the scenes that depend on it.
  EXPECT_EQ(scene.objects.front().polygon.size(), 5u);
  EXPECT_EQ(first.x, 0.448117);
  EXPECT_EQ(last.y, 0.241264);
}

TEST(SceneGenerator, ObjectsCountIdsAndHeights) {
  SceneGeneratorParams params = with_seed(3, 50);
  const Scene scene = generate_scene(params);
  ASSERT_EQ(scene.objects.size(), 50u);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    EXPECT_EQ(scene.objects[i].id, std::string("o").append(std::to_string(i)));
    EXPECT_GE(scene.objects[i].height, params.min_height);
    EXPECT_LE(scene.objects[i].height, params.max_height);
  }
}

TEST(SceneGenerator, ShapesFollowTheProtocol) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const SceneGeneratorParams params = with_seed(seed);
    const Scene scene = generate_scene(params);
    for (const Object& object : scene.objects) {
      const ConvexPolygon& polygon = object.polygon;
      EXPECT_GE(static_cast<int>(polygon.size()), params.min_sides);
      EXPECT_LE(static_cast<int>(polygon.size()), params.max_sides);
      const double width = minimum_width(polygon).width;
      EXPECT_GE(width, params.min_grasp_width) << object.id << " seed " << seed;
      EXPECT_LE(width, params.max_grasp_width) << object.id << " seed " << seed;
      EXPECT_LE(circumradius(polygon), params.max_radius + 1e-9) << object.id << " seed " << seed;
      for (const Vec2 v : polygon.vertices()) {
        EXPECT_TRUE(on_micrometre_grid(v.x) && on_micrometre_grid(v.y));
      }
      // Every vertex is a visible corner: it turns by at least 15 degrees, and no edge is
      // shorter than 5 mm.
      const auto& v = polygon.vertices();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const Vec2 a = v[(i + v.size() - 1) % v.size()], b = v[i], c = v[(i + 1) % v.size()];
        EXPECT_GE(norm(c - b), 0.005 - 1e-9) << object.id << " seed " << seed;
        EXPECT_GE(std::abs(std::atan2(cross(b - a, c - b), dot(b - a, c - b))), 15.0 * std::numbers::pi / 180.0 - 1e-9)
            << object.id << " seed " << seed;
      }
    }
  }
}

TEST(SceneGenerator, EverySideCountOccurs) {
  const SceneGeneratorParams params = with_seed(5, 300);
  const Scene scene = generate_scene(params);
  std::vector<int> count(params.max_sides + 1, 0);
  for (const Object& object : scene.objects) ++count[object.polygon.size()];
  for (int sides = params.min_sides; sides <= params.max_sides; ++sides) {
    EXPECT_GT(count[sides], 0) << sides << " sides";
  }
}

TEST(SceneGenerator, NoOverlapsAndInsideTheWorkspace) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Scene scene = generate_scene(with_seed(seed, 60));
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      EXPECT_TRUE(inside_box(scene.objects[i].polygon, scene.workspace.min, scene.workspace.max));
      for (std::size_t j = i + 1; j < scene.objects.size(); ++j) {
        EXPECT_FALSE(overlaps(scene.objects[i].polygon, scene.objects[j].polygon))
            << scene.objects[i].id << " and " << scene.objects[j].id << ", seed " << seed;
      }
    }
  }
}

TEST(SceneGenerator, DefaultWorkspaceIsSevenByFiveAtTheCoverage) {
  const SceneGeneratorParams params = with_seed(1);
  const Scene scene = generate_scene(params);
  const Vec2 size = scene.workspace.max - scene.workspace.min;
  EXPECT_EQ(scene.workspace.min, (Vec2{0.0, 0.0}));
  EXPECT_NEAR(size.x / size.y, 7.0 / 5.0, 1e-5);
  const double circles = 34 * std::numbers::pi * params.max_radius * params.max_radius;
  EXPECT_NEAR(circles / (size.x * size.y), params.coverage, 1e-4);
  EXPECT_NEAR(size.x, 0.70, 0.01);
  EXPECT_NEAR(size.y, 0.50, 0.01);
  // On the micrometre grid, like every generated coordinate.
  EXPECT_NEAR(scene.bin.x, scene.workspace.max.x + 0.15, 1e-6);
  EXPECT_NEAR(scene.bin.y, size.y / 2, 1e-6);
  EXPECT_TRUE(on_micrometre_grid(scene.bin.x) && on_micrometre_grid(scene.bin.y));
}

TEST(SceneGenerator, GivenWorkspaceIsUsed) {
  SceneGeneratorParams params = with_seed(1, 10);
  params.workspace = Workspace{{1.0, -0.5}, {1.6, 0.0}};
  const Scene scene = generate_scene(params);
  EXPECT_EQ(scene.workspace.min, params.workspace->min);
  EXPECT_EQ(scene.workspace.max, params.workspace->max);
  EXPECT_EQ(scene.bin, (Vec2{1.75, -0.25}));
  for (const Object& object : scene.objects) {
    EXPECT_TRUE(inside_box(object.polygon, scene.workspace.min, scene.workspace.max));
  }
}

TEST(SceneGenerator, EmptySceneHasAWorkspace) {
  const Scene scene = generate_scene(with_seed(1, 0));
  EXPECT_TRUE(scene.objects.empty());
  EXPECT_LT(scene.workspace.min.x, scene.workspace.max.x);
  EXPECT_LT(scene.workspace.min.y, scene.workspace.max.y);
}

// About 0.2 s in Release; its speed is the benchmarks' business, ctest's timeout catches a hang.
TEST(SceneGenerator, TenThousandObjects) {
  const Scene scene = generate_scene(with_seed(11, 10'000));
  EXPECT_EQ(scene.objects.size(), 10'000u);
}

TEST(SceneGenerator, TooManyObjectsForTheWorkspaceSaysHowManyFit) {
  SceneGeneratorParams params = with_seed(1, 100);
  params.workspace = Workspace{{0.0, 0.0}, {0.2, 0.2}};
  try {
    generate_scene(params);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("placed "), std::string::npos) << message;
    EXPECT_NE(message.find(" of 100 objects"), std::string::npos) << message;
  }
}

TEST(SceneGenerator, WorkspaceSmallerThanOneCircle) {
  SceneGeneratorParams params = with_seed(1, 1);
  params.workspace = Workspace{{0.0, 0.0}, {0.05, 0.05}};
  EXPECT_THROW(generate_scene(params), std::runtime_error);
}

TEST(SceneGenerator, BadParametersAreRejected) {
  const auto rejects = [](auto change) {
    SceneGeneratorParams params;
    change(params);
    EXPECT_THROW(generate_scene(params), std::invalid_argument);
  };
  rejects([](SceneGeneratorParams& p) { p.objects = -1; });
  rejects([](SceneGeneratorParams& p) { p.min_sides = 2; });
  rejects([](SceneGeneratorParams& p) { p.min_sides = 6; p.max_sides = 5; });
  rejects([](SceneGeneratorParams& p) { p.min_grasp_width = 0.05; p.max_grasp_width = 0.04; });
  rejects([](SceneGeneratorParams& p) { p.min_grasp_width = 0.08; p.max_grasp_width = 0.09; });
  rejects([](SceneGeneratorParams& p) { p.max_radius = 0.0; });
  rejects([](SceneGeneratorParams& p) { p.min_height = -0.01; });
  rejects([](SceneGeneratorParams& p) { p.coverage = 1.5; });
  rejects([](SceneGeneratorParams& p) { p.workspace = Workspace{{0.0, 0.0}, {0.0, 1.0}}; });
  rejects([](SceneGeneratorParams& p) { p.max_radius = std::nan(""); });
}

}  // namespace
}  // namespace pushmog::planner
