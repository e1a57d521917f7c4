// Property tests: the fast double-precision geometry (geometry.hpp) against the exact CGAL
// oracle (exact_geometry.hpp) on thousands of seeded random cases each.
//
// Inputs are random convex polygons of 3..12 vertices, 5..80 mm across, in four families:
// points on an ellipse at random angles, hulls of random points, rectangles, and thin slivers
// (rectangles and triangles 100..1000 times longer than wide), randomly rotated and placed.
// Pairs are placed so that about half overlap, and a share of them nearly touch (a gap or an
// overlap of 10 nm..100 um along a random direction, placed with the exact translation distance).
//
// Where the fast code decides "touching or not" with a tolerance, cases within 1e-7 m of the
// decision are skipped and counted; the skips must stay under 5% so that they cannot hide a bug.
// Each test prints a one-line summary of what it checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <iostream>
#include <limits>
#include <numbers>
#include <ostream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "pushmog/planner/exact_geometry.hpp"
#include "pushmog/planner/geometry.hpp"

namespace pushmog::planner {

// Readable defect names in failure messages (found by argument-dependent lookup, so it must be
// in the enum's namespace, not the anonymous one).
void PrintTo(PolygonDefect defect, std::ostream* out) { *out << to_string(defect); }

namespace {

using Rng = std::mt19937_64;

constexpr double kPi = std::numbers::pi;
constexpr int kCases = 10000;
// Cases whose fast penetration depth is this close to 0 are at the tolerance of the fast code.
constexpr double kSkipBand = 1e-7;
constexpr double kMaxSkipFraction = 0.05;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
int uniform_int(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
bool chance(Rng& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }
Vec2 random_unit(Rng& rng) { return unit_vector(uniform(rng, -kPi, kPi)); }
// Log-uniform in [lo, hi].
double log_uniform(Rng& rng, double lo, double hi) { return std::exp(uniform(rng, std::log(lo), std::log(hi))); }

std::vector<Vec2> concat(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  std::vector<Vec2> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

std::vector<Vec2> translated_points(const std::vector<Vec2>& points, Vec2 offset) {
  std::vector<Vec2> out = points;
  for (Vec2& p : out) p += offset;
  return out;
}

// 3..12 points at random angles on an ellipse: strictly convex by construction, so
// from_points must accept them.
std::vector<Vec2> ellipse_points(Rng& rng, double size, int n) {
  const double rx = 0.5 * size, ry = rx * uniform(rng, 0.2, 1.0);
  std::vector<double> angles;
  while (static_cast<int>(angles.size()) < n) {
    const double a = uniform(rng, 0.0, 2.0 * kPi);
    // Keep vertices distinct (a micrometre apart or more) so that none is a duplicate.
    if (std::none_of(angles.begin(), angles.end(), [&](double b) { return std::abs(a - b) < 1e-3; })) {
      angles.push_back(a);
    }
  }
  std::sort(angles.begin(), angles.end());
  std::vector<Vec2> points;
  for (double a : angles) points.push_back({rx * std::cos(a), ry * std::sin(a)});
  return points;
}

// A random convex polygon centred near the origin, randomly rotated.
ConvexPolygon random_polygon(Rng& rng) {
  const double size = uniform(rng, 0.005, 0.08);
  const double angle = uniform(rng, -kPi, kPi);
  const double family = uniform(rng, 0.0, 1.0);
  if (family < 0.35) {
    std::vector<Vec2> points = ellipse_points(rng, size, uniform_int(rng, 3, 12));
    for (Vec2& p : points) p = rotate(p, angle);
    return ConvexPolygon::from_points(points);
  }
  if (family < 0.65) {
    for (;;) {
      std::vector<Vec2> points;
      const int n = uniform_int(rng, 3, 12);
      while (static_cast<int>(points.size()) < n) {
        const Vec2 p{uniform(rng, -0.5, 0.5) * size, uniform(rng, -0.5, 0.5) * size};
        if (norm(p) <= 0.5 * size) points.push_back(p);
      }
      const ConvexPolygon hull = convex_hull(points);
      if (hull.area() > 1e-3 * size * size) return hull.rotated(angle, {});
    }
  }
  if (family < 0.85) {
    return ConvexPolygon::rectangle({}, angle, 0.5 * size, 0.5 * size * uniform(rng, 0.1, 1.0));
  }
  const double thinness = log_uniform(rng, 1e-3, 1e-2);
  if (chance(rng, 0.5)) return ConvexPolygon::rectangle({}, angle, 0.5 * size, 0.5 * size * thinness);
  const std::vector<Vec2> triangle{rotate({-0.5 * size, 0.0}, angle), rotate({0.5 * size, 0.0}, angle),
                                   rotate({uniform(rng, -0.5, 0.5) * size, size * thinness}, angle)};
  return ConvexPolygon::from_points(triangle);
}

// An extent of the polygon, to place pairs at comparable distances.
double radius_of(const ConvexPolygon& p) {
  double r = 0.0;
  for (const Vec2& v : p.vertices()) r = std::max(r, norm(v - p.centroid()));
  return r;
}

struct Pair {
  ConvexPolygon a;
  ConvexPolygon b;
  bool near_touching = false;
};

// `a` somewhere on the table, `b` near it: either at a random offset (overlapping about half
// the time) or nearly touching, shifted by a tiny gap or overlap from exact first contact.
Pair random_pair(Rng& rng) {
  const ConvexPolygon a = random_polygon(rng).translated({uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5)});
  const ConvexPolygon shape = random_polygon(rng);
  const double reach = radius_of(a) + radius_of(shape);
  if (chance(rng, 0.12)) {
    // Start far away along u and move back towards a's centroid until first contact.
    const Vec2 u = random_unit(rng);
    const ConvexPolygon far = shape.translated(a.centroid() - shape.centroid() + u * (2.0 * reach + 0.01));
    const std::optional<double> contact = exact::translation_distance(far.vertices(), -u, a.vertices());
    if (contact) {
      const double eps = log_uniform(rng, 1e-8, 1e-4) * (chance(rng, 0.5) ? 1.0 : -1.0);
      return {a, far.translated(-u * (*contact + eps)), true};
    }
  }
  const Vec2 offset = random_unit(rng) * (reach * uniform(rng, 0.0, 1.1));
  return {a, shape.translated(a.centroid() - shape.centroid() + offset), false};
}

// A vertex list as C++ source, to paste a failing case into a unit test.
std::string describe(const std::vector<Vec2>& points) {
  std::string out = "{";
  char buffer[64];
  for (const Vec2& v : points) {
    std::snprintf(buffer, sizeof buffer, "{%.17g, %.17g}, ", v.x, v.y);
    out += buffer;
  }
  return out + "}";
}
std::string describe(const ConvexPolygon& p) { return describe(p.vertices()); }

// Whether the points are in strictly convex position: each one is a vertex of the exact hull,
// i.e. leaving it out shrinks the hull.
bool strictly_convex_position(const std::vector<Vec2>& points) {
  const double all = exact::hull_area(points);
  for (std::size_t k = 0; k < points.size(); ++k) {
    std::vector<Vec2> others = points;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(k));
    if (exact::hull_area(others) >= all) return false;
  }
  return true;
}

// The vertices of a fast hull that the exact hull does not need (leaving one out keeps the
// exact hull area): only rounding-level ones are allowed, within 1e-15 m of the chord between
// their neighbours, as the fast hull decides turns in floating point. Counts them into
// `rounding_level` and returns the first one beyond that, if any.
std::optional<std::size_t> redundant_vertex(const std::vector<Vec2>& v, int& rounding_level) {
  const double all = exact::hull_area(v);
  for (std::size_t k = 0, n = v.size(); k < n; ++k) {
    std::vector<Vec2> others = v;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(k));
    if (exact::hull_area(others) < all) continue;
    const Vec2 a = v[(k + n - 1) % n], c = v[(k + 1) % n];
    if (std::abs(cross(c - a, v[k] - a)) / norm(c - a) > 1e-15) return k;
    ++rounding_level;
  }
  return std::nullopt;
}

TEST(GeometryExact, OverlapsAgreesWithExactIntersectionArea) {
  Rng rng(0x5eed0001);
  int overlapping = 0, skipped = 0, near_touching = 0;
  for (int i = 0; i < kCases; ++i) {
    const Pair pair = random_pair(rng);
    near_touching += pair.near_touching;
    const double depth = penetration_depth(pair.a, pair.b);
    if (std::abs(depth) < kSkipBand) {
      ++skipped;
      continue;
    }
    // The exact area is positive exactly when the interiors meet. (A threshold such as 1e-12 m^2
    // would be wrong here: a corner poking 1e-7 m into an edge overlaps by only ~1e-14 m^2.)
    const double area = exact::intersection_area(pair.a.vertices(), pair.b.vertices());
    const bool exact_overlap = area > 0.0;
    overlapping += exact_overlap;
    ASSERT_EQ(depth > 0.0, exact_overlap) << "case " << i << " depth " << depth << " exact area " << area
                                          << "\na = " << describe(pair.a) << "\nb = " << describe(pair.b);
    ASSERT_EQ(overlaps(pair.a, pair.b), exact_overlap) << "case " << i;
    ASSERT_EQ(overlaps(pair.b, pair.a), exact_overlap) << "case " << i;
    // The exact oracles agree with each other: disjoint hulls have no common point at all.
    if (exact_overlap) {
      ASSERT_FALSE(exact::hulls_disjoint(pair.a.vertices(), pair.b.vertices())) << "case " << i;
    }
  }
  std::cout << "[overlaps] cases=" << kCases << " overlapping=" << overlapping << " near_touching=" << near_touching
            << " skipped=" << skipped << "\n";
  EXPECT_GT(overlapping, kCases / 5);
  EXPECT_GT(kCases - skipped - overlapping, kCases / 5);
  EXPECT_LT(skipped, kMaxSkipFraction * kCases);
}

TEST(GeometryExact, TranslationDistanceAgreesWithExactMinkowskiRayCast) {
  Rng rng(0x5eed0002);
  int hits = 0, misses = 0, starts_touching = 0;
  for (int i = 0; i < kCases; ++i) {
    const Pair pair = random_pair(rng);
    const ConvexPolygon& moving = pair.b;
    const ConvexPolygon& obstacle = pair.a;
    Vec2 direction;
    const double kind = uniform(rng, 0.0, 1.0);
    if (kind < 0.45) {
      // Roughly towards the obstacle: mostly hits, some grazing.
      direction = rotate(obstacle.centroid() - moving.centroid(), uniform(rng, -0.6, 0.6));
      direction = norm(direction) > 1e-9 ? direction / norm(direction) : random_unit(rng);
    } else if (kind < 0.6) {
      // Parallel to an obstacle edge: rays parallel to edges of the Minkowski sum.
      const auto& v = obstacle.vertices();
      const std::size_t k = static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(v.size()) - 1));
      direction = v[(k + 1) % v.size()] - v[k];
      direction = direction / norm(direction) * (chance(rng, 0.5) ? 1.0 : -1.0);
    } else {
      direction = random_unit(rng);
    }
    const double fast = translation_distance(moving, direction, obstacle);
    const std::optional<double> exact = exact::translation_distance(moving.vertices(), direction, obstacle.vertices());
    const std::string context = "case " + std::to_string(i) + "\nmoving = " + describe(moving) +
                                "\nobstacle = " + describe(obstacle);
    if (!exact) {
      ++misses;
      ASSERT_EQ(fast, std::numeric_limits<double>::infinity()) << context;
      continue;
    }
    ASSERT_TRUE(std::isfinite(fast)) << context << "\nexact " << *exact;
    ASSERT_NEAR(fast, *exact, 1e-9 * std::max(1.0, std::abs(*exact))) << context;
    ++hits;
    starts_touching += *exact == 0.0;
  }
  std::cout << "[translation_distance] cases=" << kCases << " hits=" << hits << " (at start " << starts_touching
            << ") misses=" << misses << " skipped=0\n";
  EXPECT_GT(hits - starts_touching, kCases / 5);
  EXPECT_GT(misses, kCases / 10);
  EXPECT_GT(starts_touching, kCases / 10);
}

