// The CGAL side of the geometry, behind a narrow interface of plain vertex lists so that no
// other translation unit includes CGAL (each one that does costs ~30 s and ~2 GB to compile).
//
// Used in production where exactness matters on untrusted input (simplicity of a vertex list)
// and by the tests as the oracle for the fast double-precision code in geometry.hpp.
#pragma once

#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::planner::exact {

// Whether the closed polyline through `points` (no repeated vertices) is a simple polygon, by
// exact predicates. When it is not, the indices of two edges that meet (edge i runs from
// vertex i to vertex i+1).
std::optional<std::pair<std::size_t, std::size_t>> find_edge_crossing(std::span<const Vec2> points);

// Area of the intersection of two convex polygons (counter-clockwise vertex lists), computed
// with exact constructions (EPECK Boolean operations), rounded to double at the end.
double intersection_area(std::span<const Vec2> a, std::span<const Vec2> b);

// Distance `moving` can translate along `direction` (need not be unit) before touching
// `obstacle`, in units of |direction|: the first hit of the ray from the origin with the
// Minkowski sum obstacle + (-moving), computed exactly (EPECK). 0 when they overlap or touch
// at the start; nullopt when the ray misses.
std::optional<double> translation_distance(std::span<const Vec2> moving, Vec2 direction,
                                           std::span<const Vec2> obstacle);

// Minimum width, exactly: the smallest over edges of the largest vertex distance to the
// edge's line (compared as squared distances in exact arithmetic).
double minimum_width(std::span<const Vec2> polygon);

// Area of the convex hull of the points (exact hull, EPECK).
double hull_area(std::span<const Vec2> points);

// Whether the convex hulls of two finite point sets are disjoint (no common point), i.e. the
// sets are strictly linearly separable. Degenerate hulls (a point, a segment) are handled.
bool hulls_disjoint(std::span<const Vec2> a, std::span<const Vec2> b);

// Area of the intersection of the convex hulls of two point sets (0 for degenerate hulls).
double hull_intersection_area(std::span<const Vec2> a, std::span<const Vec2> b);

}  // namespace pushmog::planner::exact
