#include "pushmog/sim/scene_renderer.hpp"

#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "pushmog/planner/scene_generator.hpp"

namespace pushmog::sim {
namespace {

using planner::Vec2;
using planner::Vec3;

constexpr double kDegree = std::numbers::pi / 180.0;

planner::Scene table_scene() {
  planner::SceneGeneratorParams params;
  params.objects = 12;
  params.seed = 4;
  params.workspace = planner::Workspace{};
  return planner::generate_scene(params);
}

planner::Scene one_object(planner::ConvexPolygon polygon, double height) {
  planner::Scene scene;
  scene.objects.push_back({"x", std::move(polygon), height});
  return scene;
}

const Rendering& default_rendering() {
  static const Rendering rendering = render_scene(table_scene(), {});
  return rendering;
}

cv::Mat mat(const perception::ColourImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
}

Vec3 at(Vec2 p, double z) { return {p.x, p.y, z}; }

Vec2 pixel_of(const planner::CameraModel& camera, Vec3 point) {
  const std::optional<Vec2> pixel = camera.project(point);
  EXPECT_TRUE(pixel.has_value());
  return pixel.value_or(Vec2{});
}

// Mean colour over the (2 radius + 1)^2 pixels around a point.
cv::Vec3d mean_colour(const cv::Mat& image, Vec2 pixel, int radius) {
  const int x = static_cast<int>(std::lround(pixel.x)), y = static_cast<int>(std::lround(pixel.y));
  const cv::Scalar mean = cv::mean(image(cv::Rect(x - radius, y - radius, 2 * radius + 1, 2 * radius + 1)));
  return {mean[0], mean[1], mean[2]};
}

// How far a point lies inside a convex quadrilateral (negative: outside).
double distance_inside(const std::array<Vec2, 4>& quad, Vec2 p) {
  const double orientation = planner::cross(quad[1] - quad[0], quad[2] - quad[1]) > 0.0 ? 1.0 : -1.0;
  double inside = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < 4; ++k) {
    const Vec2 edge = quad[(k + 1) % 4] - quad[k];
    inside = std::min(inside, orientation * planner::cross(edge, p - quad[k]) / planner::norm(edge));
  }
  return inside;
}

double brightness(const cv::Vec3d& c) { return c[0] + c[1] + c[2]; }

// The scale that best maps `colour` onto `seen`, and the largest channel error left.
std::pair<double, double> scaled_match(const cv::Vec3d& seen, const Bgr& colour) {
  const cv::Vec3d expected(colour[0], colour[1], colour[2]);
  const double k = seen.dot(expected) / expected.dot(expected);
  double error = 0.0;
  for (int c = 0; c < 3; ++c) error = std::max(error, std::abs(seen[c] - k * expected[c]));
  return {k, error};
}

// Detected marker corners checked against the projection of their table positions, in the
// convention of perception.hpp.
void expect_markers_at_projected_corners(const Rendering& rendering) {
  cv::Mat grey;
  cv::cvtColor(mat(rendering.colour), grey, cv::COLOR_BGR2GRAY);
  const auto parameters = cv::aruco::DetectorParameters::create();
  parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), corners, ids,
                           parameters);
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(sorted, (std::vector<int>{0, 1, 2, 3}));
  const double h = rendering.markers.size / 2.0;
  for (const perception::MarkerPlacement& marker : rendering.markers.markers) {
    const auto found = std::find(ids.begin(), ids.end(), marker.id) - ids.begin();
    const Vec2 c = marker.centre;
    const std::array<Vec2, 4> table{{{c.x - h, c.y + h}, {c.x + h, c.y + h}, {c.x + h, c.y - h}, {c.x - h, c.y - h}}};
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec2 expected = pixel_of(rendering.camera, at(table[k], 0.0));
      const cv::Point2f detected = corners[static_cast<std::size_t>(found)][k];
      EXPECT_LT(std::hypot(detected.x - expected.x, detected.y - expected.y), 0.5)
          << "marker " << marker.id << " corner " << k;
    }
  }
}

