// Perception against ground truth: rendered 34-object scenes at about 1 mm per pixel, with
// perspective, noise, blur, shadows and a lighting gradient, must come back with every object
// found and none invented, centroids and minimum widths within 2 mm, and the right vertex
// count for at least 90 % of objects; touching objects must come back apart. The error
// statistics are printed, so CI's log carries them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "pushmog/planner/geometry.hpp"
#include "pushmog/planner/perception.hpp"
#include "pushmog/planner/scene_generator.hpp"
#include "pushmog/sim/scene_renderer.hpp"

namespace pushmog {
namespace {

using perception::PerceivedObject;
using planner::ConvexPolygon;
using planner::Scene;
using planner::Vec2;

constexpr double kDegree = std::numbers::pi / 180.0;
// Perceived and true objects are paired by centroid within this distance (metres).
constexpr double kMatchRadius = 0.010;

struct Errors {
  std::vector<double> centroid, width;
  int vertex_right = 0, objects = 0;

  void add(const Errors& o) {
    centroid.insert(centroid.end(), o.centroid.begin(), o.centroid.end());
    width.insert(width.end(), o.width.begin(), o.width.end());
    vertex_right += o.vertex_right;
    objects += o.objects;
  }
};

Scene generated(int objects, std::uint64_t seed) {
  planner::SceneGeneratorParams params;
  params.objects = objects;
  params.seed = seed;
  return planner::generate_scene(params);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

// The bar: every object's centroid and minimum width within 2 mm.
constexpr double kBar = 0.002;

int over_bar(const std::vector<double>& errors) {
  return static_cast<int>(std::count_if(errors.begin(), errors.end(), [](double e) { return e >= kBar; }));
}

void expect_accurate(const Errors& e, const std::string& where) {
  EXPECT_LT(quantile(e.centroid, 1.0), kBar) << where;
  EXPECT_LT(quantile(e.width, 1.0), kBar) << where;
}

void print(const char* title, const Errors& e) {
  std::printf("%s: %d objects\n", title, e.objects);
  std::printf("  centroid error mm: median %.3f  p95 %.3f  max %.3f\n", 1e3 * quantile(e.centroid, 0.5),
              1e3 * quantile(e.centroid, 0.95), 1e3 * quantile(e.centroid, 1.0));
  std::printf("  min-width error mm: median %.3f  p95 %.3f  max %.3f\n", 1e3 * quantile(e.width, 0.5),
              1e3 * quantile(e.width, 0.95), 1e3 * quantile(e.width, 1.0));
  std::printf("  objects with a centroid error of 2 mm or more: %d; with a width error of 2 mm or more: %d\n",
              over_bar(e.centroid), over_bar(e.width));
  std::printf("  vertex count right: %d of %d (%.1f %%)\n", e.vertex_right, e.objects,
              100.0 * e.vertex_right / std::max(1, e.objects));
}

// Pairs every true object with the perceived one whose centroid is nearest (within
// kMatchRadius, one to one) and records the errors; a miss or an extra fails the test.
Errors compare(const Scene& truth, const std::vector<PerceivedObject>& found, const std::string& where) {
  Errors errors;
  std::vector<bool> used(found.size(), false);
  for (const planner::Object& object : truth.objects) {
    std::ptrdiff_t best = -1;
    double best_distance = kMatchRadius;
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (used[i]) continue;
      const double d =
          planner::norm(ConvexPolygon::from_points(found[i].polygon).centroid() - object.polygon.centroid());
      if (d < best_distance) {
        best_distance = d;
        best = static_cast<std::ptrdiff_t>(i);
      }
    }
    if (best < 0) {
      ADD_FAILURE() << where << ": object " << object.id << " at (" << object.polygon.centroid().x << ", "
                    << object.polygon.centroid().y << ") was not found";
      continue;
    }
    used[static_cast<std::size_t>(best)] = true;
    const PerceivedObject& seen = found[static_cast<std::size_t>(best)];
    const ConvexPolygon polygon = ConvexPolygon::from_points(seen.polygon);
    errors.centroid.push_back(best_distance);
    errors.width.push_back(
        std::abs(planner::minimum_width(polygon).width - planner::minimum_width(object.polygon).width));
    errors.vertex_right += seen.polygon.size() == object.polygon.size() ? 1 : 0;
    ++errors.objects;
    EXPECT_GE(seen.polygon.size(), 3U);
    EXPECT_LE(seen.polygon.size(), 8U);
    EXPECT_GT(seen.confidence, 0.0);
    EXPECT_LE(seen.confidence, 1.0);
    EXPECT_GE(seen.contour_px.size(), 3U);
  }
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (!used[i]) {
      const Vec2 c = ConvexPolygon::from_points(found[i].polygon).centroid();
      ADD_FAILURE() << where << ": " << found[i].id << " at (" << c.x << ", " << c.y << ") is not a real object";
    }
  }
  return errors;
}

// A camera about 1 mm per pixel over the table, tilted a few degrees in a random direction.
sim::RenderSettings camera_settings(std::uint64_t seed) {
  std::mt19937_64 random(seed * 7919 + 17);
  sim::RenderSettings settings;
  settings.seed = seed;
  settings.mm_per_pixel = std::uniform_real_distribution<double>(0.95, 1.05)(random);
  settings.tilt = std::uniform_real_distribution<double>(2.0, 6.0)(random) * kDegree;
  settings.tilt_direction = std::uniform_real_distribution<double>(0.0, 2.0 * std::numbers::pi)(random);
  return settings;
}

perception::Perception perceive_rendering(const Scene& scene, const sim::Rendering& rendering,
                                          const perception::DepthImage* depth = nullptr,
                                          std::optional<planner::Intrinsics> intrinsics = std::nullopt) {
  perception::CalibrationInput calibration;
  calibration.markers = rendering.markers;
  calibration.intrinsics = intrinsics;
  perception::PerceptionOptions options;
  options.region = scene.workspace;
  return perception::perceive(rendering.colour, depth, calibration, options);
}

TEST(PerceptionAccuracy, TwentyRendered34ObjectScenes) {
  constexpr int kScenes = 20;
  Errors all;
  for (int s = 1; s <= kScenes; ++s) {
    const Scene scene = generated(34, static_cast<std::uint64_t>(s));
    const sim::Rendering rendering = sim::render_scene(scene, camera_settings(static_cast<std::uint64_t>(s)));
    ASSERT_TRUE(rendering.everything_in_view) << "scene " << s;
    const perception::Perception seen = perceive_rendering(scene, rendering);
    EXPECT_EQ(seen.calibration.marker_ids, (std::vector<int>{0, 1, 2, 3})) << "scene " << s;
    EXPECT_LT(seen.calibration.reprojection_error_px, 0.5) << "scene " << s;
    const Errors errors = compare(scene, seen.objects, "scene " + std::to_string(s));
    EXPECT_EQ(seen.objects.size(), scene.objects.size()) << "scene " << s;
    expect_accurate(errors, "scene " + std::to_string(s));
    all.add(errors);
  }
  print("20 rendered scenes of 34 objects", all);
  EXPECT_EQ(all.objects, 34 * kScenes);
  EXPECT_GE(all.vertex_right, static_cast<int>(0.9 * all.objects));
}

TEST(PerceptionAccuracy, DepthGivesHeights) {
  Errors all;
  std::vector<double> height_errors;
  for (int s = 31; s <= 33; ++s) {
    const Scene scene = generated(34, static_cast<std::uint64_t>(s));
    sim::RenderSettings settings = camera_settings(static_cast<std::uint64_t>(s));
    settings.depth = true;
    const sim::Rendering rendering = sim::render_scene(scene, settings);
    ASSERT_TRUE(rendering.depth.has_value());
    const perception::Perception seen =
        perceive_rendering(scene, rendering, &*rendering.depth, rendering.camera.intrinsics);
    const Errors errors = compare(scene, seen.objects, "depth scene " + std::to_string(s));
    expect_accurate(errors, "depth scene " + std::to_string(s));
    all.add(errors);
    for (const PerceivedObject& object : seen.objects) {
      EXPECT_EQ(object.height_source, PerceivedObject::HeightSource::depth);
      const Vec2 c = ConvexPolygon::from_points(object.polygon).centroid();
      const auto truth =
          std::min_element(scene.objects.begin(), scene.objects.end(), [&](const auto& a, const auto& b) {
            return planner::norm(a.polygon.centroid() - c) < planner::norm(b.polygon.centroid() - c);
          });
      height_errors.push_back(std::abs(object.height - truth->height));
    }
  }
  print("3 scenes with depth", all);
  std::printf("  height error mm: median %.3f  max %.3f\n", 1e3 * quantile(height_errors, 0.5),
              1e3 * quantile(height_errors, 1.0));
  // A few tops are found short of their edges and take in a wall's depth: the median is the
  // promise, the 95th percentile bounds the rest.
  EXPECT_LT(quantile(height_errors, 0.5), 0.001);
  EXPECT_LT(quantile(height_errors, 0.95), 0.003);
}

// Where two objects touch, the edge between them is found less well than an edge against the
// table (no table colour on its far side; the split cuts a pixel or two away), and a taller
// object's top can hide the far side of a shorter one it touches: separated they must be, and
// accurate at the median, but their worst case is weaker than the bar.
void expect_touching_geometry(const Errors& e) {
  EXPECT_LT(quantile(e.centroid, 0.5), 0.001);
  EXPECT_LT(quantile(e.width, 0.5), 0.001);
  EXPECT_LT(quantile(e.centroid, 1.0), 0.008);
}

// Slides object `moving` toward `fixed` until they touch, when nothing else is in the way.
bool push_into_contact(Scene& scene, std::size_t moving, std::size_t fixed) {
  const ConvexPolygon& a = scene.objects[moving].polygon;
  const ConvexPolygon& b = scene.objects[fixed].polygon;
  const Vec2 towards = b.centroid() - a.centroid();
  const Vec2 direction = towards / planner::norm(towards);
  const double distance = planner::translation_distance(a, direction, b);
  if (!std::isfinite(distance)) return false;
  const ConvexPolygon moved = a.translated(direction * distance);
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    if (k == moving || k == fixed) continue;
    if (planner::sweep_overlaps(a, direction * distance, scene.objects[k].polygon, 0.0005)) return false;
  }
  if (planner::penetration_depth(moved, b) > 1e-6) return false;
  scene.objects[moving].polygon = moved;
  return true;
}

