// The picture is composed in two layers at the supersampled resolution: the table (with the
// markers) and the objects, each sampled at sub-pixel centres. Both are averaged down to the
// output resolution, where the smooth terms are applied: the soft shadows darken the table
// layer only, and the lighting gradient and vignette the sum. Shadows and lighting vary over many
// pixels, so applying them after the averaging changes nothing visible, and it spares blurring
// and multiplying images nine times the size.
#include "pushmog/sim/scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "markers.hpp"
#include "palette.hpp"
#include "raster.hpp"

namespace pushmog::sim {
namespace {

using planner::CameraModel;
using planner::Vec2;
using planner::Vec3;

constexpr int kMaxSide = 8192;
constexpr int kMaxSupersampling = 8;
constexpr std::int64_t kMaxSamples = std::int64_t{1} << 26;  // supersampled pixels: ~0.7 GB of buffers
constexpr double kMaxBlurPixels = 50.0;
constexpr double kMaxShadowSoftness = 0.05;
// Faces are clipped this far (m) in front of the centre of projection.
constexpr double kNearPlane = 1e-3;

[[noreturn]] void bad(const std::string& message) { throw std::invalid_argument(message); }

void require(bool ok, const std::string& message) {
  if (!ok) bad(message);
}

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_intrinsics(const planner::Intrinsics& k, const std::string& name) {
  require(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0.0 && k.fy > 0.0,
          name + ": the focal lengths must be positive");
  require(std::isfinite(k.cx) && std::isfinite(k.cy), name + ": the principal point must be finite");
}

void check_settings(const planner::Scene& scene, const RenderSettings& s) {
  require(s.width > 0 && s.height > 0 && s.width <= kMaxSide && s.height <= kMaxSide,
          "width and height must be 1-" + std::to_string(kMaxSide) + " pixels");
  require(s.supersampling >= 1 && s.supersampling <= kMaxSupersampling,
          "supersampling must be 1-" + std::to_string(kMaxSupersampling));
  require(std::int64_t{s.width} * s.height * s.supersampling * s.supersampling <= kMaxSamples,
          "width x height x supersampling^2 must not exceed " + std::to_string(kMaxSamples) + " samples");
  if (s.intrinsics) check_intrinsics(*s.intrinsics, "intrinsics");
  if (s.camera) {
    check_intrinsics(s.camera->intrinsics, "camera.intrinsics");
    const auto& r = s.camera->pose.rotation;
    require(std::all_of(r.begin(), r.end(), [](double v) { return std::isfinite(v); }) &&
                finite(s.camera->pose.translation),
            "camera.pose must be finite");
    require(s.camera->centre().z > 0.0, "the camera must be above the table");
  } else {
    require(std::isfinite(s.mm_per_pixel) && s.mm_per_pixel > 0.0, "mm_per_pixel must be positive");
    require(std::isfinite(s.tilt) && std::abs(s.tilt) < std::numbers::pi / 2.0,
            "tilt must be finite and less than 90 degrees");
    require(std::isfinite(s.tilt_direction), "tilt_direction must be finite");
  }
  require(std::isfinite(s.light_gradient) && s.light_gradient >= 0.0 && s.light_gradient < 2.0,
          "light_gradient must be in [0, 2)");
  require(std::isfinite(s.vignette) && s.vignette >= 0.0 && s.vignette < 1.0, "vignette must be in [0, 1)");
  require(finite(s.light_direction) && s.light_direction.z > 0.0, "light_direction must point up (z > 0)");
  require(std::isfinite(s.ambient) && s.ambient >= 0.0 && s.ambient <= 1.0, "ambient must be in [0, 1]");
  require(std::isfinite(s.shadow_strength) && s.shadow_strength >= 0.0 && s.shadow_strength <= 1.0,
          "shadow_strength must be in [0, 1]");
  require(std::isfinite(s.shadow_softness) && s.shadow_softness >= 0.0 && s.shadow_softness <= kMaxShadowSoftness,
          "shadow_softness must be in [0, " + std::to_string(kMaxShadowSoftness) + "] m");
  require(std::isfinite(s.blur_sigma) && s.blur_sigma >= 0.0 && s.blur_sigma <= kMaxBlurPixels,
          "blur_sigma must be in [0, " + std::to_string(kMaxBlurPixels) + "] pixels");
  require(std::isfinite(s.noise_sigma) && s.noise_sigma >= 0.0, "noise_sigma must be non-negative");
  require(std::isfinite(s.depth_scale) && s.depth_scale > 0.0, "depth_scale must be positive");
  require(std::isfinite(s.depth_noise) && s.depth_noise >= 0.0, "depth_noise must be non-negative");
  require(s.colours.empty() || s.colours.size() == scene.objects.size(),
          "colours must name one colour per object (" + std::to_string(scene.objects.size()) + ")");
  const planner::Workspace& w = scene.workspace;
  require(std::isfinite(w.min.x) && std::isfinite(w.min.y) && std::isfinite(w.max.x) && std::isfinite(w.max.y) &&
              w.min.x < w.max.x && w.min.y < w.max.y,
          "the scene's workspace must be a finite box");
}

Vec2 workspace_centre(const planner::Workspace& w) { return (w.min + w.max) * 0.5; }

CameraModel make_camera(const planner::Scene& scene, const RenderSettings& s) {
  if (s.camera) return *s.camera;
  const planner::Intrinsics k = s.intrinsics.value_or(planner::nominal_intrinsics(s.width, s.height));
  const Vec2 target = workspace_centre(scene.workspace);
  const double height = k.fx * s.mm_per_pixel / 1000.0;
  const Vec2 eye = target + planner::unit_vector(s.tilt_direction) * (height * std::tan(s.tilt));
  return planner::camera_looking_at(k, {eye.x, eye.y, height}, {target.x, target.y, 0.0});
}

// 1/depth over an image, a * u + b * v + c: exact for a plane, whose points' inverse depth is
// affine in the pixel coordinates.
struct InverseDepth {
  double a = 0.0, b = 0.0, c = 0.0;
  double at(double u, double v) const { return a * u + b * v + c; }
};

// The camera at `scale` times its resolution: pixel p of the output is the block of samples
// centred on scale * p + (scale - 1) / 2, which cv::resize(INTER_AREA) averages back into p.
class View {
 public:
  View(const CameraModel& camera, int scale)
      : camera_(camera), scale_(scale), offset_(0.5 * (scale - 1)) {}

