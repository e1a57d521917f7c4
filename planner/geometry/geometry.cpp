#include "pushmog/planner/geometry.hpp"

#include <algorithm>
#include <numbers>
#include <sstream>

#include "pushmog/planner/exact_geometry.hpp"

namespace pushmog::planner {

double normalize_axis(double angle) {
  double a = std::fmod(angle, std::numbers::pi);
  if (a < 0.0) a += std::numbers::pi;
  if (a >= std::numbers::pi) a -= std::numbers::pi;
  return a;
}

double normalize_angle(double angle) {
  double a = std::fmod(angle, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  if (a > std::numbers::pi) a -= 2.0 * std::numbers::pi;
  return a;
}

std::string_view to_string(PolygonDefect defect) {
  switch (defect) {
    case PolygonDefect::too_few_vertices: return "too_few_vertices";
    case PolygonDefect::not_finite: return "not_finite";
    case PolygonDefect::self_intersecting: return "self_intersecting";
    case PolygonDefect::not_convex: return "not_convex";
  }
  return "unknown";
}

Aabb Aabb::of(std::span<const Vec2> points) {
  Aabb box;
  for (const Vec2 p : points) box.expand(p);
  return box;
}

void Aabb::expand(Vec2 p) {
  min.x = std::min(min.x, p.x);
  min.y = std::min(min.y, p.y);
  max.x = std::max(max.x, p.x);
  max.y = std::max(max.y, p.y);
}

void Aabb::expand(const Aabb& o) {
  expand(o.min);
  expand(o.max);
}

Aabb Aabb::inflated(double margin) const {
  return {{min.x - margin, min.y - margin}, {max.x + margin, max.y + margin}};
}

bool Aabb::intersects(const Aabb& o) const {
  return min.x <= o.max.x && o.min.x <= max.x && min.y <= o.max.y && o.min.y <= max.y;
}

bool Aabb::contains(const Aabb& o) const {
  return min.x <= o.min.x && min.y <= o.min.y && o.max.x <= max.x && o.max.y <= max.y;
}

namespace {

double signed_area_twice(std::span<const Vec2> v) {
  double s = 0.0;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) s += cross(v[i], v[(i + 1) % n]);
  return s;
}

// A vertex is straight, and dropped, when its turn spans a triangle thinner than this relative
// to its longer edge and the outline carries on forward through it: a nanometre-scale bump on
// a centimetre edge is noise, not a vertex. An outline that doubles back (a spike) is kept, so
// that the simplicity check reports it.
constexpr double kCollinearTolerance = 1e-12;

bool nearly_collinear(Vec2 a, Vec2 b, Vec2 c) {
  const double scale = std::max(norm(b - a), norm(c - b));
  return std::abs(cross(b - a, c - b)) <= kCollinearTolerance * scale * scale + 1e-30;
}

bool is_straight(Vec2 a, Vec2 b, Vec2 c) { return nearly_collinear(a, b, c) && dot(b - a, c - b) > 0.0; }

// An outline whose every turn is clearly (far beyond rounding) to the same side, and that turns
// once in all, is a simple convex polygon; a pentagram turns the same way everywhere but twice
// around. Only outlines that fail this need the exact search for crossing edges, which also
// tells a self-intersecting outline from one that is merely not convex.
bool clearly_convex(std::span<const Vec2> v) {
  constexpr double kClearTurn = 1e-9;
  double turning = 0.0;
  int side = 0;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    const Vec2 a = v[i] - v[(i + n - 1) % n], b = v[(i + 1) % n] - v[i];
    const double c = cross(a, b), scale = std::max(norm(a), norm(b));
    if (std::abs(c) <= kClearTurn * scale * scale) return false;
    const int s = c > 0.0 ? 1 : -1;
    if (side != 0 && s != side) return false;
    side = s;
    turning += std::atan2(c, dot(a, b));
  }
  return std::abs(std::abs(turning) - 2.0 * std::numbers::pi) < 1e-6;
}

}  // namespace

ConvexPolygon::ConvexPolygon(std::vector<Vec2> ccw_vertices) : vertices_(std::move(ccw_vertices)) {
  // Centroid relative to the first vertex keeps the products small and precise.
  const Vec2 origin = vertices_.front();
  double twice_area = 0.0;
  Vec2 acc;
  for (std::size_t i = 0, n = vertices_.size(); i < n; ++i) {
    const Vec2 p = vertices_[i] - origin, q = vertices_[(i + 1) % n] - origin;
    const double c = cross(p, q);
    twice_area += c;
    acc += (p + q) * c;
  }
  area_ = 0.5 * twice_area;
  centroid_ = origin + acc / (3.0 * twice_area);
  bounds_ = Aabb::of(vertices_);
}