double pair_solidity(const ConvexPolygon& a, const ConvexPolygon& b) {
  std::vector<Vec2> points = a.vertices();
  points.insert(points.end(), b.vertices().begin(), b.vertices().end());
  return (a.area() + b.area()) / planner::convex_hull(points).area();
}

// Scenes of touching pairs: each object's nearest free neighbour slid into contact with it.
// With `concave_only`, only pairs whose union is clearly not convex are kept in contact.
Scene touching_scene(std::uint64_t seed, bool concave_only, int& pairs) {
  Scene scene = generated(24, seed);
  std::vector<bool> paired(scene.objects.size(), false);
  pairs = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (paired[i]) continue;
    std::size_t nearest = i;
    double best = 1e9;
    for (std::size_t j = 0; j < scene.objects.size(); ++j) {
      if (j == i || paired[j]) continue;
      const double d = planner::norm(scene.objects[j].polygon.centroid() - scene.objects[i].polygon.centroid());
      if (d < best) {
        best = d;
        nearest = j;
      }
    }
    const ConvexPolygon before = scene.objects[nearest].polygon;
    if (nearest == i || !push_into_contact(scene, nearest, i)) continue;
    if (concave_only && pair_solidity(scene.objects[i].polygon, scene.objects[nearest].polygon) > 0.97) {
      scene.objects[nearest].polygon = before;
      continue;
    }
    paired[i] = paired[nearest] = true;
    ++pairs;
  }
  return scene;
}