  // The corners' image, clipped to the part in front of the camera.
  std::vector<Vec2> polygon(std::span<const Vec3> corners) const {
    std::vector<Vec3> in_camera;
    in_camera.reserve(corners.size());
    for (const Vec3& p : corners) in_camera.push_back(to_camera(p));
    const std::vector<Vec3> clipped =
        raster::clip(std::span<const Vec3>(in_camera), [](const Vec3& p) { return p.z - kNearPlane; });
    const planner::Intrinsics& k = camera_.intrinsics;
    std::vector<Vec2> out;
    out.reserve(clipped.size());
    for (const Vec3& p : clipped) {
      out.push_back({scale_ * (k.fx * p.x / p.z + k.cx) + offset_, scale_ * (k.fy * p.y / p.z + k.cy) + offset_});
    }
    return out;
  }

  // Of the plane normal . X = offset (table frame); nullopt when it passes through the camera.
  std::optional<InverseDepth> inverse_depth(Vec3 normal, double offset) const {
    const Vec3 n = planner::multiply(camera_.pose.rotation, normal);
    const Vec3 t = camera_.pose.translation;
    const double d = offset + n.x * t.x + n.y * t.y + n.z * t.z;
    if (!(std::abs(d) > 1e-12)) return std::nullopt;
    const planner::Intrinsics& k = camera_.intrinsics;
    const double a = n.x / (k.fx * d), b = n.y / (k.fy * d), c = n.z / d - a * k.cx - b * k.cy;
    return InverseDepth{a / scale_, b / scale_, c - (a + b) * offset_ / scale_};
  }