TEST(GeometryExact, MinimumWidthAgreesWithExactWidth) {
  Rng rng(0x5eed0003);
  for (int i = 0; i < kCases; ++i) {
    const ConvexPolygon p =
        random_polygon(rng).translated({uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5)});
    const Width fast = minimum_width(p);
    const double exact = exact::minimum_width(p.vertices());
    ASSERT_NEAR(fast.width, exact, 1e-12) << "case " << i << " " << describe(p);
    ASSERT_NEAR(norm(fast.normal), 1.0, 1e-12) << "case " << i;
    const auto [lo, hi] = p.project(fast.normal);
    ASSERT_NEAR(hi - lo, fast.width, 1e-12) << "case " << i;
  }
  std::cout << "[minimum_width] cases=" << kCases << " skipped=0\n";
}

TEST(GeometryExact, SweptHullIsTheExactHullOfStartAndEnd) {
  Rng rng(0x5eed0004);
  int rounding_collinear = 0;
  for (int i = 0; i < kCases; ++i) {
    const ConvexPolygon p = random_polygon(rng).translated({uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5)});
    Vec2 displacement = random_unit(rng) * uniform(rng, 0.0, 0.1);
    if (chance(rng, 0.2)) {
      // Along an edge: start and end edges are collinear and must merge into one hull edge.
      const auto& v = p.vertices();
      displacement = (v[1] - v[0]) * uniform(rng, -3.0, 3.0);
    }
    const std::vector<Vec2> points = concat(p.vertices(), translated_points(p.vertices(), displacement));
    const ConvexPolygon swept = swept_hull(p, displacement);
    const double exact = exact::hull_area(points);
    // The hull drops points within rounding of a hull edge (kCollinearTolerance): each such
    // sliver is far below 1e-15 m^2 at these sizes.
    ASSERT_NEAR(swept.area(), exact, 1e-12 * exact + 1e-15) << "case " << i;
    // Its vertices span the whole exact hull (they are input points, so equal area means equal hull).
    ASSERT_NEAR(exact::hull_area(swept.vertices()), exact, 1e-12 * exact + 1e-15) << "case " << i;
    ASSERT_FALSE(exact::find_edge_crossing(swept.vertices())) << "case " << i;
    ASSERT_FALSE(redundant_vertex(swept.vertices(), rounding_collinear)) << "case " << i << " " << describe(swept);
  }
  std::cout << "[swept_hull] cases=" << kCases << " rounding-level collinear vertices=" << rounding_collinear
            << " skipped=0\n";
}