// Four touching scenes from `first_seed` on, perceived; every object must come back on its own.
// `one_colour` paints every object alike (and keeps only pairs whose union is clearly not
// convex), so that only the outline's shape tells them apart.
void expect_touching_pairs_separated(std::uint64_t first_seed, bool one_colour, const char* title) {
  Errors all;
  int total_pairs = 0;
  for (std::uint64_t s = first_seed; s < first_seed + 4; ++s) {
    int pairs = 0;
    const Scene scene = touching_scene(s, one_colour, pairs);
    total_pairs += pairs;
    sim::RenderSettings settings = camera_settings(s);
    if (one_colour) settings.colours.assign(scene.objects.size(), sim::Bgr{40, 140, 210});
    const sim::Rendering rendering = sim::render_scene(scene, settings);
    const perception::Perception seen = perceive_rendering(scene, rendering);
    EXPECT_EQ(seen.objects.size(), scene.objects.size()) << "scene " << s;
    all.add(compare(scene, seen.objects, std::string(title) + ", scene " + std::to_string(s)));
  }
  print(title, all);
  std::printf("  touching pairs: %d\n", total_pairs);
  EXPECT_GE(total_pairs, 12);
  expect_touching_geometry(all);
}

TEST(PerceptionAccuracy, TouchingObjectsOfOneColourAreSeparatedByShape) {
  expect_touching_pairs_separated(41, true, "touching pairs, one colour");
}