 private:
  Vec3 to_camera(Vec3 p) const {
    const Vec3 r = planner::multiply(camera_.pose.rotation, p);
    const Vec3 t = camera_.pose.translation;
    return {r.x + t.x, r.y + t.y, r.z + t.z};
  }

  const CameraModel& camera_;
  double scale_;
  double offset_;
};

// A planar convex face of a prism: normal . X = offset on it (table frame).
struct Face {
  std::vector<Vec3> corners;
  Vec3 normal;
  double offset = 0.0;
  cv::Vec3b colour;
};

Vec3 unit(Vec3 v) {
  const double length = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return {v.x / length, v.y / length, v.z / length};
}

cv::Vec3b shaded(const Bgr& colour, double factor) {
  return {cv::saturate_cast<std::uint8_t>(colour[0] * factor), cv::saturate_cast<std::uint8_t>(colour[1] * factor),
          cv::saturate_cast<std::uint8_t>(colour[2] * factor)};
}

// The top (when the camera is above it) and the walls that face the camera: the others are
// hidden by the prism itself. Walls are lit relative to the horizontal faces' full light.
std::vector<Face> visible_faces(const planner::Scene& scene, const std::vector<Bgr>& colours, Vec3 eye,
                                const RenderSettings& s) {
  const Vec3 light = unit(s.light_direction);
  const double horizontal_light = s.ambient + (1.0 - s.ambient) * light.z;
  std::vector<Face> faces;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const planner::Object& object = scene.objects[i];
    const std::vector<Vec2>& v = object.polygon.vertices();
    const double h = object.height;
    if (eye.z > h) {
      Face top{{}, {0.0, 0.0, 1.0}, h, shaded(colours[i], 1.0)};
      for (const Vec2& p : v) top.corners.push_back({p.x, p.y, h});
      faces.push_back(std::move(top));
    }
    for (std::size_t k = 0; k < v.size(); ++k) {
      const Vec2 a = v[k], b = v[(k + 1) % v.size()];
      const Vec2 outward = Vec2{b.y - a.y, a.x - b.x} / planner::norm(b - a);  // counter-clockwise outline
      if (!(planner::dot(Vec2{eye.x, eye.y} - a, outward) > 0.0)) continue;
      const double lambert = std::max(0.0, outward.x * light.x + outward.y * light.y);
      const double factor = (s.ambient + (1.0 - s.ambient) * lambert) / horizontal_light;
      faces.push_back({{{a.x, a.y, 0.0}, {b.x, b.y, 0.0}, {b.x, b.y, h}, {a.x, a.y, h}},
                       {outward.x, outward.y, 0.0},
                       planner::dot(outward, a),
                       shaded(colours[i], factor)});
    }
  }
  return faces;
}

// Scan-converts the faces with a z-buffer of inverse depths (0: none yet), calling
// paint(row, column, face) wherever a face is the nearest so far.
template <typename Paint>
void rasterise(const std::vector<Face>& faces, const View& view, cv::Mat& inverse_depth, Paint&& paint) {
  for (const Face& face : faces) {
    const std::optional<InverseDepth> plane = view.inverse_depth(face.normal, face.offset);
    if (!plane) continue;
    const std::vector<Vec2> polygon = view.polygon(face.corners);
    raster::scan_convex(polygon, inverse_depth.cols, inverse_depth.rows, [&](int row, int begin, int end) {
      float* z = inverse_depth.ptr<float>(row);
      for (int column = begin; column < end; ++column) {
        const auto iz = static_cast<float>(plane->at(column, row));
        if (iz > z[column]) {
          z[column] = iz;
          paint(row, column, face);
        }
      }
    });
  }
}

std::vector<Vec3> on_table(std::span<const Vec2> points) {
  std::vector<Vec3> out;
  for (const Vec2& p : points) out.push_back({p.x, p.y, 0.0});
  return out;
}

void fill(cv::Mat& image, const View& view, std::span<const Vec2> table_polygon, const cv::Vec3b& colour) {
  const std::vector<Vec3> corners = on_table(table_polygon);
  raster::scan_convex(view.polygon(corners), image.cols, image.rows, [&](int row, int begin, int end) {
    auto* pixels = image.ptr<cv::Vec3b>(row);
    std::fill(pixels + begin, pixels + end, colour);
  });
}

cv::Vec3b to_vec(const Bgr& c) { return {c[0], c[1], c[2]}; }

// The table, black where the pixel's ray misses it (above the horizon), and the markers.
cv::Mat table_layer(const View& view, cv::Size size, const std::vector<MarkerQuads>& markers,
                    const RenderSettings& s) {
  cv::Mat table(size, CV_8UC3, cv::Scalar(s.table_colour[0], s.table_colour[1], s.table_colour[2]));
  const InverseDepth plane = *view.inverse_depth({0.0, 0.0, 1.0}, 0.0);
  const double right = size.width - 0.5, bottom = size.height - 0.5;
  const std::vector<Vec2> frame{{-0.5, -0.5}, {right, -0.5}, {right, bottom}, {-0.5, bottom}};
  const std::vector<Vec2> sky =
      raster::clip(std::span<const Vec2>(frame), [&](const Vec2& p) { return -plane.at(p.x, p.y); });
  raster::scan_convex(sky, size.width, size.height, [&](int row, int begin, int end) {
    auto* pixels = table.ptr<cv::Vec3b>(row);
    std::fill(pixels + begin, pixels + end, cv::Vec3b(0, 0, 0));
  });
  for (const MarkerQuads& marker : markers) {
    fill(table, view, marker.paper, to_vec(s.paper_colour));
    for (const TableQuad& cell : marker.ink) fill(table, view, cell, to_vec(s.ink_colour));
  }
  return table;
}

// Where the table is in shadow (0-1) at the output resolution, edges softened.
cv::Mat shadow_map(const planner::Scene& scene, const CameraModel& camera, const RenderSettings& s) {
  const View view(camera, s.supersampling);
  cv::Mat mask(s.height * s.supersampling, s.width * s.supersampling, CV_8U, cv::Scalar(0));
  const Vec3 light = unit(s.light_direction);
  for (const planner::Object& object : scene.objects) {
    const Vec2 cast{-object.height * light.x / light.z, -object.height * light.y / light.z};
    std::vector<Vec2> points = object.polygon.vertices();
    for (const Vec2& p : object.polygon.vertices()) points.push_back(p + cast);
    const std::vector<Vec3> outline = on_table(planner::convex_hull(points).vertices());
    raster::scan_convex(view.polygon(outline), mask.cols, mask.rows, [&](int row, int begin, int end) {
      std::fill(mask.ptr<std::uint8_t>(row) + begin, mask.ptr<std::uint8_t>(row) + end, std::uint8_t{255});
    });
  }
  cv::Mat coarse, shadow;
  cv::resize(mask, coarse, cv::Size(s.width, s.height), 0.0, 0.0, cv::INTER_AREA);
  coarse.convertTo(shadow, CV_32F, 1.0 / 255.0);
  // Softness is a length on the table: in pixels at the workspace's distance.
  const Vec2 c = workspace_centre(scene.workspace);
  const Vec3 eye = camera.centre();
  const double distance = std::sqrt((eye.x - c.x) * (eye.x - c.x) + (eye.y - c.y) * (eye.y - c.y) + eye.z * eye.z);
  const double sigma = std::min(s.shadow_softness * camera.intrinsics.fx / distance, kMaxBlurPixels);
  if (sigma > 0.0) cv::GaussianBlur(shadow, shadow, cv::Size(0, 0), sigma);
  return shadow;
}

// The brightness of the light at each output pixel: the gradient across the workspace at the
// table point the pixel sees, times the vignette.
cv::Mat light_map(const planner::Scene& scene, const CameraModel& camera, const RenderSettings& s) {
  const planner::Matrix3 image_to_table = planner::inverse(camera.plane_to_image(0.0));
  const Vec3 light = unit(s.light_direction);
  const double horizontal = std::hypot(light.x, light.y);
  const Vec2 toward = horizontal > 1e-9 ? Vec2{light.x / horizontal, light.y / horizontal} : Vec2{1.0, 0.0};
  const planner::Workspace& w = scene.workspace;
  const double half_extent = 0.5 * (std::abs(toward.x) * (w.max.x - w.min.x) + std::abs(toward.y) * (w.max.y - w.min.y));
  const Vec2 centre = workspace_centre(w);
  const planner::Intrinsics& k = camera.intrinsics;
  double corner_squared = 0.0;
  for (const double x : {-0.5, s.width - 0.5}) {
    for (const double y : {-0.5, s.height - 0.5}) {
      corner_squared = std::max(corner_squared, (x - k.cx) * (x - k.cx) + (y - k.cy) * (y - k.cy));
    }
  }
  cv::Mat map(s.height, s.width, CV_32F);
  for (int row = 0; row < s.height; ++row) {
    auto* out = map.ptr<float>(row);
    for (int column = 0; column < s.width; ++column) {
      double gradient = 1.0;
      const Vec2 pixel{static_cast<double>(column), static_cast<double>(row)};
      if (const std::optional<Vec2> p = planner::apply_homography(image_to_table, pixel)) {
        // Levelled off further out, or a view reaching to the horizon would run to black and white.
        const double along = std::clamp(planner::dot(*p - centre, toward) / half_extent, -2.0, 2.0);
        gradient = 1.0 + 0.5 * s.light_gradient * along;
      }
      const double r2 = (column - k.cx) * (column - k.cx) + (row - k.cy) * (row - k.cy);
      out[column] = static_cast<float>(gradient * (1.0 - s.vignette * r2 / corner_squared));
    }
  }
  return map;
}

cv::Mat colour_image(const planner::Scene& scene, const CameraModel& camera, const std::vector<Face>& faces,
                     const std::vector<MarkerQuads>& markers, const RenderSettings& s) {
  const View view(camera, s.supersampling);
  const cv::Size samples(s.width * s.supersampling, s.height * s.supersampling);
  cv::Mat table = table_layer(view, samples, markers, s);
  cv::Mat objects(samples, CV_8UC3, cv::Scalar::all(0));
  cv::Mat inverse_depth(samples, CV_32F, cv::Scalar(0));
  rasterise(faces, view, inverse_depth, [&](int row, int column, const Face& face) {
    objects.at<cv::Vec3b>(row, column) = face.colour;
    table.at<cv::Vec3b>(row, column) = cv::Vec3b(0, 0, 0);
  });
  const cv::Size size(s.width, s.height);
  cv::Mat table_small, objects_small;
  cv::resize(table, table_small, size, 0.0, 0.0, cv::INTER_AREA);
  cv::resize(objects, objects_small, size, 0.0, 0.0, cv::INTER_AREA);
  const cv::Mat shadow = shadow_map(scene, camera, s);
  const cv::Mat light = light_map(scene, camera, s);
  cv::Mat image(size, CV_32FC3);
  for (int row = 0; row < s.height; ++row) {
    const auto* t = table_small.ptr<cv::Vec3b>(row);
    const auto* o = objects_small.ptr<cv::Vec3b>(row);
    const auto* shade = shadow.ptr<float>(row);
    const auto* l = light.ptr<float>(row);
    auto* out = image.ptr<cv::Vec3f>(row);
    for (int column = 0; column < s.width; ++column) {
      const float lit_table = 1.0f - static_cast<float>(s.shadow_strength) * shade[column];
      for (int c = 0; c < 3; ++c) out[column][c] = (o[column][c] + t[column][c] * lit_table) * l[column];
    }
  }
  if (s.blur_sigma > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), s.blur_sigma);
  if (s.noise_sigma > 0.0) {
    cv::Mat noise(size, CV_32FC3);
    cv::RNG rng(s.seed);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0.0), cv::Scalar::all(s.noise_sigma));
    image += noise;
  }
  cv::Mat bytes;
  image.convertTo(bytes, CV_8UC3);
  return bytes;
}

