// Planar geometry of convex polygons in the table frame (metres, radians, counter-clockwise).
//
// Everything here is plain double-precision code on the hot path. Each query documents its
// tolerance; tests/unit/geometry_exact_test.cpp checks them against CGAL's exact kernels.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pushmog::planner {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  constexpr Vec2& operator-=(Vec2 o) { x -= o.x; y -= o.y; return *this; }
  constexpr bool operator==(const Vec2&) const = default;
};

constexpr Vec2 operator*(double s, Vec2 v) { return v * s; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
// Rotated by +90 degrees.
constexpr Vec2 perp(Vec2 v) { return {-v.y, v.x}; }
// Plain sqrt, not hypot: coordinates are bounded (metres on a table) and hypot is several
// times slower on the planner's hot paths.
inline double norm(Vec2 v) { return std::sqrt(v.x * v.x + v.y * v.y); }
inline Vec2 unit_vector(double angle) { return {std::cos(angle), std::sin(angle)}; }
inline double angle_of(Vec2 v) { return std::atan2(v.y, v.x); }
inline Vec2 rotate(Vec2 v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}
// An undirected line direction (a jaw axis) as an angle in [0, pi).
double normalize_axis(double angle);
// An angle in (-pi, pi].
double normalize_angle(double angle);

struct Aabb {
  Vec2 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};

  static Aabb of(std::span<const Vec2> points);  // the smallest box holding them all
  void expand(Vec2 p);
  void expand(const Aabb& o);
  Aabb inflated(double margin) const;
  bool intersects(const Aabb& o) const;
  bool contains(const Aabb& o) const;
};

// Why a vertex list is not a valid convex polygon.
enum class PolygonDefect {
  too_few_vertices,   // fewer than 3 distinct, non-collinear vertices
  not_finite,         // a coordinate is NaN or infinite
  self_intersecting,  // two non-adjacent edges meet
  not_convex,         // simple but with a reflex vertex
};

std::string_view to_string(PolygonDefect defect);

class InvalidPolygon : public std::invalid_argument {
 public:
  InvalidPolygon(PolygonDefect defect, std::size_t vertex, const std::string& message)
      : std::invalid_argument(message), defect_(defect), vertex_(vertex) {}
  PolygonDefect defect() const { return defect_; }
  // Index into the caller's vertex list of the first offending vertex (0 when not applicable).
  std::size_t vertex() const { return vertex_; }

 private:
  PolygonDefect defect_;
  std::size_t vertex_;
};

// A strictly convex polygon, vertices counter-clockwise, no duplicate or collinear vertices.
// Immutable value type; area, centroid and bounds are computed once at construction.
class ConvexPolygon {
 public:
  // Validates untrusted input: finite coordinates, duplicate (closer than kDuplicateTolerance)
  // and collinear vertices removed, at least 3 left, simple, convex; clockwise input is
  // reversed. Throws InvalidPolygon naming the defect and the vertex.
  static ConvexPolygon from_points(std::span<const Vec2> points);
  // A rectangle centred at `center` whose local x axis points along `axis_angle`.
  static ConvexPolygon rectangle(Vec2 center, double axis_angle, double half_length_x,
                                 double half_length_y);

  const std::vector<Vec2>& vertices() const { return vertices_; }
  std::size_t size() const { return vertices_.size(); }
  double area() const { return area_; }
  Vec2 centroid() const { return centroid_; }
  const Aabb& bounds() const { return bounds_; }

  ConvexPolygon translated(Vec2 offset) const;
  // Rotated by `angle` about `pivot`.
  ConvexPolygon rotated(double angle, Vec2 pivot) const;

  // Smallest and largest projection of the vertices onto `direction`.
  std::pair<double, double> project(Vec2 direction) const;

 private:
  friend ConvexPolygon convex_hull(std::span<const Vec2> points);
  explicit ConvexPolygon(std::vector<Vec2> ccw_vertices);
  std::vector<Vec2> vertices_;
  double area_ = 0.0;
  Vec2 centroid_;
  Aabb bounds_;
};

// Two vertices closer than this are one vertex (metres).
inline constexpr double kDuplicateTolerance = 1e-9;
// Default penetration depth below which two polygons are said to touch, not overlap (metres).
inline constexpr double kOverlapTolerance = 1e-9;

// Convex hull of a point set (Andrew's monotone chain). Throws InvalidPolygon(too_few_vertices)
// when the points do not span an area.
ConvexPolygon convex_hull(std::span<const Vec2> points);

struct Width {
  double width = 0.0;  // minimum distance between two parallel supporting lines
  Vec2 normal;         // unit normal of those lines: the squeeze (jaw) axis of the narrowest grasp
};
// Minimum width by rotating calipers; for a convex polygon this is always a stable
// edge-vertex or edge-edge squeeze, the ISRR "minimum stable width" d*.
Width minimum_width(const ConvexPolygon& polygon);

// Largest penetration depth along the separating-axis candidates (edge normals of both):
// positive when the interiors overlap, otherwise minus the widest gap along those axes.
double penetration_depth(const ConvexPolygon& a, const ConvexPolygon& b);
// Interiors overlap by more than `tolerance`.
bool overlaps(const ConvexPolygon& a, const ConvexPolygon& b, double tolerance = kOverlapTolerance);

// How far `moving` can translate along the unit vector `direction` before it touches
// `obstacle`: 0 when they already overlap, +infinity when it never does. Touching means
// overlapping by kOverlapTolerance, as for overlaps(): a body sliding along another's face
// within rounding is not stopped by it.
double translation_distance(const ConvexPolygon& moving, Vec2 direction, const ConvexPolygon& obstacle);

// The region swept by `polygon` translating by `displacement`: hull of start and end.
ConvexPolygon swept_hull(const ConvexPolygon& polygon, Vec2 displacement);
// Whether `moving`, translated along the straight path `displacement`, overlaps `obstacle`
// at any point of the path by more than `tolerance`.
bool sweep_overlaps(const ConvexPolygon& moving, Vec2 displacement, const ConvexPolygon& obstacle,
                    double tolerance = kOverlapTolerance);

// Whether every vertex of `inner` lies inside the axis-aligned box (closed).
bool inside_box(const ConvexPolygon& inner, Vec2 box_min, Vec2 box_max);

}  // namespace pushmog::planner