TEST(GeometryExact, SweepOverlapsAgreesWithExactSweptHullIntersection) {
  Rng rng(0x5eed0005);
  int overlapping = 0, end_poses_clear = 0, skipped = 0;
  for (int i = 0; i < kCases; ++i) {
    const Pair pair = random_pair(rng);
    const ConvexPolygon& moving = pair.b;
    const ConvexPolygon& obstacle = pair.a;
    // Sweeps of up to 10 cm in random directions, some passing over the obstacle, some tiny (the
    // swept hull then has edges down to 1e-13 m long).
    Vec2 displacement = random_unit(rng) * uniform(rng, 0.0, 0.1);
    const double kind = uniform(rng, 0.0, 1.0);
    if (kind < 0.25) {
      displacement = rotate(obstacle.centroid() - moving.centroid(), uniform(rng, -0.5, 0.5)) * 2.0;
    } else if (kind < 0.35) {
      displacement = random_unit(rng) * log_uniform(rng, 1e-13, 1e-6);
    }
    const double depth = penetration_depth(swept_hull(moving, displacement), obstacle);
    if (std::abs(depth) < kSkipBand) {
      ++skipped;
      continue;
    }
    const std::vector<Vec2> swept = concat(moving.vertices(), translated_points(moving.vertices(), displacement));
    const bool exact_overlap = exact::hull_intersection_area(swept, obstacle.vertices()) > 0.0;
    overlapping += exact_overlap;
    end_poses_clear += exact_overlap && !overlaps(moving, obstacle) && !overlaps(moving.translated(displacement), obstacle);
    ASSERT_EQ(sweep_overlaps(moving, displacement, obstacle), exact_overlap)
        << "case " << i << " depth " << depth << "\nmoving = " << describe(moving) << "\ndisplacement = {"
        << displacement.x << ", " << displacement.y << "}\nobstacle = " << describe(obstacle);
  }
  std::cout << "[sweep_overlaps] cases=" << kCases << " overlapping=" << overlapping
            << " (only mid-path " << end_poses_clear << ") skipped=" << skipped << "\n";
  EXPECT_GT(overlapping, kCases / 5);
  EXPECT_GT(end_poses_clear, kCases / 50);
  EXPECT_GT(kCases - skipped - overlapping, kCases / 5);
  EXPECT_LT(skipped, kMaxSkipFraction * kCases);
}