TEST(PerceptionAccuracy, TouchingObjectsOfDifferentColoursAreSeparated) {
  expect_touching_pairs_separated(51, false, "touching pairs, palette colours");
}

// Pairs of rectangles side by side, one colour, their union a rectangle (convex): only the
// heights tell them apart, so depth must.
TEST(PerceptionAccuracy, TouchingObjectsOfOneColourAndConvexUnionAreSeparatedByDepth) {
  Scene scene;
  scene.workspace = {{0.0, 0.0}, {0.7, 0.5}};
  std::mt19937_64 random(61);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi), low(0.018, 0.024), high(0.032, 0.040);
  for (int row = 0; row < 2; ++row) {
    for (int column = 0; column < 4; ++column) {
      const Vec2 centre{0.1 + 0.165 * column, 0.14 + 0.22 * row};
      const double theta = angle(random);
      const Vec2 along = planner::unit_vector(theta);
      const std::string pair = std::to_string(row * 4 + column);
      scene.objects.push_back(
          {"a" + pair, ConvexPolygon::rectangle(centre - along * 0.015, theta, 0.015, 0.02), low(random)});
      scene.objects.push_back(
          {"b" + pair, ConvexPolygon::rectangle(centre + along * 0.015, theta, 0.015, 0.02), high(random)});
    }
  }
  sim::RenderSettings settings = camera_settings(61);
  settings.depth = true;
  settings.colours.assign(scene.objects.size(), sim::Bgr{60, 150, 90});
  const sim::Rendering rendering = sim::render_scene(scene, settings);
  const perception::Perception seen =
      perceive_rendering(scene, rendering, &*rendering.depth, rendering.camera.intrinsics);
  EXPECT_EQ(seen.objects.size(), scene.objects.size());
  const Errors errors = compare(scene, seen.objects, "rectangle pairs");
  print("touching rectangle pairs, one colour, with depth", errors);
  // The taller top, shifted away from the nadir by parallax, hides the edge of a shorter
  // neighbour beyond it: separated they are, but the hidden part is not seen.
  EXPECT_LT(quantile(errors.centroid, 0.5), 0.002);
  EXPECT_LT(quantile(errors.centroid, 1.0), 0.006);
}

}  // namespace
}  // namespace pushmog