TEST(SceneRenderer, HasTheRequestedSizeAndIsDeterministic) {
  const planner::Scene scene = table_scene();
  const Rendering& first = default_rendering();
  EXPECT_EQ(first.colour.width, 1280);
  EXPECT_EQ(first.colour.height, 720);
  EXPECT_EQ(first.colour.bgr.size(), 1280u * 720u * 3u);
  EXPECT_FALSE(first.depth.has_value());
  EXPECT_EQ(first.colours.size(), scene.objects.size());
  EXPECT_TRUE(first.everything_in_view);
  EXPECT_EQ(render_scene(scene, {}).colour.bgr, first.colour.bgr);

  RenderSettings reseeded;
  reseeded.seed = 2;
  reseeded.colours = first.colours;
  const Rendering second = render_scene(scene, reseeded);
  ASSERT_NE(second.colour.bgr, first.colour.bgr);
  // Only the noise differs: the difference of two N(0, 2.5) draws averages 2.8 in magnitude.
  cv::Mat difference;
  cv::absdiff(mat(first.colour), mat(second.colour), difference);
  const cv::Scalar mean = cv::mean(difference);
  EXPECT_GT(mean[0], 1.5);
  EXPECT_LT(mean[0], 4.0);
  reseeded.colours.clear();
  EXPECT_NE(render_scene(scene, reseeded).colours, first.colours);

  RenderSettings small;
  small.width = 320;
  small.height = 200;
  small.depth = true;
  const Rendering little = render_scene(scene, small);
  EXPECT_EQ(little.colour.bgr.size(), 320u * 200u * 3u);
  ASSERT_TRUE(little.depth.has_value());
  EXPECT_EQ(little.depth->width, 320);
  EXPECT_EQ(little.depth->depth.size(), 320u * 200u);
}

TEST(SceneRenderer, MarkersAreDetectedWhereTheCameraProjectsThem) {
  expect_markers_at_projected_corners(default_rendering());
  RenderSettings tilted;
  tilted.tilt = 25.0 * kDegree;
  tilted.tilt_direction = 60.0 * kDegree;
  const Rendering rendering = render_scene(table_scene(), tilted);
  EXPECT_TRUE(rendering.everything_in_view);
  expect_markers_at_projected_corners(rendering);
}

TEST(SceneRenderer, TopFacesShowTheObjectColourAndWallsAreDarker) {
  const planner::Scene scene = table_scene();
  const Rendering& overhead = default_rendering();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const planner::Object& object = scene.objects[i];
    const Vec2 centre = pixel_of(overhead.camera, at(object.polygon.centroid(), object.height));
    const auto [k, error] = scaled_match(mean_colour(mat(overhead.colour), centre, 1), overhead.colours[i]);
    EXPECT_GT(k, 0.75) << object.id;  // the gradient and vignette
    EXPECT_LT(k, 1.2) << object.id;
    EXPECT_LT(error, 8.0) << object.id;
  }

  RenderSettings oblique;
  oblique.tilt = 35.0 * kDegree;
  oblique.tilt_direction = -100.0 * kDegree;
  const Rendering rendering = render_scene(scene, oblique);
  const Vec3 eye = rendering.camera.centre();
  int walls = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const planner::Object& object = scene.objects[i];
    const cv::Vec3d top =
        mean_colour(mat(rendering.colour), pixel_of(rendering.camera, at(object.polygon.centroid(), object.height)), 1);
    const std::vector<Vec2>& v = object.polygon.vertices();
    for (std::size_t e = 0; e < v.size(); ++e) {
      const Vec2 a = v[e], b = v[(e + 1) % v.size()], middle = (a + b) * 0.5;
      const Vec2 outward = Vec2{b.y - a.y, a.x - b.x} / planner::norm(b - a);
      if (planner::dot(Vec2{eye.x, eye.y} - middle, outward) <= 0.0) continue;
      const std::array<Vec2, 4> quad{pixel_of(rendering.camera, at(a, 0.0)), pixel_of(rendering.camera, at(b, 0.0)),
                                     pixel_of(rendering.camera, at(b, object.height)),
                                     pixel_of(rendering.camera, at(a, object.height))};
      const Vec2 sample = pixel_of(rendering.camera, at(middle, object.height / 2.0));
      // Only walls seen broadly enough for the 3 x 3 sample (and its blur) to lie inside.
      if (distance_inside(quad, sample) < 3.0) continue;
      const cv::Vec3d wall = mean_colour(mat(rendering.colour), sample, 1);
      EXPECT_LT(brightness(wall), 0.75 * brightness(top)) << object.id << " wall " << e;
      EXPECT_LT(scaled_match(wall, rendering.colours[i]).second, 10.0) << object.id << " wall " << e;
      ++walls;
    }
  }
  EXPECT_GE(walls, 8);
}