TEST(GeometryExact, ConvexHullAgreesWithExactHull) {
  Rng rng(0x5eed0006);
  int degenerate = 0, rounding_degenerate = 0, rounding_collinear = 0;
  for (int i = 0; i < kCases; ++i) {
    std::vector<Vec2> points;
    const int n = uniform_int(rng, 1, 30);
    const double size = uniform(rng, 0.005, 0.08);
    const Vec2 offset{uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5)};
    const double kind = uniform(rng, 0.0, 1.0);
    for (int k = 0; k < n; ++k) {
      const double t = uniform(rng, -0.5, 0.5) * size;
      if (kind < 0.05) {
        points.push_back({t, 0.0});  // exactly collinear (also after the offset): no area
      } else if (kind < 0.1) {
        points.push_back({t, 2.0 * t});  // nearly collinear once offset (rounding): a sliver
      } else if (kind < 0.2 && k > 0 && chance(rng, 0.5)) {
        points.push_back(points[static_cast<std::size_t>(uniform_int(rng, 0, k - 1))]);  // exact repeats
      } else if (kind < 0.4) {
        // Points on a rectangle's sides and corners: many collinear triples on the hull.
        const double hx = 0.5 * size, hy = 0.25 * size;
        const int side = uniform_int(rng, 0, 3);
        points.push_back(side == 0 ? Vec2{t, -hy} : side == 1 ? Vec2{t, hy} : side == 2 ? Vec2{-hx, t * 0.5} : Vec2{hx, t * 0.5});
      } else {
        points.push_back({t, uniform(rng, -0.5, 0.5) * size});
      }
    }
    points = translated_points(points, offset);
    const double exact = exact::hull_area(points);
    try {
      const ConvexPolygon hull = convex_hull(points);
      ASSERT_GT(exact, 0.0) << "case " << i;
      // Relative to the area, plus the rounding of the shoelace products (~1e-17 m^2 at these
      // coordinates) for slivers whose area is down at that level.
      ASSERT_NEAR(hull.area(), exact, 1e-12 * exact + 1e-16) << "case " << i << " " << describe(points);
      ASSERT_NEAR(exact::hull_area(hull.vertices()), exact, 1e-12 * exact + 1e-16) << "case " << i;
      ASSERT_FALSE(exact::find_edge_crossing(hull.vertices())) << "case " << i;
      ASSERT_FALSE(redundant_vertex(hull.vertices(), rounding_collinear)) << "case " << i << " " << describe(hull);
    } catch (const InvalidPolygon& e) {
      ++degenerate;
      ASSERT_EQ(e.defect(), PolygonDefect::too_few_vertices) << "case " << i;
      // Exactly collinear sets must be rejected; a sliver thinner than the rounding of the
      // orientation test (area at the 1e-18 m^2 level) may be, too.
      ASSERT_LE(exact, 1e-16) << "case " << i << ": fast hull rejected points spanning an area "
                              << describe(points);
      rounding_degenerate += exact > 0.0;
    }
  }
  std::cout << "[convex_hull] cases=" << kCases << " degenerate=" << degenerate << " (of which sliver by rounding "
            << rounding_degenerate << ") rounding-level collinear vertices=" << rounding_collinear << " skipped=0\n";
  EXPECT_GT(degenerate, kCases / 20);
}