// The nearest surface at each pixel centre, its depth exact from its plane.
cv::Mat depth_image(const CameraModel& camera, const std::vector<Face>& faces, const RenderSettings& s) {
  const View view(camera, 1);
  cv::Mat inverse_depth(s.height, s.width, CV_32F, cv::Scalar(0));
  rasterise(faces, view, inverse_depth, [](int, int, const Face&) {});
  const InverseDepth table = *view.inverse_depth({0.0, 0.0, 1.0}, 0.0);
  cv::Mat noise(s.height, s.width, CV_64F, cv::Scalar(0));
  if (s.depth_noise > 0.0) {
    // Its own stream, so that asking for depth leaves the colour image as it was.
    cv::RNG rng(mix_seed(s.seed, 1));
    rng.fill(noise, cv::RNG::NORMAL, 0.0, s.depth_noise);
  }
  cv::Mat depth(s.height, s.width, CV_16U);
  for (int row = 0; row < s.height; ++row) {
    const auto* iz = inverse_depth.ptr<float>(row);
    const auto* n = noise.ptr<double>(row);
    auto* out = depth.ptr<std::uint16_t>(row);
    for (int column = 0; column < s.width; ++column) {
      // Faces store float inverse depths; the table's is recomputed in double.
      const double inverse = iz[column] > 0.0f ? iz[column] : table.at(column, row);
      const double units = inverse > 0.0 ? std::round((1.0 / inverse + n[column]) / s.depth_scale) : 0.0;
      out[column] = units >= 1.0 && units <= 65535.0 ? static_cast<std::uint16_t>(units) : std::uint16_t{0};
    }
  }
  return depth;
}