TEST(SceneRenderer, ShadowsFallAwayFromTheLight) {
  // A tall prism under the camera, so that its own image hides neither sample.
  const Vec2 centre{0.3, 0.2};
  const planner::Scene scene = one_object(planner::ConvexPolygon::rectangle(centre, 0.0, 0.02, 0.02), 0.04);
  const Rendering rendering = render_scene(scene, {});
  const RenderSettings defaults;
  const Vec3 l = defaults.light_direction;
  const Vec2 away = Vec2{-l.x, -l.y} / std::hypot(l.x, l.y);
  const auto [low, high] = scene.objects[0].polygon.project(away);
  // The shadow reaches 0.04 |l_xy| / l_z = 14 mm beyond the footprint; sampled halfway.
  const Vec2 shadowed = centre + away * (high - planner::dot(centre, away) + 0.007);
  const Vec2 lit = centre - away * (planner::dot(centre, away) - low + 0.007);
  const double in_shadow =
      brightness(mean_colour(mat(rendering.colour), pixel_of(rendering.camera, at(shadowed, 0.0)), 1));
  const double in_light = brightness(mean_colour(mat(rendering.colour), pixel_of(rendering.camera, at(lit, 0.0)), 1));
  EXPECT_LT(in_shadow, 0.8 * in_light);
  EXPECT_GT(in_shadow, 0.6 * in_light);
}

TEST(SceneRenderer, AntialiasedSilhouetteHasTheExactProjectedAreaAndCentroid) {
  // A black prism under flat light on a plain table: each pixel's darkness is the fraction of it
  // the top face covers.
  const Vec2 centre{0.3, 0.2};
  const planner::Scene scene = one_object(planner::ConvexPolygon::rectangle(centre, 0.5, 0.03, 0.02), 0.03);
  RenderSettings flat;
  flat.width = 640;
  flat.height = 360;
  flat.light_gradient = 0.0;
  flat.vignette = 0.0;
  flat.shadow_strength = 0.0;
  flat.noise_sigma = 0.0;
  flat.markers = perception::MarkerLayout{};
  flat.colours = {Bgr{0, 0, 0}};
  const Rendering rendering = render_scene(scene, flat);
  cv::Mat grey;
  cv::cvtColor(mat(rendering.colour), grey, cv::COLOR_BGR2GRAY);
  const double table = grey.at<std::uint8_t>(0, 0);
  double area = 0.0, sx = 0.0, sy = 0.0;
  for (int y = 0; y < grey.rows; ++y) {
    for (int x = 0; x < grey.cols; ++x) {
      const double covered = 1.0 - grey.at<std::uint8_t>(y, x) / table;
      area += covered;
      sx += covered * x;
      sy += covered * y;
    }
  }
  // The top face seen from straight above its centre: its walls are hidden.
  std::vector<cv::Point2f> outline;
  for (const Vec2& p : scene.objects[0].polygon.vertices()) {
    const Vec2 q = pixel_of(rendering.camera, at(p, 0.03));
    outline.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  }
  const double expected_area = cv::contourArea(outline);
  const Vec2 expected_centre = pixel_of(rendering.camera, at(centre, 0.03));
  EXPECT_NEAR(area, expected_area, 0.005 * expected_area);
  EXPECT_NEAR(sx / area, expected_centre.x, 0.05);
  EXPECT_NEAR(sy / area, expected_centre.y, 0.05);
}

TEST(SceneRenderer, DepthIsTheDistanceAlongTheOpticalAxis) {
  const planner::Scene scene = table_scene();
  RenderSettings settings;
  settings.depth = true;
  settings.tilt = 20.0 * kDegree;
  settings.tilt_direction = 30.0 * kDegree;
  const Rendering rendering = render_scene(scene, settings);
  ASSERT_TRUE(rendering.depth.has_value());
  const cv::Mat depth(rendering.depth->height, rendering.depth->width, CV_16U,
                      const_cast<std::uint16_t*>(rendering.depth->depth.data()));
  const auto metres = [&](Vec3 point) {
    // 5 x 5 pixels average the noise down; depth is affine across a plane, so the mean is the
    // centre's.
    return cv::mean(depth(cv::Rect(static_cast<int>(std::lround(pixel_of(rendering.camera, point).x)) - 2,
                                   static_cast<int>(std::lround(pixel_of(rendering.camera, point).y)) - 2, 5, 5)))[0] *
           settings.depth_scale;
  };
  for (const planner::Object& object : scene.objects) {
    const Vec3 top = at(object.polygon.centroid(), object.height);
    EXPECT_NEAR(metres(top), rendering.camera.depth_of(top), 0.002) << object.id;
  }
  const planner::Workspace& w = scene.workspace;
  for (const Vec2 p : {Vec2{w.min.x - 0.02, 0.2}, Vec2{w.max.x + 0.02, 0.1}, Vec2{0.3, w.max.y + 0.02},
                       Vec2{0.1, w.min.y - 0.02}}) {
    EXPECT_NEAR(metres(at(p, 0.0)), rendering.camera.depth_of(at(p, 0.0)), 0.002);
  }
  // Without noise, each pixel centre's depth is exact to the quantisation.
  settings.depth_noise = 0.0;
  const Rendering exact = render_scene(scene, settings);
  const planner::Object& object = scene.objects[0];
  const Vec3 top = at(object.polygon.centroid(), object.height);
  const Vec2 pixel = pixel_of(exact.camera, top);
  const int x = static_cast<int>(std::lround(pixel.x)), y = static_cast<int>(std::lround(pixel.y));
  // The table point at that pixel centre's height of the top face.
  const planner::Matrix3 to_top = planner::inverse(exact.camera.plane_to_image(object.height));
  const Vec2 seen = planner::apply_homography(to_top, {double(x), double(y)}).value();
  EXPECT_NEAR(exact.depth->depth[static_cast<std::size_t>(y * exact.depth->width + x)] * settings.depth_scale,
              exact.camera.depth_of(at(seen, object.height)), 0.0005 + 1e-6);
}