TEST(GeometryExact, FromPointsRejectsExactlyWhatTheExactChecksReject) {
  Rng rng(0x5eed0007);
  int crossing = 0, reflex = 0, accepted = 0;
  for (int i = 0; i < kCases; ++i) {
    const int n = uniform_int(rng, 4, 8);
    const double size = uniform(rng, 0.005, 0.08);
    std::vector<Vec2> points;
    const double kind = uniform(rng, 0.0, 1.0);
    if (kind < 0.3) {
      for (int k = 0; k < n; ++k) points.push_back({uniform(rng, 0.0, size), uniform(rng, 0.0, size)});
    } else if (kind < 0.65) {
      // A convex list from any starting vertex, either orientation, maybe with two vertices swapped.
      points = ellipse_points(rng, size, n);
      std::rotate(points.begin(), points.begin() + uniform_int(rng, 0, n - 1), points.end());
      if (chance(rng, 0.5)) std::reverse(points.begin(), points.end());
      if (chance(rng, 0.5)) std::swap(points[static_cast<std::size_t>(uniform_int(rng, 0, n - 1))],
                                      points[static_cast<std::size_t>(uniform_int(rng, 0, n - 1))]);
    } else if (kind < 0.85) {
      // Star-shaped about the origin (random radii at sorted angles): simple, often not convex.
      for (const Vec2& p : ellipse_points(rng, size, n)) points.push_back(p * uniform(rng, 0.6, 1.0));
    } else {
      // Convex but for one vertex pushed just inside the chord of its neighbours, by 1e-10..1e-4
      // of the chord: a barely reflex vertex, far above the fast code's collinearity tolerance.
      points = ellipse_points(rng, size, n);
      const std::size_t k = static_cast<std::size_t>(uniform_int(rng, 0, n - 1));
      const Vec2 a = points[(k + n - 1) % n], c = points[(k + 1) % n];
      points[k] = (a + c) * 0.5 + perp(c - a) * log_uniform(rng, 1e-10, 1e-4);
    }
    const double angle = uniform(rng, -kPi, kPi);
    const Vec2 offset{uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5)};
    for (Vec2& p : points) p = rotate(p, angle) + offset;
    const auto exact_crossing = exact::find_edge_crossing(points);
    const bool exact_convex = strictly_convex_position(points);
    const std::string listing = describe(points);
    try {
      const ConvexPolygon polygon = ConvexPolygon::from_points(points);
      ++accepted;
      ASSERT_FALSE(exact_crossing) << "case " << i << " accepted crossing edges " << exact_crossing->first << ", "
                                   << exact_crossing->second << ": " << listing;
      ASSERT_TRUE(exact_convex) << "case " << i << " accepted a non-convex list: " << listing;
      ASSERT_EQ(polygon.size(), points.size()) << "case " << i;
      ASSERT_NEAR(polygon.area(), exact::hull_area(points), 1e-12 * polygon.area()) << "case " << i;
    } catch (const InvalidPolygon& e) {
      if (exact_crossing) {
        ++crossing;
        ASSERT_EQ(e.defect(), PolygonDefect::self_intersecting) << "case " << i << ": " << e.what() << ": " << listing;
        ASSERT_EQ(e.vertex(), exact_crossing->first) << "case " << i;
      } else {
        ++reflex;
        ASSERT_FALSE(exact_convex) << "case " << i << " rejected a convex list: " << e.what() << ": " << listing;
        ASSERT_EQ(e.defect(), PolygonDefect::not_convex) << "case " << i << ": " << e.what() << ": " << listing;
      }
    }
  }
  std::cout << "[from_points] cases=" << kCases << " self_intersecting=" << crossing << " not_convex=" << reflex
            << " accepted=" << accepted << " skipped=0\n";
  EXPECT_GT(crossing, kCases / 10);
  EXPECT_GT(reflex, kCases / 10);
  EXPECT_GT(accepted, kCases / 10);
}

