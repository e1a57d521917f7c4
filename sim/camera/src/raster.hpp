// Exact scan conversion of convex polygons, and clipping them by a half-space. Pixel (i, j)'s
// centre is at (i, j); a pixel belongs to a polygon when its centre does, with the left and top
// edges inside and the right and bottom edges outside, so that polygons sharing an edge cover
// each pixel once and nothing is grown or shrunk (cv::fillConvexPoly also draws the outline).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "pushmog/planner/camera_model.hpp"
#include "pushmog/planner/geometry.hpp"

namespace pushmog::sim::raster {

inline planner::Vec2 lerp(planner::Vec2 a, planner::Vec2 b, double t) { return a + (b - a) * t; }
inline planner::Vec3 lerp(planner::Vec3 a, planner::Vec3 b, double t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
}

// The part of a convex polygon where value(point) >= 0, for an affine `value` (Sutherland-Hodgman
// against one plane): still convex.
template <typename Point, typename Value>
std::vector<Point> clip(std::span<const Point> polygon, Value&& value) {
  std::vector<Point> out;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % n];
    const double va = value(a), vb = value(b);
    if (va >= 0.0) out.push_back(a);
    if ((va >= 0.0) != (vb >= 0.0)) out.push_back(lerp(a, b, va / (va - vb)));
  }
  return out;
}

// Calls span(row, begin, end) for every image row with the pixels [begin, end) whose centres the
// convex polygon covers, inside a width x height image.
template <typename Span>
void scan_convex(std::span<const planner::Vec2> polygon, int width, int height, Span&& span) {
  if (polygon.size() < 3) return;
  double top = std::numeric_limits<double>::infinity(), bottom = -top;
  for (const planner::Vec2& p : polygon) {
    top = std::min(top, p.y);
    bottom = std::max(bottom, p.y);
  }
  // Clamped before the conversion to int, which a far-off vertex would overflow.
  const auto row = [height](double y) { return static_cast<int>(std::ceil(std::clamp(y, -1.0, height + 1.0))); };
  const int row_begin = std::max(0, row(top));
  const int row_end = std::min(height, row(bottom));
  const std::size_t n = polygon.size();
  for (int r = row_begin; r < row_end; ++r) {
    const double y = r;
    double left = std::numeric_limits<double>::infinity(), right = -left;
    for (std::size_t i = 0; i < n; ++i) {
      const planner::Vec2 a = polygon[i], b = polygon[(i + 1) % n];
      if (a.y == b.y || y < std::min(a.y, b.y) || y > std::max(a.y, b.y)) continue;
      const double x = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
      left = std::min(left, x);
      right = std::max(right, x);
    }
    if (!(left < right)) continue;
    const auto column = [width](double x) { return static_cast<int>(std::ceil(std::clamp(x, -1.0, width + 1.0))); };
    const int begin = std::max(0, column(left));
    const int end = std::min(width, column(right));
    if (begin < end) span(r, begin, end);
  }
}

}  // namespace pushmog::sim::raster