ConvexPolygon ConvexPolygon::from_points(std::span<const Vec2> points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y)) {
      throw InvalidPolygon(PolygonDefect::not_finite, i, "not a finite number (vertex " + std::to_string(i) + ")");
    }
  }
  // Keep the caller's indices alongside so that errors name the vertex the caller sent.
  std::vector<Vec2> v;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!v.empty() && norm(points[i] - v.back()) <= kDuplicateTolerance) continue;
    v.push_back(points[i]);
    index.push_back(i);
  }
  while (v.size() > 1 && norm(v.front() - v.back()) <= kDuplicateTolerance) {
    v.pop_back();
    index.pop_back();
  }
  // Drop collinear vertices until none is left (removing one can expose another).
  for (bool changed = true; changed && v.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < v.size() && v.size() >= 3; ++i) {
      const std::size_t n = v.size();
      if (is_straight(v[(i + n - 1) % n], v[i], v[(i + 1) % n])) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        index.erase(index.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      }
    }
  }
  if (v.size() < 3) {
    throw InvalidPolygon(PolygonDefect::too_few_vertices, 0,
                         "fewer than 3 distinct, non-collinear vertices");
  }
  if (const auto crossing = clearly_convex(v) ? std::nullopt : exact::find_edge_crossing(v)) {
    std::ostringstream out;
    out << "self-intersecting (edge from vertex " << index[crossing->first] << " crosses edge from vertex "
        << index[crossing->second] << ")";
    throw InvalidPolygon(PolygonDefect::self_intersecting, index[crossing->first], out.str());
  }
  if (signed_area_twice(v) < 0.0) {
    std::reverse(v.begin(), v.end());
    std::reverse(index.begin(), index.end());
  }
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    if (cross(v[i] - v[(i + n - 1) % n], v[(i + 1) % n] - v[i]) < 0.0) {
      throw InvalidPolygon(PolygonDefect::not_convex, index[i],
                           "not convex (reflex vertex " + std::to_string(index[i]) + ")");
    }
  }
  return ConvexPolygon(std::move(v));
}

ConvexPolygon ConvexPolygon::rectangle(Vec2 center, double axis_angle, double half_length_x,
                                       double half_length_y) {
  const Vec2 ax = unit_vector(axis_angle) * half_length_x;
  const Vec2 ay = perp(unit_vector(axis_angle)) * half_length_y;
  return ConvexPolygon({center - ax - ay, center + ax - ay, center + ax + ay, center - ax + ay});
}

ConvexPolygon ConvexPolygon::translated(Vec2 offset) const {
  ConvexPolygon out = *this;
  for (Vec2& p : out.vertices_) p += offset;
  out.centroid_ += offset;
  out.bounds_ = {bounds_.min + offset, bounds_.max + offset};
  return out;
}

ConvexPolygon ConvexPolygon::rotated(double angle, Vec2 pivot) const {
  std::vector<Vec2> v;
  v.reserve(vertices_.size());
  for (const Vec2& p : vertices_) v.push_back(pivot + rotate(p - pivot, angle));
  return ConvexPolygon(std::move(v));
}

std::pair<double, double> ConvexPolygon::project(Vec2 direction) const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec2& p : vertices_) {
    const double d = dot(p, direction);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return {lo, hi};
}

ConvexPolygon convex_hull(std::span<const Vec2> points) {
  std::vector<Vec2> p(points.begin(), points.end());
  std::sort(p.begin(), p.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) throw InvalidPolygon(PolygonDefect::too_few_vertices, 0, "hull spans no area");
  std::vector<Vec2> h(2 * p.size());
  std::size_t k = 0;
  // Strict turns only (beyond rounding), so collinear points never become vertices.
  auto keep = [&](Vec2 q, std::size_t floor) {
    while (k >= floor && (cross(h[k - 1] - h[k - 2], q - h[k - 1]) <= 0.0 || nearly_collinear(h[k - 2], h[k - 1], q))) --k;
    h[k++] = q;
  };
  for (const Vec2& q : p) keep(q, 2);
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) keep(p[i], lower);
  h.resize(k - 1);
  if (h.size() < 3 || signed_area_twice(h) <= 0.0) {
    throw InvalidPolygon(PolygonDefect::too_few_vertices, 0, "hull spans no area");
  }
  return ConvexPolygon(std::move(h));
}

Width minimum_width(const ConvexPolygon& polygon) {
  const auto& v = polygon.vertices();
  const std::size_t n = v.size();
  Width best{std::numeric_limits<double>::infinity(), {}};
  // Rotating calipers: the antipodal vertex of edge i only moves forward as i advances.
  std::size_t j = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], e = v[(i + 1) % n] - a;
    const double len = norm(e);
    auto height = [&](std::size_t k) { return cross(e, v[k % n] - a); };
    while (height(j + 1) > height(j)) j = (j + 1) % n;
    const double w = height(j) / len;
    if (w < best.width) best = {w, perp(e) / len};
  }
  return best;
}