// The oracle itself, on hand-computed cases, so that the comparisons above compare against
// something known to be right.
TEST(ExactGeometry, HandComputedValues) {
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Vec2> shifted{{0.5, 0.25}, {1.5, 0.25}, {1.5, 1.25}, {0.5, 1.25}};
  const std::vector<Vec2> beside{{1, 0}, {2, 0}, {2, 1}, {1, 1}};
  EXPECT_DOUBLE_EQ(exact::intersection_area(square, shifted), 0.375);
  EXPECT_EQ(exact::intersection_area(square, beside), 0.0);
  EXPECT_THROW(exact::intersection_area({{{0, 0}, {0, 1}, {1, 1}}}, square), std::invalid_argument);  // clockwise

  EXPECT_EQ(exact::translation_distance(square, {1, 0}, shifted), 0.0);
  EXPECT_EQ(exact::translation_distance(square, {1, 0}, beside), 0.0);  // touching at the start
  const std::vector<Vec2> ahead{{3, 0.5}, {4, 0.5}, {4, 2}, {3, 2}};
  EXPECT_DOUBLE_EQ(*exact::translation_distance(square, {1, 0}, ahead), 2.0);
  EXPECT_DOUBLE_EQ(*exact::translation_distance(square, {0.5, 0}, ahead), 4.0);  // in units of |direction|
  EXPECT_FALSE(exact::translation_distance(square, {-1, 0}, ahead));
  EXPECT_FALSE(exact::translation_distance(square, {0, 0}, ahead));
  const std::vector<Vec2> above{{3, 1}, {4, 1}, {4, 2}, {3, 2}};  // sliding contact along y = 1
  EXPECT_DOUBLE_EQ(*exact::translation_distance(square, {1, 0}, above), 2.0);

  EXPECT_DOUBLE_EQ(exact::minimum_width({{{0, 0}, {4, 0}, {0, 3}}}), 2.4);
  EXPECT_DOUBLE_EQ(exact::minimum_width(square), 1.0);
  EXPECT_EQ(exact::minimum_width({{{0, 0}, {1, 1}, {2, 2}}}), 0.0);

  EXPECT_DOUBLE_EQ(exact::hull_area({{{0, 0}, {2, 0}, {0.5, 0.5}, {2, 2}, {0, 2}, {1, 0}}}), 4.0);
  EXPECT_EQ(exact::hull_area({{{0, 0}, {1, 1}, {3, 3}}}), 0.0);
  EXPECT_DOUBLE_EQ(exact::hull_intersection_area({{{0, 0}, {1, 1}, {1, 0}, {0, 1}, {0.5, 0.5}}}, shifted), 0.375);
  EXPECT_EQ(exact::hull_intersection_area({{{0, 0}, {1, 1}}}, square), 0.0);

  // Disjointness of points, segments and polygons; touching is not disjoint.
  EXPECT_FALSE(exact::hulls_disjoint(square, beside));
  EXPECT_TRUE(exact::hulls_disjoint(square, ahead));
  EXPECT_FALSE(exact::hulls_disjoint({{{0.5, 0.5}}}, square));
  EXPECT_FALSE(exact::hulls_disjoint({{{1, 0.5}}}, square));
  EXPECT_TRUE(exact::hulls_disjoint({{{1.5, 0.5}}}, square));
  EXPECT_FALSE(exact::hulls_disjoint({{{-1, 0.5}, {2, 0.5}}}, square));      // segment through, no vertex inside
  EXPECT_FALSE(exact::hulls_disjoint({{{-1, 2}, {2, -1}}}, square));         // segment across a corner
  EXPECT_FALSE(exact::hulls_disjoint({{{-1, 3}, {3, -1}}}, square));         // segment touching a corner
  EXPECT_TRUE(exact::hulls_disjoint({{{-1, 3.5}, {3.5, -1}}}, square));      // segment passing by
  EXPECT_FALSE(exact::hulls_disjoint({{{0, 0}, {2, 2}}}, {{{0, 2}, {2, 0}}}));  // crossing segments
  EXPECT_TRUE(exact::hulls_disjoint({{{0, 0}, {1, 1}}}, {{{2, 2}, {3, 3}}}));   // collinear, apart
  EXPECT_FALSE(exact::hulls_disjoint({{{0, 0}, {1, 1}}}, {{{1, 1}, {3, 3}}}));  // collinear, end to end
  EXPECT_FALSE(exact::hulls_disjoint({{{1, 1}}}, {{{1, 1}}}));
  EXPECT_TRUE(exact::hulls_disjoint({{{1, 1}}}, {{{1, 1 + 1e-15}}}));
  EXPECT_TRUE(exact::hulls_disjoint({}, square));

  // Crossings: a bowtie, a fold-back onto the previous edge, and simple polygons.
  EXPECT_EQ(exact::find_edge_crossing({{{0, 0}, {1, 0}, {0, 1}, {1, 1}}}), (std::pair<std::size_t, std::size_t>{1, 3}));
  EXPECT_EQ(exact::find_edge_crossing({{{0, 0}, {2, 0}, {1, 0}, {1, 1}}}), (std::pair<std::size_t, std::size_t>{0, 1}));
  EXPECT_EQ(exact::find_edge_crossing({{{0, 0}, {1, 0}, {2, 0}}}), (std::pair<std::size_t, std::size_t>{0, 2}));
  EXPECT_FALSE(exact::find_edge_crossing(square));
  EXPECT_FALSE(exact::find_edge_crossing({{{0, 0}, {0.5, 0}, {1, 0}, {1, 1}}}));  // straight vertex is fine
  EXPECT_FALSE(exact::find_edge_crossing({{{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}}}));  // reflex but simple
  // A vertex touching a non-adjacent edge.
  EXPECT_EQ(exact::find_edge_crossing({{{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}}), (std::pair<std::size_t, std::size_t>{0, 2}));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(exact::hull_area({{{0, 0}, {nan, 0}, {1, 1}}}), std::invalid_argument);
}

}  // namespace
}  // namespace pushmog::planner
