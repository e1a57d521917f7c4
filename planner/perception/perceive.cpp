// The pipeline from pixels to the object map: the workspace's region of the image, the table
// model, the foreground, touching objects split, each silhouette fitted with sub-pixel edges,
// mapped to the table and corrected for the parallax of its top, and its height measured.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "mask_geometry.hpp"
#include "outline_fit.hpp"
#include "parallax.hpp"
#include "pushmog/planner/perception.hpp"
#include "region_split.hpp"
#include "table_model.hpp"

namespace pushmog::perception {
namespace {

using planner::Vec2;

// A silhouette has its n edges and two more where the walls turn out of view.
constexpr int kMaxSilhouetteVertices = 12;
constexpr int kMaxFootprintVertices = 8;
// Outside a silhouette is table or shadow; outside a top face, often a wall a pixel or two wide.
constexpr double kSilhouetteReach = 2.5;
constexpr double kTopReach = 1.5;
// Footprint edges shorter than this (metres) are corners rounded by blur, not edges.
constexpr double kMinFootprintEdge = 0.0045;
constexpr double kMinFootprintTurn = 12.0 * CV_PI / 180.0;
// A wall's colour is the top's times a factor in this range (the light falls on it at a slant),
// within a chromaticity tolerance (a fraction of the colour's length) plus noise (grey levels).
constexpr float kDimmestWall = 0.2F;
constexpr float kBrightestWall = 0.82F;
constexpr float kWallChroma = 0.12F;
constexpr float kWallNoise = 8.0F;
// Walls are seen when at least this many of the region's pixels have a wall's colour.
constexpr int kMinWallPixels = 12;
constexpr double kMinWallFraction = 0.015;
// The region is dilated by this margin when cut from the image, so that edge profiles have
// pixels on both sides.
constexpr int kCropMargin = 6;
// Depth readings on an object's top below this count give no height.
constexpr std::size_t kMinDepthReadings = 10;
// Without depth an object's height is this uncertain before its walls are measured (metres),
// and a wall's edge is found to within this many pixels.
constexpr double kHeightPriorSigma = 0.008;
constexpr double kWallEdgeSigmaPx = 0.5;
// A calibration is the client's: the workspace's corners may land anywhere. Beyond this many
// pixels from the image's origin (the workspace reaching toward the camera's horizon) they do
// not fit the region's integer pixel arithmetic, at 4 bits below the pixel.
constexpr double kMaxCornerPixels = 1 << 20;
// A workspace narrower or lower than this in the image has no room for an object, and too
// little table for its colour model (fitted on a 4x reduced image).
constexpr int kMinWorkspacePixels = 16;

cv::Mat wrap(const ColourImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
}

Vec2 to_table(const planner::Matrix3& image_to_table, cv::Point2d p) {
  const auto q = planner::apply_homography(image_to_table, {p.x, p.y});
  return q.value_or(Vec2{std::nan(""), std::nan("")});
}

double signed_area(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i)
    twice += planner::cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  return 0.5 * twice;
}

std::vector<Vec2> counter_clockwise(std::vector<Vec2> polygon) {
  if (signed_area(polygon) < 0.0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

std::optional<Vec2> line_intersection(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const Vec2 r = b - a, s = d - c;
  const double det = planner::cross(r, s);
  if (std::abs(det) < 1e-12) return std::nullopt;
  return a + r * (planner::cross(c - a, s) / det);
}

// Corners rounded into short edges are made sharp again (the neighbouring edges extended),
// vertices that barely turn are dropped, and the least significant vertices go until at most
// kMaxFootprintVertices remain.
std::vector<Vec2> simplify_footprint(std::vector<Vec2> v) {
  bool changed = true;
  while (changed && v.size() > 3) {
    changed = false;
    const std::size_t n = v.size();
    for (std::size_t i = 0; i < n && !changed; ++i) {
      const Vec2 prev = v[(i + n - 1) % n], a = v[i], b = v[(i + 1) % n], next = v[(i + 2) % n];
      const double turn = std::abs(std::atan2(planner::cross(a - prev, b - a), planner::dot(a - prev, b - a)));
      if (turn < kMinFootprintTurn) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      } else if (planner::norm(b - a) < kMinFootprintEdge) {
        const auto corner = line_intersection(prev, a, b, next);
        if (corner && planner::norm(*corner - a) < 3.0 * kMinFootprintEdge) {
          v[i] = *corner;
        }
        v.erase(v.begin() + static_cast<std::ptrdiff_t>((i + 1) % n));
        changed = true;
      }
    }
  }
  while (v.size() > static_cast<std::size_t>(kMaxFootprintVertices)) {
    const std::size_t n = v.size();
    std::size_t weakest = 0;
    double least = 1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const double area = std::abs(planner::cross(v[i] - v[(i + n - 1) % n], v[(i + 1) % n] - v[i]));
      if (area < least) {
        least = area;
        weakest = i;
      }
    }
    v.erase(v.begin() + static_cast<std::ptrdiff_t>(weakest));
  }
  return v;
}

// Heights above the table of every pixel of `roi` with a depth reading (0 elsewhere).
cv::Mat heights_from_depth(const DepthImage& depth, const cv::Rect& roi, const planner::CameraModel& camera,
                           double scale) {
  const planner::Intrinsics& k = camera.intrinsics;
  const planner::Matrix3& r = camera.pose.rotation;
  const planner::Vec3 t = camera.pose.translation;
  // height = third row of R^T applied to (X_camera - t): the third column of R.
  const double r13 = r[2], r23 = r[5], r33 = r[8];
  const double offset = r13 * t.x + r23 * t.y + r33 * t.z;
  cv::Mat heights(roi.size(), CV_32F, cv::Scalar(0));
  for (int row = 0; row < roi.height; ++row) {
    const int v = roi.y + row;
    const std::uint16_t* values = depth.depth.data() + static_cast<std::ptrdiff_t>(v) * depth.width;
    auto* out = heights.ptr<float>(row);
    const double y = (v - k.cy) / k.fy;
    for (int col = 0; col < roi.width; ++col) {
      const int u = roi.x + col;
      if (values[u] == 0) continue;
      const double z = values[u] * scale;
      const double x = (u - k.cx) / k.fx;
      out[col] = static_cast<float>(r13 * x * z + r23 * y * z + r33 * z - offset);
    }
  }
  return heights;
}

struct TopFace {
  cv::Mat mask;        // the region's pixels that see the top face
  bool walls_visible;  // false: the whole region is the top
};

// Splits a region into its top face and its walls by brightness relative to the table: the
// top faces the light, the walls do not. Pixels go to the nearest of the top's colour, the
// walls' and the table's, so that the blend of a wall with the table is not taken for top.
TopFace top_face(const cv::Mat& region, const cv::Mat& image, const cv::Mat& table) {
  // The top's colour: the brighter half of the interior (the outline's pixels blend with the
  // table; walls are darker).
  cv::Mat interior;
  cv::erode(region, interior, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  std::vector<std::pair<float, cv::Vec3f>> inside;
  for (int r = 0; r < region.rows; ++r) {
    for (int c = 0; c < region.cols; ++c) {
      if (interior.at<std::uint8_t>(r, c) == 0) continue;
      const cv::Vec3b v = image.at<cv::Vec3b>(r, c);
      const cv::Vec3f t = table.at<cv::Vec3f>(r, c);
      inside.emplace_back((static_cast<float>(v[0] + v[1] + v[2]) + 1.0F) / (t[0] + t[1] + t[2] + 1.0F),
                          cv::Vec3f(v[0], v[1], v[2]));
    }
  }
  if (inside.empty()) return {region, false};
  const auto half = inside.begin() + static_cast<std::ptrdiff_t>(inside.size() / 2);
  std::nth_element(inside.begin(), half, inside.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  cv::Vec3f top_colour(0, 0, 0);
  for (auto it = half; it != inside.end(); ++it) top_colour += it->second;
  top_colour /= static_cast<float>(std::distance(half, inside.end()));
  const float top_norm2 = std::max(1.0F, top_colour.dot(top_colour));

  // A wall is the top's colour dimmed: Lambertian shading keeps the chromaticity.
  cv::Vec3f wall_colour(0, 0, 0);
  int walls = 0;
  for (int r = 0; r < region.rows; ++r) {
    for (int c = 0; c < region.cols; ++c) {
      if (region.at<std::uint8_t>(r, c) == 0) continue;
      const cv::Vec3b b = image.at<cv::Vec3b>(r, c);
      const cv::Vec3f v(b[0], b[1], b[2]);
      const float k = v.dot(top_colour) / top_norm2;
      if (k < kDimmestWall || k > kBrightestWall) continue;
      const cv::Vec3f off = v - k * top_colour;
      if (off.dot(off) > kWallChroma * kWallChroma * k * k * top_norm2 + kWallNoise * kWallNoise) continue;
      wall_colour += v;
      ++walls;
    }
  }
  if (walls < std::max(kMinWallPixels, static_cast<int>(kMinWallFraction * cv::countNonZero(region)))) {
    return {region, false};
  }
  wall_colour /= static_cast<float>(walls);
  cv::Mat top = cv::Mat::zeros(region.size(), CV_8U);
  for (int r = 0; r < region.rows; ++r) {
    for (int c = 0; c < region.cols; ++c) {
      if (region.at<std::uint8_t>(r, c) == 0) continue;
      const cv::Vec3b b = image.at<cv::Vec3b>(r, c);
      const cv::Vec3f v(b[0], b[1], b[2]);
      const auto squared = [&](const cv::Vec3f& other) { return (v - other).dot(v - other); };
      const float to_top = squared(top_colour);
      if (to_top < squared(wall_colour) && to_top < squared(table.at<cv::Vec3f>(r, c))) {
        top.at<std::uint8_t>(r, c) = 255;
      }
    }
  }
  // The opening cuts off the rims where a wall blends with the table.
  cv::morphologyEx(top, top, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  return {top, true};
}

// Whether each edge of the (counter-clockwise, table-frame) silhouette has table just beyond it,
// read from the foreground mask (`roi` pixels) at `reach` metres outside three points of it.
std::vector<bool> open_edges(const std::vector<Vec2>& silhouette, const cv::Mat& foreground,
                             const planner::Matrix3& table_to_image, const cv::Rect& roi, double reach) {
  std::vector<bool> open(silhouette.size(), true);
  for (std::size_t i = 0; i < silhouette.size(); ++i) {
    const Vec2 a = silhouette[i], b = silhouette[(i + 1) % silhouette.size()];
    const double length = planner::norm(b - a);
    if (length <= 0.0) continue;
    const Vec2 outward = Vec2{(b - a).y, -(b - a).x} / length;
    for (const double t : {0.25, 0.5, 0.75}) {
      const auto p = planner::apply_homography(table_to_image, a + (b - a) * t + outward * reach);
      if (!p) continue;
      const int c = static_cast<int>(std::lround(p->x)) - roi.x, r = static_cast<int>(std::lround(p->y)) - roi.y;
      if (c >= 0 && r >= 0 && c < foreground.cols && r < foreground.rows && foreground.at<std::uint8_t>(r, c) != 0) {
        open[i] = false;
      }
    }
  }
  return open;
}

// How far the nadir lies beyond the silhouette, seen from the silhouette's centre: the
// distance over which the walls show parallax. 0 or less when the object covers the nadir.
double nadir_gap(const std::vector<Vec2>& silhouette, Vec2 nadir) {
  Vec2 centre;
  for (const Vec2 p : silhouette) centre += p;
  centre = centre / static_cast<double>(silhouette.size());
  const double distance = planner::norm(nadir - centre);
  if (distance < 1e-9) return 0.0;
  const Vec2 u = (nadir - centre) / distance;
  double extent = -1e300;
  for (const Vec2 p : silhouette) extent = std::max(extent, planner::dot(p, u));
  return planner::dot(nadir, u) - extent;
}

struct Found {
  PerceivedObject object;
  cv::Point2d image_centroid;
};

}  // namespace

Perception perceive(const ColourImage& image, const DepthImage* depth, const CalibrationInput& calibration,
                    const PerceptionOptions& options) {
  return perceive(image, depth, calibrate(image, calibration), options);
}

Perception perceive(const ColourImage& image, const DepthImage* depth, const Calibration& calibration,
                    const PerceptionOptions& options) {
  if (image.width <= 0 || image.height <= 0 ||
      image.bgr.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3) {
    throw PerceptionError("image", PerceptionError::Reason::unusable, "the image buffer does not match its dimensions");
  }
  if (depth != nullptr &&
      (depth->width != image.width || depth->height != image.height ||
       depth->depth.size() != static_cast<std::size_t>(depth->width) * static_cast<std::size_t>(depth->height))) {
    throw PerceptionError("depth", PerceptionError::Reason::unusable,
                          "depth is " + std::to_string(depth->width) + "x" + std::to_string(depth->height) +
                              " but the colour image is " + std::to_string(image.width) + "x" +
                              std::to_string(image.height) + ": they must be aligned, pixel for pixel");
  }
  Perception result;
  result.calibration = calibration;
  const planner::Matrix3 table_to_image = planner::inverse(calibration.image_to_table);

  // The workspace's quadrilateral in the image.
  const Vec2 lo = options.region.min, hi = options.region.max;
  std::vector<cv::Point2d> corners;
  for (const Vec2 corner : {lo, Vec2{hi.x, lo.y}, hi, Vec2{lo.x, hi.y}}) {
    const auto p = planner::apply_homography(table_to_image, corner);
    if (!p || !(std::abs(p->x) <= kMaxCornerPixels) || !(std::abs(p->y) <= kMaxCornerPixels)) {
      throw PerceptionError("calibration", PerceptionError::Reason::unusable,
                            "the workspace does not project into the image through this calibration");
    }
    corners.emplace_back(p->x, p->y);
  }
  const cv::Rect bounds = cv::boundingRect(std::vector<cv::Point2f>(corners.begin(), corners.end()));
  const cv::Rect roi = (bounds + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(0, 0, image.width, image.height);
  if (roi.area() == 0)
    throw PerceptionError("calibration", PerceptionError::Reason::unusable, "the workspace lies outside the image");
  if (roi.width < kMinWorkspacePixels || roi.height < kMinWorkspacePixels) {
    throw PerceptionError("calibration", PerceptionError::Reason::unusable,
                          "the workspace covers only " + std::to_string(roi.width) + "x" + std::to_string(roi.height) +
                              " pixels of the image through this calibration, too few to find objects in (at least " +
                              std::to_string(kMinWorkspacePixels) + "x" + std::to_string(kMinWorkspacePixels) + ")");
  }

  const cv::Mat colour = wrap(image)(roi);
  cv::Mat region = cv::Mat::zeros(roi.size(), CV_8U);
  {
    constexpr int shift = 4;
    std::vector<cv::Point> quad;
    for (const cv::Point2d& p : corners) {
      quad.emplace_back(static_cast<int>(std::lround((p.x - roi.x) * (1 << shift))),
                        static_cast<int>(std::lround((p.y - roi.y) * (1 << shift))));
    }
    cv::fillConvexPoly(region, quad, cv::Scalar(255), cv::LINE_8, shift);
  }
  cv::Mat inner_region;
  cv::erode(region, inner_region, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));

  const TableModel table = fit_table_model(colour, region);
  cv::Mat foreground = foreground_mask(colour, table, region);
  cv::Mat heights;
  if (depth != nullptr) {
    heights = heights_from_depth(*depth, roi, calibration.camera, options.depth_scale);
  }

  const planner::Vec3 centre = calibration.camera.centre();
  const Vec2 nadir{centre.x, centre.y};
  // Pixels per square metre at the workspace centre: turns min_area into pixels.
  const Vec2 middle = (lo + hi) * 0.5;
  const auto c0 = planner::apply_homography(table_to_image, middle);
  const auto cx = planner::apply_homography(table_to_image, middle + Vec2{0.01, 0.0});
  const auto cy = planner::apply_homography(table_to_image, middle + Vec2{0.0, 0.01});
  double pixels_per_m2 = 1e6;
  if (c0 && cx && cy) pixels_per_m2 = std::abs(planner::cross(*cx - *c0, *cy - *c0)) / 1e-4;
  const double metres_per_pixel = 1.0 / std::sqrt(pixels_per_m2);
  // No object has more pixels than the region: a calibration that blows a square centimetre up
  // to millions of pixels asks for no more than that (nor one whose scale at the workspace's
  // centre is NaN: std::min keeps its first argument then).
  const double region_pixels = roi.area();
  const int min_pixels =
      std::max(12, static_cast<int>(std::min(region_pixels, 0.25 * options.min_area * pixels_per_m2)));

  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(foreground, labels, stats, centroids, 8);
  std::vector<Found> found;
  for (int label = 1; label < count; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) < min_pixels) continue;
    const cv::Rect box = cv::Rect(stats.at<int>(label, cv::CC_STAT_LEFT) - kCropMargin,
                                  stats.at<int>(label, cv::CC_STAT_TOP) - kCropMargin,
                                  stats.at<int>(label, cv::CC_STAT_WIDTH) + 2 * kCropMargin,
                                  stats.at<int>(label, cv::CC_STAT_HEIGHT) + 2 * kCropMargin) &
                         cv::Rect(0, 0, roi.width, roi.height);
    const cv::Mat blob = labels(box) == label;
    const cv::Mat blob_heights = heights.empty() ? cv::Mat() : heights(box);
    for (const cv::Mat& part : split_region(blob, colour(box), blob_heights, min_pixels)) {
      std::vector<cv::Point> contour = largest_contour(part);
      if (contour.size() < 3) continue;
      // The contour in image coordinates; edge profiles sample the whole image.
      const cv::Point offset(roi.x + box.x, roi.y + box.y);
      for (cv::Point& p : contour) p += offset;
      const auto outline = fit_outline(contour, wrap(image), kMaxSilhouetteVertices, kSilhouetteReach);
      if (!outline) continue;

      std::vector<Vec2> silhouette;
      for (const cv::Point2d& p : outline->vertices) silhouette.push_back(to_table(calibration.image_to_table, p));
      silhouette = counter_clockwise(std::move(silhouette));
      if (std::any_of(silhouette.begin(), silhouette.end(), [](Vec2 p) { return !std::isfinite(p.x + p.y); })) continue;

      PerceivedObject object;
      const TopFace top = top_face(part, colour(box), table.colour(box));
      std::vector<float> top_heights;
      if (!blob_heights.empty()) {
        for (int r = 0; r < part.rows; ++r)
          for (int c = 0; c < part.cols; ++c)
            if (top.mask.at<std::uint8_t>(r, c) != 0 && blob_heights.at<float>(r, c) > 0.0F) {
              top_heights.push_back(blob_heights.at<float>(r, c));
            }
      }
      // The parallax scale of an object `h` tall, 1 for one at the camera's height or above.
      const auto scale_of = [&](double h) { return h > 0.0 && h < centre.z ? centre.z / (centre.z - h) : 1.0; };
      // The top face's polygon, where walls show it apart from the silhouette.
      std::vector<Vec2> top_polygon;
      if (top.walls_visible) {
        std::vector<cv::Point> top_contour = largest_contour(top.mask);
        for (cv::Point& p : top_contour) p += offset;
        if (const auto top_outline = fit_outline(top_contour, wrap(image), kMaxSilhouetteVertices, kTopReach)) {
          for (const cv::Point2d& p : top_outline->vertices)
            top_polygon.push_back(to_table(calibration.image_to_table, p));
          top_polygon = counter_clockwise(std::move(top_polygon));
        }
      }
      double scale = 1.0;
      if (top_heights.size() >= kMinDepthReadings) {
        object.height = median(std::move(top_heights));
        object.height_source = PerceivedObject::HeightSource::depth;
        scale = scale_of(object.height);
      } else {
        // Without depth the walls measure the scale, well far from the nadir and poorly near
        // it, where the walls are thin; the default height's scale is the prior they are
        // weighed against, each by its inverse variance.
        const double prior = scale_of(options.default_height);
        const double prior_sigma = kHeightPriorSigma / std::max(centre.z, 1e-3);
        scale = prior;
        object.height_source = PerceivedObject::HeightSource::assumed;
        const double gap = nadir_gap(silhouette, nadir);
        if (!top_polygon.empty() && gap > 0.0) {
          const std::vector<bool> open =
              open_edges(silhouette, foreground, table_to_image, roi, 3.0 * metres_per_pixel);
          if (const auto measured = parallax_scale(silhouette, open, top_polygon, nadir)) {
            const double measured_sigma = kWallEdgeSigmaPx * metres_per_pixel / gap;
            const double w_measured = 1.0 / (measured_sigma * measured_sigma);
            const double w_prior = 1.0 / (prior_sigma * prior_sigma);
            scale = (*measured * w_measured + prior * w_prior) / (w_measured + w_prior);
            object.height_source = PerceivedObject::HeightSource::parallax;
          }
        }
        object.height = scale > 1.0 ? centre.z * (1.0 - 1.0 / scale) : options.default_height;
      }
      // The top face lies inside the silhouette: a corner of it that the silhouette's fit cut
      // off is put back before the footprint is taken from the silhouette.
      std::vector<Vec2> outline_points = silhouette;
      outline_points.insert(outline_points.end(), top_polygon.begin(), top_polygon.end());
      const std::vector<Vec2> whole = planner::convex_hull(outline_points).vertices();
      const std::vector<Vec2> footprint =
          simplify_footprint(counter_clockwise(footprint_from_silhouette(whole, nadir, scale)));
      if (footprint.size() < 3 || signed_area(footprint) < options.min_area) continue;
      // Restoring corners can leave a vertex a hair inside its neighbours' chord; the hull is
      // the convex polygon the answer promises.
      object.polygon = planner::convex_hull(footprint).vertices();

      // Confidence: the edges' contrast and how straight they are; an object cut by the
      // region's edge is only partly seen.
      double confidence =
          std::clamp(outline->contrast / 40.0, 0.0, 1.0) * (1.0 - std::min(1.0, outline->residual_px / 1.5));
      const cv::Mat touching = part & ~inner_region(box);
      if (cv::countNonZero(touching) > 0) confidence = std::min(confidence, 0.3);
      object.confidence = confidence;

      std::vector<cv::Point> simplified;
      cv::approxPolyDP(contour, simplified, 1.0, true);
      for (const cv::Point& p : simplified)
        object.contour_px.push_back({static_cast<double>(p.x), static_cast<double>(p.y)});
      const cv::Moments m = cv::moments(contour);
      const cv::Point2d image_centroid =
          m.m00 > 0 ? cv::Point2d(m.m10 / m.m00, m.m01 / m.m00) : cv::Point2d(contour[0]);
      found.push_back({std::move(object), image_centroid});
      if (found.size() > options.max_objects) {
        throw PerceptionError("image", PerceptionError::Reason::unusable,
                              "more than " + std::to_string(options.max_objects) + " objects found");
      }
    }
  }
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    return a.image_centroid.y != b.image_centroid.y ? a.image_centroid.y < b.image_centroid.y
                                                    : a.image_centroid.x < b.image_centroid.x;
  });
  for (std::size_t i = 0; i < found.size(); ++i) {
    found[i].object.id = std::string("p").append(std::to_string(i + 1));
    result.objects.push_back(std::move(found[i].object));
  }
  return result;
}

}  // namespace pushmog::perception
