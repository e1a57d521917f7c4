// Exact counterparts of the double-precision geometry, on CGAL. This is the only translation
// unit that includes CGAL (see exact_geometry.hpp for why).
//
// Two kernels are used, each where it is the right tool:
//  * Exact_predicates_inexact_constructions_kernel (EPICK) where only predicates are evaluated on
//    the input points (orientation, segment-segment and point-in-polygon tests, and the convex
//    hull, whose output points are input points). Its predicates are exact on double input and
//    much cheaper than lazy exact numbers.
//  * Exact_predicates_exact_constructions_kernel (EPECK) wherever new points or numbers are
//    constructed: Boolean intersections, Minkowski sums, ray hits, areas and widths. Boolean
//    operations and minkowski_sum_2 must not run on EPICK: with rounded constructions the
//    arrangement code can loop forever (seen on a pair of rotated rectangles).
//
// Input doubles are converted to exact numbers as they are (every finite double is a rational),
// so the only rounding is the final conversion of each result back to double, within one ulp.
// Non-finite input has no exact value and is rejected with std::invalid_argument.

#include "pushmog/planner/exact_geometry.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/intersections.h>
#include <CGAL/minkowski_sum_2.h>

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace pushmog::planner::exact {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Epeck::FT;
using Point = Epeck::Point_2;
using Polygon = CGAL::Polygon_2<Epeck>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<Epeck>;

void require_finite(std::span<const Vec2> points, const char* function) {
  for (const Vec2& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw std::invalid_argument(std::string("exact::") + function +
                                  ": non-finite coordinate has no exact value");
    }
  }
}

// EPECK numbers are lazy: CGAL::to_double on one returns its interval approximation whenever
// that is within a relative 1e-5, far too coarse for an oracle. Forcing the exact value first
// tightens the approximation to the rational itself, so the result is within one ulp.
double to_double(const FT& x) { return CGAL::to_double(x.exact()); }

template <class Kernel>
std::vector<typename Kernel::Point_2> to_points(std::span<const Vec2> points) {
  std::vector<typename Kernel::Point_2> out;
  out.reserve(points.size());
  for (const Vec2& p : points) out.emplace_back(p.x, p.y);
  return out;
}

// Exact convex hull, counter-clockwise, without collinear or repeated points: 0, 1 or 2 points
// for an empty, single-point or collinear set.
template <class Kernel>
std::vector<typename Kernel::Point_2> hull_of(std::span<const Vec2> points) {
  const std::vector<typename Kernel::Point_2> input = to_points<Kernel>(points);
  std::vector<typename Kernel::Point_2> hull;
  CGAL::convex_hull_2(input.begin(), input.end(), std::back_inserter(hull));
  return hull;
}

// The caller's counter-clockwise convex vertex list as a CGAL polygon. The Boolean operations
// and Minkowski sums have simple, counter-clockwise input as a precondition (violating it is
// undefined behaviour inside CGAL, not an error), so it is checked here; collinear vertices are
// allowed, as CGAL handles them.
Polygon convex_polygon(std::span<const Vec2> vertices, const char* function) {
  require_finite(vertices, function);
  const std::vector<Point> points = to_points<Epeck>(vertices);
  const Polygon polygon(points.begin(), points.end());
  if (polygon.size() < 3 || !polygon.is_simple() || !polygon.is_convex() ||
      polygon.orientation() != CGAL::COUNTERCLOCKWISE) {
    throw std::invalid_argument(std::string("exact::") + function +
                                ": expected a counter-clockwise convex polygon with an area");
  }
  return polygon;
}

// Area of the intersection of two convex counter-clockwise polygons. CGAL::intersection yields
// polygons with holes; two convex polygons meet in at most one convex piece, without holes
// (none at all when they only touch, as the result is regularised).
FT intersection_area(const Polygon& a, const Polygon& b) {
  std::vector<PolygonWithHoles> pieces;
  CGAL::intersection(a, b, std::back_inserter(pieces));
  FT area = 0;
  for (const PolygonWithHoles& piece : pieces) area += piece.outer_boundary().area();
  return area;
}

