// Unit tests with hand-computed values for geometry.hpp and gripper.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "pushmog/planner/geometry.hpp"
#include "pushmog/planner/gripper.hpp"

namespace pushmog::planner {

// Readable defect names in failure messages (found by argument-dependent lookup, so it must be
// in the enum's namespace, not the anonymous one).
void PrintTo(PolygonDefect defect, std::ostream* out) { *out << to_string(defect); }

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The axis-aligned box [x0, x1] x [y0, y1].
ConvexPolygon box(double x0, double y0, double x1, double y1) {
  const std::vector<Vec2> v{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return ConvexPolygon::from_points(v);
}

// The defect from_points reports for `points` (fails the test when it accepts them).
InvalidPolygon defect_of(const std::vector<Vec2>& points) {
  try {
    ConvexPolygon::from_points(points);
  } catch (const InvalidPolygon& e) {
    return e;
  }
  ADD_FAILURE() << "from_points accepted an invalid vertex list";
  return InvalidPolygon(PolygonDefect::too_few_vertices, std::numeric_limits<std::size_t>::max(), "accepted");
}

bool is_ccw_strictly_convex(const ConvexPolygon& p) {
  const auto& v = p.vertices();
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    if (cross(v[(i + 1) % n] - v[i], v[(i + 2) % n] - v[(i + 1) % n]) <= 0.0) return false;
  }
  return true;
}

bool contains_vertex(const ConvexPolygon& p, Vec2 q) {
  return std::any_of(p.vertices().begin(), p.vertices().end(),
                     [&](Vec2 v) { return std::abs(v.x - q.x) < 1e-12 && std::abs(v.y - q.y) < 1e-12; });
}

TEST(ConvexPolygon, AreaAndCentroidOfUnitSquare) {
  const ConvexPolygon square = box(0, 0, 1, 1);
  EXPECT_DOUBLE_EQ(square.area(), 1.0);
  EXPECT_DOUBLE_EQ(square.centroid().x, 0.5);
  EXPECT_DOUBLE_EQ(square.centroid().y, 0.5);
  EXPECT_EQ(square.size(), 4u);
  EXPECT_EQ(square.bounds().min, (Vec2{0, 0}));
  EXPECT_EQ(square.bounds().max, (Vec2{1, 1}));
}

TEST(ConvexPolygon, AreaAndCentroidOfTriangle) {
  // Legs 4 and 3: area 6, centroid at the mean of the vertices.
  const std::vector<Vec2> v{{1, 1}, {5, 1}, {1, 4}};
  const ConvexPolygon t = ConvexPolygon::from_points(v);
  EXPECT_DOUBLE_EQ(t.area(), 6.0);
  EXPECT_DOUBLE_EQ(t.centroid().x, 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(t.centroid().y, 2.0);
}

TEST(ConvexPolygon, ClockwiseInputIsReversed) {
  const std::vector<Vec2> clockwise{{0, 0}, {0, 2}, {3, 2}, {3, 0}};
  const ConvexPolygon p = ConvexPolygon::from_points(clockwise);
  EXPECT_DOUBLE_EQ(p.area(), 6.0);
  EXPECT_TRUE(is_ccw_strictly_convex(p));
  ASSERT_EQ(p.size(), 4u);
  for (const Vec2& q : clockwise) EXPECT_TRUE(contains_vertex(p, q)) << q.x << ", " << q.y;
}

TEST(ConvexPolygon, DuplicateVerticesAreRemoved) {
  // A repeat within kDuplicateTolerance, an exact repeat and a closing repeat of the first vertex.
  const std::vector<Vec2> v{{0, 0}, {1, 0}, {1 + 1e-10, 0}, {1, 1}, {1, 1}, {0, 1}, {0, 0}};
  const ConvexPolygon p = ConvexPolygon::from_points(v);
  EXPECT_EQ(p.size(), 4u);
  EXPECT_NEAR(p.area(), 1.0, 1e-9);
}

TEST(ConvexPolygon, CollinearVerticesAreRemoved) {
  // Midpoints of two sides and a vertex a nanometre-scale bump off a side.
  const std::vector<Vec2> v{{0, 0}, {0.5, 0}, {1, 0}, {1, 0.5}, {1, 1}, {0.5, 1 + 1e-14}, {0, 1}};
  const ConvexPolygon p = ConvexPolygon::from_points(v);
  EXPECT_EQ(p.size(), 4u);
  EXPECT_FALSE(contains_vertex(p, {0.5, 0}));
  EXPECT_FALSE(contains_vertex(p, {1, 0.5}));
  EXPECT_NEAR(p.area(), 1.0, 1e-12);
  EXPECT_TRUE(is_ccw_strictly_convex(p));
}

TEST(PolygonDefects, TooFewVertices) {
  const InvalidPolygon two = defect_of({{0, 0}, {1, 0}});
  EXPECT_EQ(two.defect(), PolygonDefect::too_few_vertices);
  EXPECT_EQ(two.vertex(), 0u);
  EXPECT_EQ(defect_of({}).defect(), PolygonDefect::too_few_vertices);
  // Three distinct points on a line, and three points two of which are duplicates.
  EXPECT_EQ(defect_of({{0, 0}, {1, 1}, {2, 2}}).defect(), PolygonDefect::too_few_vertices);
  EXPECT_EQ(defect_of({{0, 0}, {1, 0}, {1, 1e-10}}).defect(), PolygonDefect::too_few_vertices);
}

TEST(PolygonDefects, NotFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const InvalidPolygon with_nan = defect_of({{0, 0}, {1, 0}, {1, nan}, {0, 1}});
  EXPECT_EQ(with_nan.defect(), PolygonDefect::not_finite);
  EXPECT_EQ(with_nan.vertex(), 2u);
  const InvalidPolygon with_inf = defect_of({{0, 0}, {kInf, 0}, {1, 1}, {0, 1}});
  EXPECT_EQ(with_inf.defect(), PolygonDefect::not_finite);
  EXPECT_EQ(with_inf.vertex(), 1u);
  EXPECT_EQ(defect_of({{0, 0}, {1, 0}, {1, 1}, {-kInf, 1}}).vertex(), 3u);
}

TEST(PolygonDefects, BowtieSelfIntersection) {
  // Edge 1 ((1,0) -> (0,1)) crosses edge 3 ((1,1) -> (0,0)) at (0.5, 0.5).
  const InvalidPolygon bowtie = defect_of({{0, 0}, {1, 0}, {0, 1}, {1, 1}});
  EXPECT_EQ(bowtie.defect(), PolygonDefect::self_intersecting);
  EXPECT_EQ(bowtie.vertex(), 1u);
  // The same bowtie after a duplicate of the first vertex: the index is the caller's.
  const InvalidPolygon shifted = defect_of({{0, 0}, {0, 0}, {1, 0}, {0, 1}, {1, 1}});
  EXPECT_EQ(shifted.defect(), PolygonDefect::self_intersecting);
  EXPECT_EQ(shifted.vertex(), 2u);
}

TEST(PolygonDefects, Pentagram) {
  // Every second point of a regular pentagon: edge 0 (p0 -> p2) crosses edge 2 (p4 -> p1).
  std::vector<Vec2> star;
  for (int k : {0, 2, 4, 1, 3}) star.push_back(unit_vector(kPi / 2 + 2 * kPi * k / 5));
  const InvalidPolygon e = defect_of(star);
  EXPECT_EQ(e.defect(), PolygonDefect::self_intersecting);
  EXPECT_EQ(e.vertex(), 0u);
}

TEST(PolygonDefects, ReflexVertex) {
  // A square with a notch in the top: (1, 1) is reflex.
  const InvalidPolygon ccw = defect_of({{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}});
  EXPECT_EQ(ccw.defect(), PolygonDefect::not_convex);
  EXPECT_EQ(ccw.vertex(), 3u);
  // The same list clockwise: the caller's index of (1, 1) is now 1.
  const InvalidPolygon cw = defect_of({{0, 2}, {1, 1}, {2, 2}, {2, 0}, {0, 0}});
  EXPECT_EQ(cw.defect(), PolygonDefect::not_convex);
  EXPECT_EQ(cw.vertex(), 1u);
}

TEST(PolygonDefects, FoldBackSpikeIsSelfIntersecting) {
  // The polyline runs out along the bottom edge to (2, 0) and back over it to (1, 0): edges 0
  // and 1 overlap in the segment (1,0)-(2,0), so the list is not a simple polygon (the exact
  // check, exact::find_edge_crossing, reports edges 0 and 1). It must not be mistaken for a
  // collinear vertex and silently dropped.
  const InvalidPolygon spike = defect_of({{0, 0}, {2, 0}, {1, 0}, {1, 1}});
  EXPECT_EQ(spike.defect(), PolygonDefect::self_intersecting);
  // A spike sticking out of a side of a square, out to (2, 2) and back to (2, 1.5).
  EXPECT_EQ(defect_of({{0, 0}, {1, 0}, {1, 1}, {2, 2}, {1.5, 1.5}, {0, 1}}).defect(),
            PolygonDefect::self_intersecting);
}

TEST(MinimumWidth, Square) {
  const Width w = minimum_width(box(0, 0, 1, 1));
  EXPECT_DOUBLE_EQ(w.width, 1.0);
  EXPECT_DOUBLE_EQ(std::max(std::abs(w.normal.x), std::abs(w.normal.y)), 1.0);
  EXPECT_NEAR(norm(w.normal), 1.0, 1e-15);
}

TEST(MinimumWidth, RotatedRectangleSqueezesAcrossItsShortSide) {
  const double angle = 0.3;
  const ConvexPolygon r = ConvexPolygon::rectangle({0.2, -0.1}, angle, 0.05, 0.015);
  const Width w = minimum_width(r);
  EXPECT_NEAR(w.width, 0.03, 1e-15);
  // The squeeze axis is the rectangle's local y axis, either sign.
  EXPECT_NEAR(std::abs(dot(w.normal, unit_vector(angle + kPi / 2))), 1.0, 1e-15);
}

TEST(MinimumWidth, TriangleSqueezesOntoItsLongestSide) {
  // Heights of the 3-4-5 triangle: 3 onto the 4 side, 4 onto the 3 side, 12/5 onto the hypotenuse.
  const std::vector<Vec2> v{{0, 0}, {4, 0}, {0, 3}};
  const Width w = minimum_width(ConvexPolygon::from_points(v));
  EXPECT_DOUBLE_EQ(w.width, 2.4);
  EXPECT_NEAR(std::abs(dot(w.normal, {0.6, 0.8})), 1.0, 1e-15);
}

TEST(Overlaps, TouchingSquaresDoNotOverlap) {
  const ConvexPolygon a = box(0, 0, 1, 1);
  const ConvexPolygon side = box(1, 0, 2, 1);
  const ConvexPolygon corner = box(1, 1, 2, 2);
  EXPECT_DOUBLE_EQ(penetration_depth(a, side), 0.0);
  EXPECT_FALSE(overlaps(a, side));
  EXPECT_FALSE(overlaps(side, a));
  EXPECT_FALSE(overlaps(a, corner));
}

TEST(Overlaps, OverlappingAndSeparatedSquares) {
  const ConvexPolygon a = box(0, 0, 1, 1);
  const ConvexPolygon overlapping = box(0.5, 0.25, 1.5, 1.25);
  EXPECT_DOUBLE_EQ(penetration_depth(a, overlapping), 0.5);
  EXPECT_TRUE(overlaps(a, overlapping));
  EXPECT_TRUE(overlaps(overlapping, a));
  // Overlapping by less than the tolerance counts as touching.
  EXPECT_FALSE(overlaps(a, box(0.9, 0, 1.9, 1), 0.2));
  const ConvexPolygon apart = box(1.25, 0, 2, 1);
  EXPECT_DOUBLE_EQ(penetration_depth(a, apart), -0.25);
  EXPECT_FALSE(overlaps(a, apart));
  // Containment is overlap.
  EXPECT_TRUE(overlaps(a, box(0.4, 0.4, 0.6, 0.6)));
}

TEST(TranslationDistance, HeadOn) {
  const ConvexPolygon moving = box(0, 0, 1, 1);
  EXPECT_DOUBLE_EQ(translation_distance(moving, {1, 0}, box(2, 0, 3, 1)), 1.0);
  EXPECT_DOUBLE_EQ(translation_distance(moving, {0, -1}, box(0.2, -3, 0.4, -0.5)), 0.5);
  // Diagonally, corner (1, 1) onto corner (2, 2).
  EXPECT_NEAR(translation_distance(moving, Vec2{1, 1} / std::sqrt(2.0), box(2, 2, 3, 3)), std::sqrt(2.0), 1e-15);
}

TEST(TranslationDistance, Glancing) {
  const ConvexPolygon moving = box(0, 0, 1, 1);
  // The obstacle's corner (2, 0.999) is first met by the moving square's right edge.
  EXPECT_DOUBLE_EQ(translation_distance(moving, {1, 0}, box(2, 0.999, 3, 2)), 1.0);
  // Sliding contact: the top edge runs along the obstacle's bottom edge from x = 2 on, but the
  // two never overlap, so nothing stops the motion (the same notion of touching as overlaps()).
  EXPECT_EQ(translation_distance(moving, {1, 0}, box(2, 1, 3, 2)), std::numeric_limits<double>::infinity());
  // A hair deeper and it is a real contact.
  EXPECT_DOUBLE_EQ(translation_distance(moving, {1, 0}, box(2, 0.9999, 3, 2)), 1.0);
}

TEST(TranslationDistance, Missing) {
  const ConvexPolygon moving = box(0, 0, 1, 1);
  EXPECT_EQ(translation_distance(moving, {1, 0}, box(2, 1.001, 3, 2)), kInf);
  EXPECT_EQ(translation_distance(moving, {-1, 0}, box(2, 0, 3, 1)), kInf);  // moving away
  EXPECT_EQ(translation_distance(moving, {0, 1}, box(2, 0, 3, 1)), kInf);   // parallel, beside
}

TEST(TranslationDistance, AlreadyOverlapping) {
  const ConvexPolygon moving = box(0, 0, 1, 1);
  EXPECT_EQ(translation_distance(moving, {1, 0}, box(0.5, 0.5, 1.5, 1.5)), 0.0);
  EXPECT_EQ(translation_distance(moving, {-1, 0}, box(0.5, 0.5, 1.5, 1.5)), 0.0);
}

TEST(SweptHull, StraightAndDiagonalSweeps) {
  const ConvexPolygon square = box(0, 0, 1, 1);
  const ConvexPolygon along = swept_hull(square, {2, 0});
  EXPECT_EQ(along.size(), 4u);  // the collinear start and end edges merge
  EXPECT_DOUBLE_EQ(along.area(), 3.0);
  EXPECT_EQ(along.bounds().max, (Vec2{3, 1}));
  // Diagonal: a hexagon of area 1 + |d| * (width across d) = 1 + sqrt(2) * sqrt(2).
  const ConvexPolygon diagonal = swept_hull(square, {1, 1});
  EXPECT_EQ(diagonal.size(), 6u);
  EXPECT_DOUBLE_EQ(diagonal.area(), 3.0);
  EXPECT_TRUE(is_ccw_strictly_convex(diagonal));
}

TEST(SweptHull, SweepOverlapsCatchesAnObstacleMidPath) {
  const ConvexPolygon square = box(0, 0, 1, 1);
  const ConvexPolygon obstacle = box(1.5, 0.2, 2, 0.4);
  EXPECT_FALSE(overlaps(square, obstacle));
  EXPECT_FALSE(overlaps(square.translated({3, 0}), obstacle));
  EXPECT_TRUE(sweep_overlaps(square, {3, 0}, obstacle));
  EXPECT_FALSE(sweep_overlaps(square, {3, 0}, box(1.5, 1.5, 2, 2)));
  EXPECT_FALSE(sweep_overlaps(square, {3, 0}, box(1.5, 1, 2, 2)));  // grazing along y = 1
}

TEST(ConvexHull, DropsInteriorAndCollinearPoints) {
  const std::vector<Vec2> points{{0, 0}, {2, 0}, {1, 0}, {0.5, 0.5}, {2, 2}, {0, 2}, {2, 1}, {0, 0}};
  const ConvexPolygon hull = convex_hull(points);
  EXPECT_EQ(hull.size(), 4u);
  EXPECT_DOUBLE_EQ(hull.area(), 4.0);
  EXPECT_TRUE(is_ccw_strictly_convex(hull));
  const std::vector<Vec2> collinear{{0, 0}, {1, 1}, {3, 3}};
  EXPECT_THROW(convex_hull(collinear), InvalidPolygon);
}

TEST(ConvexPolygon, Rectangle) {
  // Local x along +y (angle pi/2): 2 * 0.5 long along y, 2 * 0.25 wide along x.
  const ConvexPolygon r = ConvexPolygon::rectangle({1, 2}, kPi / 2, 0.5, 0.25);
  EXPECT_EQ(r.size(), 4u);
  EXPECT_DOUBLE_EQ(r.area(), 0.5);
  EXPECT_NEAR(r.centroid().x, 1.0, 1e-15);
  EXPECT_NEAR(r.centroid().y, 2.0, 1e-15);
  EXPECT_NEAR(r.bounds().min.x, 0.75, 1e-15);
  EXPECT_NEAR(r.bounds().max.x, 1.25, 1e-15);
  EXPECT_NEAR(r.bounds().min.y, 1.5, 1e-15);
  EXPECT_NEAR(r.bounds().max.y, 2.5, 1e-15);
  EXPECT_TRUE(is_ccw_strictly_convex(r));
}

TEST(ConvexPolygon, TranslatedAndRotated) {
  const ConvexPolygon square = box(0, 0, 1, 1);
  const ConvexPolygon moved = square.translated({2, -1});
  EXPECT_EQ(moved.bounds().min, (Vec2{2, -1}));
  EXPECT_DOUBLE_EQ(moved.centroid().x, 2.5);
  const ConvexPolygon turned = square.rotated(kPi / 2, {0, 0});
  EXPECT_NEAR(turned.bounds().min.x, -1.0, 1e-15);
  EXPECT_NEAR(turned.bounds().max.y, 1.0, 1e-15);
  EXPECT_NEAR(turned.centroid().x, -0.5, 1e-15);
  EXPECT_DOUBLE_EQ(turned.area(), 1.0);
  const auto [lo, hi] = square.project(Vec2{1, 1} / std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, std::sqrt(2.0));
}

TEST(Gripper, Robotiq2F85Defaults) {
  const Gripper g;
  EXPECT_DOUBLE_EQ(g.max_opening, 0.085);
  EXPECT_DOUBLE_EQ(g.pad_width, 0.022);
  EXPECT_DOUBLE_EQ(g.pad_thickness, 0.008);
  EXPECT_DOUBLE_EQ(g.push_opening(), 0.085 * 0.3);
  EXPECT_NO_THROW(g.validate());
  Gripper bad = g;
  bad.pad_width = -0.01;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = g;
  bad.push_opening_fraction = 1.5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Gripper, PadsAndClosingRegionAlongX) {
  const Gripper g;
  const JawPose pose{{0.1, 0.2}, 0.0, 0.05};
  const auto pads = pad_polygons(g, pose);
  // The -axis pad first; inner faces at 0.1 -/+ 0.025, 8 mm thick along x, 22 mm wide along y.
  EXPECT_NEAR(pads[0].bounds().min.x, 0.067, 1e-15);
  EXPECT_NEAR(pads[0].bounds().max.x, 0.075, 1e-15);
  EXPECT_NEAR(pads[1].bounds().min.x, 0.125, 1e-15);
  EXPECT_NEAR(pads[1].bounds().max.x, 0.133, 1e-15);
  for (const ConvexPolygon& pad : pads) {
    EXPECT_NEAR(pad.bounds().min.y, 0.189, 1e-15);
    EXPECT_NEAR(pad.bounds().max.y, 0.211, 1e-15);
    EXPECT_NEAR(pad.area(), 0.008 * 0.022, 1e-18);
  }
  const ConvexPolygon region = closing_region(g, pose);
  EXPECT_NEAR(region.bounds().min.x, 0.075, 1e-15);
  EXPECT_NEAR(region.bounds().max.x, 0.125, 1e-15);
  EXPECT_NEAR(region.bounds().min.y, 0.189, 1e-15);
  EXPECT_NEAR(region.bounds().max.y, 0.211, 1e-15);
  // The pads touch the closing region but do not overlap it.
  EXPECT_FALSE(overlaps(pads[0], region));
  EXPECT_FALSE(overlaps(pads[1], region));
}

TEST(Gripper, PadsAlongARotatedAxis) {
  const Gripper g;
  const JawPose pose{{-0.3, 0.05}, kPi / 3, g.max_opening};
  const Vec2 axis = unit_vector(pose.axis), across = perp(axis);
  const double c = dot(pose.center, axis);
  const auto pads = pad_polygons(g, pose);
  const auto [lo0, hi0] = pads[0].project(axis);
  const auto [lo1, hi1] = pads[1].project(axis);
  EXPECT_NEAR(hi0, c - 0.0425, 1e-15);  // inner face of the -axis pad
  EXPECT_NEAR(lo0, c - 0.0505, 1e-15);
  EXPECT_NEAR(lo1, c + 0.0425, 1e-15);  // inner face of the +axis pad
  EXPECT_NEAR(hi1, c + 0.0505, 1e-15);
  for (const ConvexPolygon& pad : pads) {
    const auto [lo, hi] = pad.project(across);
    EXPECT_NEAR(hi - lo, 0.022, 1e-15);
    EXPECT_NEAR(0.5 * (lo + hi), dot(pose.center, across), 1e-15);
  }
  const auto [rlo, rhi] = closing_region(g, pose).project(axis);
  EXPECT_NEAR(rlo, c - 0.0425, 1e-15);
  EXPECT_NEAR(rhi, c + 0.0425, 1e-15);
}

TEST(Gripper, PadsSweepHitsWhatLiesInEitherPadsPath) {
  const Gripper g;
  // Push-opening jaws across y, carried 50 mm along +x: each pad sweeps a 72 mm x 8 mm band.
  const JawPose pose{{0.0, 0.0}, kPi / 2, g.push_opening()};
  const Vec2 path{0.05, 0.0};
  const double inner = 0.5 * g.push_opening();
  // In the +y pad's band, ahead of the pad: hit.
  EXPECT_TRUE(pads_sweep_overlaps(g, pose, path, box(0.04, inner + 0.002, 0.05, inner + 0.004)));
  // Between the pads (where the pushed object rides): no pad touches it.
  EXPECT_FALSE(pads_sweep_overlaps(g, pose, path, box(0.02, -inner + 0.001, 0.03, inner - 0.001)));
  // Beyond where the path ends: clear; a path 10 mm longer reaches it.
  EXPECT_FALSE(pads_sweep_overlaps(g, pose, path, box(0.062, -0.02, 0.07, -inner - 0.001)));
  EXPECT_TRUE(pads_sweep_overlaps(g, pose, path + Vec2{0.01, 0.0}, box(0.062, -0.02, 0.07, -inner - 0.001)));
}

TEST(Angles, NormalizeAxis) {
  EXPECT_DOUBLE_EQ(normalize_axis(0.0), 0.0);
  EXPECT_DOUBLE_EQ(normalize_axis(kPi / 4), kPi / 4);
  EXPECT_NEAR(normalize_axis(-kPi / 4), 3 * kPi / 4, 1e-15);
  EXPECT_NEAR(normalize_axis(5 * kPi / 4), kPi / 4, 1e-15);
  EXPECT_NEAR(normalize_axis(-7 * kPi / 4), kPi / 4, 1e-15);
  EXPECT_DOUBLE_EQ(normalize_axis(kPi), 0.0);  // the same undirected axis as 0
  EXPECT_DOUBLE_EQ(normalize_axis(-kPi), 0.0);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double n = normalize_axis(a);
    EXPECT_GE(n, 0.0);
    EXPECT_LT(n, kPi);
    EXPECT_NEAR(std::sin(2 * n), std::sin(2 * a), 1e-12);  // same axis: a differs by a multiple of pi
    EXPECT_NEAR(std::cos(2 * n), std::cos(2 * a), 1e-12);
  }
}

TEST(Angles, NormalizeAngle) {
  EXPECT_DOUBLE_EQ(normalize_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(normalize_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(normalize_angle(-kPi), kPi);  // (-pi, pi]
  EXPECT_NEAR(normalize_angle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(normalize_angle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(normalize_angle(2 * kPi + 0.5), 0.5, 1e-15);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double n = normalize_angle(a);
    EXPECT_GT(n, -kPi);
    EXPECT_LE(n, kPi);
    EXPECT_NEAR(std::sin(n), std::sin(a), 1e-12);
    EXPECT_NEAR(std::cos(n), std::cos(a), 1e-12);
  }
}

TEST(TranslationDistance, FaceToFaceSlideWithinRoundingIsNotAContact) {
  // Two rotated boxes face to face, pushed along the shared face (found against the exact
  // oracle): their SAT depth is 1.4e-17 m, rounding; they never overlap, so nothing stops.
  const ConvexPolygon obstacle = ConvexPolygon::from_points(std::vector<Vec2>{
      {-0.16324552306676796, -0.19209617948776886}, {-0.13997758824804693, -0.22067190286896327},
      {-0.098512826672697382, -0.18690900011620309}, {-0.12178076149141841, -0.15833327673500869}});
  const ConvexPolygon moving = ConvexPolygon::from_points(std::vector<Vec2>{
      {-0.11205779600293664, -0.19793806346810378}, {-0.091229030416365292, -0.22351820405259248},
      {-0.0742060326592624, -0.20965713754702259}, {-0.095034798245833746, -0.18407699696253388}});
  const Vec2 d{0.77544739970493615, 0.63141217147822948};
  EXPECT_FALSE(overlaps(moving, obstacle));
  EXPECT_EQ(translation_distance(moving, d, obstacle), std::numeric_limits<double>::infinity());
  EXPECT_EQ(translation_distance(moving, -d, obstacle), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace pushmog::planner