double penetration_depth(const ConvexPolygon& a, const ConvexPolygon& b) {
  double depth = std::numeric_limits<double>::infinity();
  auto axes_of = [&](const ConvexPolygon& p) {
    const auto& v = p.vertices();
    for (std::size_t i = 0, n = v.size(); i < n; ++i) {
      const Vec2 e = v[(i + 1) % n] - v[i];
      const Vec2 axis = perp(e) / norm(e);
      const auto [alo, ahi] = a.project(axis);
      const auto [blo, bhi] = b.project(axis);
      depth = std::min(depth, std::min(ahi, bhi) - std::max(alo, blo));
    }
  };
  axes_of(a);
  axes_of(b);
  return depth;
}

bool overlaps(const ConvexPolygon& a, const ConvexPolygon& b, double tolerance) {
  const Aabb& ba = a.bounds();
  const Aabb& bb = b.bounds();
  if (!ba.inflated(-tolerance).intersects(bb)) return false;
  return penetration_depth(a, b) > tolerance;
}

namespace {

// Whether the moving box, swept along `d` for t >= 0, ever meets the obstacle's box: most
// pairs a planner asks about are nowhere near each other's path.
bool boxes_may_meet(const Aabb& m, Vec2 d, const Aabb& o) {
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  auto axis = [&](double mmin, double mmax, double omin, double omax, double v) {
    if (v == 0.0) return mmin <= omax && omin <= mmax;
    double t0 = (omin - mmax) / v, t1 = (omax - mmin) / v;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
    return lo <= hi;
  };
  return axis(m.min.x, m.max.x, o.min.x, o.max.x, d.x) && axis(m.min.y, m.max.y, o.min.y, o.max.y, d.y);
}

}  // namespace

double translation_distance(const ConvexPolygon& moving, Vec2 direction, const ConvexPolygon& obstacle) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!boxes_may_meet(moving.bounds(), direction, obstacle.bounds())) return kInf;
  // Separating axes over time: along each edge normal n the projections overlap for t in an
  // interval, so the polygons intersect for t in the intersection of those intervals. The
  // same intervals narrowed by the tolerance tell whether the contact ever becomes an
  // overlap; one that only grazes or slides along a face does not stop the motion.
  double lo = -kInf, hi = kInf, lo_deep = -kInf, hi_deep = kInf;
  auto axes_of = [&](const ConvexPolygon& p) {
    const auto& v = p.vertices();
    for (std::size_t i = 0, n = v.size(); i < n; ++i) {
      const Vec2 e = v[(i + 1) % n] - v[i];
      const Vec2 axis = perp(e) / norm(e);
      const auto [alo, ahi] = moving.project(axis);
      const auto [blo, bhi] = obstacle.project(axis);
      const double speed = dot(direction, axis);
      if (speed == 0.0) {
        if (std::min(ahi, bhi) - std::max(alo, blo) <= kOverlapTolerance) lo_deep = kInf;
        continue;
      }
      double t0 = (blo - ahi) / speed, t1 = (bhi - alo) / speed;
      double d0 = (blo - ahi + kOverlapTolerance) / speed, d1 = (bhi - alo - kOverlapTolerance) / speed;
      if (speed < 0.0) {
        std::swap(t0, t1);
        std::swap(d0, d1);
      }
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
      lo_deep = std::max(lo_deep, d0);
      hi_deep = std::min(hi_deep, d1);
    }
  };
  axes_of(moving);
  axes_of(obstacle);
  if (std::max(lo_deep, 0.0) > hi_deep) return kInf;
  return std::max(lo, 0.0);
}

ConvexPolygon swept_hull(const ConvexPolygon& polygon, Vec2 displacement) {
  std::vector<Vec2> pts = polygon.vertices();
  pts.reserve(2 * pts.size());
  for (const Vec2& p : polygon.vertices()) pts.push_back(p + displacement);
  return convex_hull(pts);
}

bool sweep_overlaps(const ConvexPolygon& moving, Vec2 displacement, const ConvexPolygon& obstacle,
                    double tolerance) {
  Aabb swept = moving.bounds();
  swept.expand(moving.bounds().min + displacement);
  swept.expand(moving.bounds().max + displacement);
  if (!swept.inflated(-tolerance).intersects(obstacle.bounds())) return false;
  return overlaps(swept_hull(moving, displacement), obstacle, tolerance);
}

bool inside_box(const ConvexPolygon& inner, Vec2 box_min, Vec2 box_max) {
  const Aabb& b = inner.bounds();
  return box_min.x <= b.min.x && box_min.y <= b.min.y && b.max.x <= box_max.x && b.max.y <= box_max.y;
}

}  // namespace pushmog::planner
