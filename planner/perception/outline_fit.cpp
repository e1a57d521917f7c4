#include "outline_fit.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mask_geometry.hpp"

namespace pushmog::perception {
namespace {

// The profile across an edge runs from `outside_reach` pixels outside the coarse edge to
// kInside inside it: the mask's boundary is within a pixel or two of the true edge.
constexpr double kInside = 2.0;
constexpr double kStep = 0.25;
// Below this colour difference across an edge (grey levels) there is no edge to find: the
// coarse edge stands.
constexpr double kMinContrast = 15.0;
// Crossings further than this from their line are outliers (a neighbour's corner, noise).
constexpr double kMaxResidual = 0.75;
// A refined vertex that moved further than this from the coarse one is not trusted.
constexpr double kMaxVertexShift = 3.0;
constexpr double kMinTurn = 4.0 * CV_PI / 180.0;
// Unrefined edges shorter than this are rounded corners, which may be restored by extending
// their neighbours by up to kMaxTipExtension (pixels).
constexpr double kShortEdge = 5.0;
constexpr double kMaxTipExtension = 10.0;
constexpr double kMinEdge = 1.5;

cv::Vec3d sample(const cv::Mat& image, cv::Point2d p) {
  // OpenCV's convention: pixel (c, r) is centred on the point (c, r).
  const double x = std::clamp(p.x, 0.0, image.cols - 1.001);
  const double y = std::clamp(p.y, 0.0, image.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const int x1 = std::min(x0 + 1, image.cols - 1), y1 = std::min(y0 + 1, image.rows - 1);
  const auto at = [&](int r, int c) {
    const cv::Vec3b v = image.at<cv::Vec3b>(r, c);
    return cv::Vec3d(v[0], v[1], v[2]);
  };
  return (at(y0, x0) * (1 - fx) + at(y0, x1) * fx) * (1 - fy) + (at(y1, x0) * (1 - fx) + at(y1, x1) * fx) * fy;
}

struct Line {
  cv::Point2d point;
  cv::Point2d direction;  // unit
};

std::optional<cv::Point2d> intersect(const Line& a, const Line& b) {
  const double det = a.direction.x * b.direction.y - a.direction.y * b.direction.x;
  if (std::abs(det) < std::sin(2.0 * CV_PI / 180.0)) return std::nullopt;
  const cv::Point2d d = b.point - a.point;
  const double t = (d.x * b.direction.y - d.y * b.direction.x) / det;
  return a.point + t * a.direction;
}

// Total least squares through the points; the outliers beyond kMaxResidual are dropped once.
std::optional<Line> fit_line(std::vector<cv::Point2d> points, double& residual_sum, std::size_t& residual_count) {
  for (int round = 0; round < 2; ++round) {
    if (points.size() < 3) return std::nullopt;
    cv::Point2d mean(0, 0);
    for (const auto& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (const auto& p : points) {
      const cv::Point2d d = p - mean;
      sxx += d.x * d.x;
      sxy += d.x * d.y;
      syy += d.y * d.y;
    }
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    const Line line{mean, {std::cos(angle), std::sin(angle)}};
    const cv::Point2d normal(-line.direction.y, line.direction.x);
    std::vector<cv::Point2d> kept;
    double squared = 0.0;
    for (const auto& p : points) {
      const double r = (p - mean).dot(normal);
      if (std::abs(r) <= kMaxResidual) {
        kept.push_back(p);
        squared += r * r;
      }
    }
    if (round == 1 || kept.size() == points.size()) {
      residual_sum += squared;
      residual_count += kept.size();
      return line;
    }
    points = std::move(kept);
  }
  return std::nullopt;
}

double turn_angle(cv::Point2d prev, cv::Point2d at, cv::Point2d next) {
  const cv::Point2d a = at - prev, b = next - at;
  return std::abs(std::atan2(a.x * b.y - a.y * b.x, a.dot(b)));
}

// Drops vertices that are too close to the previous one or barely turn the outline.
std::vector<cv::Point2d> tidy(std::vector<cv::Point2d> v) {
  bool changed = true;
  while (changed && v.size() > 3) {
    changed = false;
    for (std::size_t i = 0; i < v.size() && v.size() > 3; ++i) {
      const cv::Point2d prev = v[(i + v.size() - 1) % v.size()], next = v[(i + 1) % v.size()];
      if (cv::norm(v[i] - prev) < kMinEdge || turn_angle(prev, v[i], next) < kMinTurn) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return v;
}

}  // namespace

std::optional<Outline> fit_outline(const std::vector<cv::Point>& contour, const cv::Mat& image, int max_vertices,
                                   double outside_reach) {
  if (contour.size() < 3) return std::nullopt;
  std::vector<cv::Point> hull;
  cv::convexHull(contour, hull);
  const double area = cv::contourArea(hull);
  if (area < 9.0) return std::nullopt;
  std::vector<cv::Point> coarse_int;
  double epsilon = std::max(1.0, 0.04 * std::sqrt(area));
  cv::approxPolyDP(hull, coarse_int, epsilon, true);
  while (static_cast<int>(coarse_int.size()) > max_vertices) {
    epsilon *= 1.25;
    cv::approxPolyDP(hull, coarse_int, epsilon, true);
  }
  if (coarse_int.size() < 3) return std::nullopt;
  std::vector<cv::Point2d> coarse;
  cv::Point2d centroid(0, 0);
  for (const cv::Point& p : coarse_int) {
    coarse.emplace_back(p.x, p.y);
    centroid += coarse.back();
  }
  centroid /= static_cast<double>(coarse.size());

  const std::size_t n = coarse.size();
  std::vector<std::optional<Line>> lines(n);
  std::vector<double> contrasts;
  double residual_sum = 0.0;
  std::size_t residual_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2d a = coarse[i], b = coarse[(i + 1) % n];
    const double length = cv::norm(b - a);
    if (length < 4.0) continue;
    const cv::Point2d t = (b - a) / length;
    cv::Point2d normal(-t.y, t.x);
    if (normal.dot((a + b) * 0.5 - centroid) < 0) normal = -normal;
    std::vector<cv::Point2d> crossings;
    for (double s = 0.15 * length; s <= 0.85 * length; s += 1.0) {
      const cv::Point2d p = a + s * t;
      const cv::Vec3d outside = sample(image, p + outside_reach * normal);
      const double full = cv::norm(sample(image, p - kInside * normal) - outside);
      if (full < kMinContrast) continue;
      contrasts.push_back(full);
      double previous_d = outside_reach, previous_g = 0.0;
      for (double d = outside_reach - kStep; d >= -kInside - 1e-9; d -= kStep) {
        const double g = cv::norm(sample(image, p + d * normal) - outside);
        if (g >= 0.5 * full) {
          const double f = (0.5 * full - previous_g) / std::max(1e-9, g - previous_g);
          crossings.push_back(p + (previous_d + f * (d - previous_d)) * normal);
          break;
        }
        previous_d = d;
        previous_g = g;
      }
    }
    lines[i] = fit_line(std::move(crossings), residual_sum, residual_count);
  }
  // Edges without a refined line keep the coarse one.
  std::vector<bool> refined(n);
  for (std::size_t i = 0; i < n; ++i) {
    refined[i] = lines[i].has_value();
    if (lines[i]) continue;
    const cv::Point2d a = coarse[i], b = coarse[(i + 1) % n];
    const double length = std::max(1e-9, cv::norm(b - a));
    lines[i] = Line{a, (b - a) / length};
  }
  std::vector<cv::Point2d> vertices(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Vertex i joins edge i-1 and edge i.
    const auto corner = intersect(*lines[(i + n - 1) % n], *lines[i]);
    vertices[i] = corner && cv::norm(*corner - coarse[i]) <= kMaxVertexShift ? *corner : coarse[i];
  }
  // A corner that the mask rounded off (an acute tip, thinned by blur and by the masks'
  // openings) comes back as a short unrefined edge: the refined edges either side are
  // extended to meet instead.
  for (std::size_t i = 0; i < vertices.size() && vertices.size() > 3;) {
    const std::size_t m = vertices.size();
    const std::size_t next = (i + 1) % m;
    if (!refined[i] && refined[(i + m - 1) % m] && refined[next] &&
        cv::norm(vertices[next] - vertices[i]) < kShortEdge) {
      const auto corner = intersect(*lines[(i + m - 1) % m], *lines[next]);
      if (corner && cv::norm(*corner - 0.5 * (vertices[i] + vertices[next])) < kMaxTipExtension) {
        vertices[i] = *corner;
        vertices.erase(vertices.begin() + static_cast<std::ptrdiff_t>(next));
        lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
        refined.erase(refined.begin() + static_cast<std::ptrdiff_t>(i));
        if (next == 0) i = 0;
        continue;
      }
    }
    ++i;
  }
  Outline outline;
  outline.vertices = tidy(std::move(vertices));
  if (outline.vertices.size() < 3) return std::nullopt;
  outline.residual_px = residual_count == 0 ? 0.0 : std::sqrt(residual_sum / static_cast<double>(residual_count));
  outline.contrast = median(std::move(contrasts));
  return outline;
}

}  // namespace pushmog::perception