// Whether a closed convex set given by its hull vertices (as returned by hull_of: a point, a
// segment's two endpoints or a counter-clockwise strictly convex polygon) contains `p`.
bool hull_contains(const std::vector<Epick::Point_2>& hull, const Epick::Point_2& p) {
  switch (hull.size()) {
    case 0:
      return false;
    case 1:
      return hull[0] == p;
    case 2:
      return Epick::Segment_2(hull[0], hull[1]).has_on(p);
    default:
      return CGAL::bounded_side_2(hull.begin(), hull.end(), p, Epick()) !=
             CGAL::ON_UNBOUNDED_SIDE;
  }
}

// The boundary segments of a hull as returned by hull_of: none for a point, the segment itself,
// or the polygon's edges.
std::vector<Epick::Segment_2> hull_edges(const std::vector<Epick::Point_2>& hull) {
  std::vector<Epick::Segment_2> edges;
  if (hull.size() == 2) {
    edges.emplace_back(hull[0], hull[1]);
  } else if (hull.size() >= 3) {
    for (std::size_t i = 0; i < hull.size(); ++i) {
      edges.emplace_back(hull[i], hull[(i + 1) % hull.size()]);
    }
  }
  return edges;
}

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> find_edge_crossing(std::span<const Vec2> points) {
  require_finite(points, "find_edge_crossing");
  const std::size_t n = points.size();
  if (n < 2) return std::nullopt;  // no edge at all
  const std::vector<Epick::Point_2> p = to_points<Epick>(points);
  // Two points make two edges running over each other: the polyline folds back on itself.
  if (n == 2) return std::pair<std::size_t, std::size_t>{0, 1};

  for (std::size_t i = 0; i < n; ++i) {
    const Epick::Segment_2 edge_i(p[i], p[(i + 1) % n]);
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool j_follows_i = j == i + 1;
      const bool i_follows_j = i == 0 && j == n - 1;
      if (j_follows_i || i_follows_j) {
        // Adjacent edges always share their common vertex; they meet anywhere else only when
        // the polyline folds back there: the three vertices are collinear and the far ends lie
        // on the same side of the shared one (with no repeated vertices they then overlap in a
        // segment).
        const std::size_t shared = j_follows_i ? j : i;
        const Epick::Point_2& before = p[(shared + n - 1) % n];
        const Epick::Point_2& after = p[(shared + 1) % n];
        if (CGAL::collinear(before, p[shared], after) &&
            CGAL::angle(before, p[shared], after) == CGAL::ACUTE) {
          return std::pair{i, j};
        }
        continue;
      }
      if (CGAL::do_intersect(edge_i, Epick::Segment_2(p[j], p[(j + 1) % n]))) {
        return std::pair{i, j};
      }
    }
  }
  return std::nullopt;
}

double intersection_area(std::span<const Vec2> a, std::span<const Vec2> b) {
  return to_double(intersection_area(convex_polygon(a, "intersection_area"),
                                     convex_polygon(b, "intersection_area")));
}

std::optional<double> translation_distance(std::span<const Vec2> moving, Vec2 direction,
                                           std::span<const Vec2> obstacle) {
  if (!std::isfinite(direction.x) || !std::isfinite(direction.y)) {
    throw std::invalid_argument("exact::translation_distance: non-finite direction");
  }
  // `moving` translated by v meets `obstacle` exactly when v lies in the configuration-space
  // obstacle M = obstacle + (-moving). Reflecting through the origin is a half-turn, so the
  // reflected vertex list stays counter-clockwise.
  std::vector<Vec2> reflected(moving.begin(), moving.end());
  for (Vec2& v : reflected) v = -v;
  // The sum of two convex polygons is a convex polygon: its outer boundary is all of it.
  const Polygon m = CGAL::minkowski_sum_2(convex_polygon(obstacle, "translation_distance"),
                                          convex_polygon(reflected, "translation_distance"))
                        .outer_boundary();

  // Already overlapping or touching: the origin is in the closed set M.
  const Point origin(0, 0);
  if (m.bounded_side(origin) != CGAL::ON_UNBOUNDED_SIDE) return 0.0;
  if (direction.x == 0.0 && direction.y == 0.0) return std::nullopt;  // standing still, apart

  // Outside M, the first point of M on the ray is on its boundary: the nearest hit of the ray
  // with any edge, as t = <hit, d> / <d, d> so that hit = t * d.
  const Epeck::Vector_2 d(direction.x, direction.y);
  const Epeck::Ray_2 ray(origin, d);
  const FT dd = d.squared_length();
  std::optional<FT> best;
  auto consider = [&](const Point& hit) {
    const FT t = (hit - origin) * d / dd;
    if (!best || t < *best) best = t;
  };
  for (auto edge = m.edges_begin(); edge != m.edges_end(); ++edge) {
    const auto hit = CGAL::intersection(ray, *edge);
    if (!hit) continue;
    if (const Point* point = boost::get<Point>(&*hit)) {
      consider(*point);
    } else if (const Epeck::Segment_2* overlap = boost::get<Epeck::Segment_2>(&*hit)) {
      // The ray runs along this edge (sliding contact): it is touched first at the nearer end.
      consider(overlap->source());
      consider(overlap->target());
    }
  }
  if (!best) return std::nullopt;
  return to_double(*best);
}