bool everything_in_view(const planner::Scene& scene, const CameraModel& camera, const std::vector<MarkerQuads>& markers,
                        const RenderSettings& s) {
  std::vector<Vec3> points;
  double top = 0.0;
  for (const planner::Object& object : scene.objects) top = std::max(top, object.height);
  const planner::Workspace& w = scene.workspace;
  for (const double z : {0.0, top}) {
    for (const Vec2 p : {w.min, Vec2{w.max.x, w.min.y}, w.max, Vec2{w.min.x, w.max.y}}) points.push_back({p.x, p.y, z});
  }
  for (const MarkerQuads& marker : markers) {
    for (const Vec2& p : marker.paper) points.push_back({p.x, p.y, 0.0});
  }
  return std::all_of(points.begin(), points.end(), [&](const Vec3& p) {
    const std::optional<Vec2> pixel = camera.project(p);
    return pixel && pixel->x >= -0.5 && pixel->y >= -0.5 && pixel->x <= s.width - 0.5 && pixel->y <= s.height - 0.5;
  });
}

}  // namespace

Rendering render_scene(const planner::Scene& scene, const RenderSettings& settings) {
  check_settings(scene, settings);
  Rendering out;
  out.camera = make_camera(scene, settings);
  out.markers = settings.markers.value_or(perception::default_marker_layout(scene.workspace));
  const std::vector<MarkerQuads> markers = marker_quads(out.markers);
  out.colours = settings.colours.empty() ? palette(scene.objects.size(), settings.seed) : settings.colours;
  const std::vector<Face> faces = visible_faces(scene, out.colours, out.camera.centre(), settings);

  const cv::Mat colour = colour_image(scene, out.camera, faces, markers, settings);
  out.colour = {settings.width, settings.height, std::vector<std::uint8_t>(colour.datastart, colour.dataend)};
  if (settings.depth) {
    const cv::Mat depth = depth_image(out.camera, faces, settings);
    out.depth = perception::DepthImage{settings.width, settings.height,
                                       std::vector<std::uint16_t>(depth.ptr<std::uint16_t>(), depth.ptr<std::uint16_t>() + depth.total())};
  }
  out.everything_in_view = everything_in_view(scene, out.camera, markers, settings);
  return out;
}

}  // namespace pushmog::sim