TEST(SceneRenderer, TiltMakesTheWorkspaceATrapezoid) {
  const planner::Scene scene = table_scene();
  const planner::Workspace& w = scene.workspace;
  const auto edges = [&](const planner::CameraModel& camera) {
    const Vec2 a = pixel_of(camera, {w.min.x, w.min.y, 0.0}), b = pixel_of(camera, {w.max.x, w.min.y, 0.0});
    const Vec2 c = pixel_of(camera, {w.max.x, w.max.y, 0.0}), d = pixel_of(camera, {w.min.x, w.max.y, 0.0});
    return std::pair{planner::norm(b - a), planner::norm(c - d)};  // near (-y) and far (+y) edges
  };
  const auto [near_flat, far_flat] = edges(default_rendering().camera);
  EXPECT_NEAR(near_flat, 600.0, 1e-6);  // 1 mm per pixel
  EXPECT_NEAR(near_flat, far_flat, 1e-6);
  RenderSettings tilted;
  tilted.width = 320;
  tilted.height = 180;
  tilted.tilt = 30.0 * kDegree;
  tilted.tilt_direction = -90.0 * kDegree;  // the eye moves toward -y: the +y edge is further
  const auto [near_edge, far_edge] = edges(render_scene(scene, tilted).camera);
  EXPECT_LT(far_edge, 0.9 * near_edge);
}

TEST(SceneRenderer, ReportsWhatFallsOutsideTheImage) {
  RenderSettings zoomed;
  zoomed.width = 320;
  zoomed.height = 180;
  zoomed.mm_per_pixel = 1.5;
  EXPECT_FALSE(render_scene(table_scene(), zoomed).everything_in_view);
  zoomed.mm_per_pixel = 4.0;
  EXPECT_TRUE(render_scene(table_scene(), zoomed).everything_in_view);
}

TEST(SceneRenderer, RefusesBadSettings) {
  const planner::Scene scene = table_scene();
  const auto refused = [&](auto change) {
    RenderSettings settings;
    settings.width = 160;
    settings.height = 90;
    change(settings);
    EXPECT_THROW(render_scene(scene, settings), std::invalid_argument);
  };
  refused([](RenderSettings& s) { s.width = 0; });
  refused([](RenderSettings& s) { s.height = -4; });
  refused([](RenderSettings& s) { s.supersampling = 0; });
  refused([](RenderSettings& s) { s.tilt = std::numeric_limits<double>::quiet_NaN(); });
  refused([](RenderSettings& s) { s.tilt = std::numbers::pi / 2.0; });
  refused([](RenderSettings& s) { s.mm_per_pixel = 0.0; });
  refused([](RenderSettings& s) { s.noise_sigma = -1.0; });
  refused([](RenderSettings& s) { s.depth_scale = 0.0; });
  refused([](RenderSettings& s) { s.light_direction = {0.0, 0.0, -1.0}; });
  refused([](RenderSettings& s) { s.intrinsics = planner::Intrinsics{-100.0, 100.0, 80.0, 45.0}; });
  refused([](RenderSettings& s) { s.colours = {Bgr{1, 2, 3}}; });
  refused([](RenderSettings& s) {
    s.camera = planner::camera_looking_at(planner::nominal_intrinsics(160, 90), {0.3, 0.2, -0.5}, {0.3, 0.2, 0.0});
  });
  refused([](RenderSettings& s) { s.markers = perception::MarkerLayout{"4X4_51", 0.05, {}}; });
  refused([](RenderSettings& s) { s.markers = perception::MarkerLayout{"4X4_50", 0.05, {{50, {0.0, 0.0}}}}; });
  refused([](RenderSettings& s) { s.markers = perception::MarkerLayout{"4X4_50", 0.05, {{1, {0.0, 0.0}}, {1, {1.0, 0.0}}}}; });
}

}  // namespace
}  // namespace pushmog::sim