double minimum_width(std::span<const Vec2> polygon) {
  require_finite(polygon, "minimum_width");
  // Over the exact hull the edge formula is right for any point set: collinear and repeated
  // vertices are dropped, and fewer than 3 hull points span no width.
  const std::vector<Point> hull = hull_of<Epeck>(polygon);
  if (hull.size() < 3) return 0.0;
  std::optional<FT> narrowest;  // squared
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point& from = hull[i];
    const Epeck::Vector_2 edge = hull[(i + 1) % hull.size()] - from;
    // Squared distance of the farthest vertex to the edge's line: cross(edge, v - from)^2 / |edge|^2.
    FT farthest = 0;
    for (const Point& v : hull) {
      const FT c = CGAL::determinant(edge, v - from);
      const FT squared = c * c / edge.squared_length();
      if (squared > farthest) farthest = squared;
    }
    if (!narrowest || farthest < *narrowest) narrowest = farthest;
  }
  return std::sqrt(to_double(*narrowest));
}

double hull_area(std::span<const Vec2> points) {
  require_finite(points, "hull_area");
  const std::vector<Point> hull = hull_of<Epeck>(points);
  if (hull.size() < 3) return 0.0;
  return to_double(CGAL::polygon_area_2(hull.begin(), hull.end(), Epeck()));
}

bool hulls_disjoint(std::span<const Vec2> a, std::span<const Vec2> b) {
  require_finite(a, "hulls_disjoint");
  require_finite(b, "hulls_disjoint");
  // Only predicates on input points are needed, so EPICK is exact here. Two closed convex sets
  // (points, segments or polygons) meet exactly when a vertex of one lies in the other (this
  // covers containment and single-point hulls) or a boundary segment of one meets a boundary
  // segment of the other. Touching counts as meeting. One rule for every pair of hull shapes,
  // rather than CGAL::do_intersect(Polygon_2, Polygon_2) for polygons plus special cases for
  // points and segments (and without instantiating a second Boolean operation).
  const std::vector<Epick::Point_2> hull_a = hull_of<Epick>(a);
  const std::vector<Epick::Point_2> hull_b = hull_of<Epick>(b);
  for (const auto& p : hull_a) {
    if (hull_contains(hull_b, p)) return false;
  }
  for (const auto& p : hull_b) {
    if (hull_contains(hull_a, p)) return false;
  }
  const std::vector<Epick::Segment_2> edges_b = hull_edges(hull_b);
  for (const auto& edge_a : hull_edges(hull_a)) {
    for (const auto& edge_b : edges_b) {
      if (CGAL::do_intersect(edge_a, edge_b)) return false;
    }
  }
  return true;
}

double hull_intersection_area(std::span<const Vec2> a, std::span<const Vec2> b) {
  require_finite(a, "hull_intersection_area");
  require_finite(b, "hull_intersection_area");
  const std::vector<Point> hull_a = hull_of<Epeck>(a);
  const std::vector<Point> hull_b = hull_of<Epeck>(b);
  if (hull_a.size() < 3 || hull_b.size() < 3) return 0.0;
  return to_double(intersection_area(Polygon(hull_a.begin(), hull_a.end()),
                                     Polygon(hull_b.begin(), hull_b.end())));
}

}  // namespace pushmog::planner::exact
