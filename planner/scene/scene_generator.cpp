// Random scenes after the paper's protocol (Sec. V): convex polygons of min_sides..max_sides
// sides, each inside a circle of radius max_radius, the circles placed uniformly at random
// without overlap.
#include "pushmog/planner/scene_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pushmog/planner/spatial_grid.hpp"

namespace pushmog::planner {
namespace {

// Draws from std::mt19937_64 with our own mappings: the standard distributions' outputs are
// implementation-defined, and a seed must give the same scene with every standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1), from the top 53 bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // Uniform in [lo, hi], unbiased (rejects the incomplete top block of the 64-bit range).
  int integer(int lo, int hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t draw = engine_();
    while (draw >= limit) draw = engine_();
    return lo + static_cast<int>(draw % span);
  }

 private:
  std::mt19937_64 engine_;
};

// Vertices sit on a micrometre grid: the wire format rounds to 1e-6 m, so a generated scene
// written to JSON reads back as exactly the scene that was generated (and planned).
double to_micrometre_grid(double metres) { return std::round(metres * 1e6) / 1e6; }
Vec2 to_micrometre_grid(Vec2 p) { return {to_micrometre_grid(p.x), to_micrometre_grid(p.y)}; }

// Placement circles are kept this much further apart, and this far inside the workspace, than
// the radius requires, so that the grid rounding above cannot make neighbours touch or push a
// vertex outside.
constexpr double kPlacementMargin = 1e-5;

// Bounded retries: a shape draw fails on a reflex vertex or a too-large circumradius; a
// placement draw fails when its circle hits a placed one.
constexpr int kShapeAttempts = 10'000;
constexpr int kPlacementAttemptsPerObject = 100'000;

// Each vertex is at least this fraction of the even spacing 2 pi / n from its neighbours, so
// that no vertex is nearly collinear with its neighbours (it would be merged away) and shapes
// are not slivers.
constexpr double kMinAngularGapFraction = 0.35;
// Every vertex turns the outline by at least this much, and no edge is shorter than this
// (metres): a vertex within half a millimetre of its neighbours' chord is no corner to
// anything that looks at it.
constexpr double kMinCornerTurn = 15.0 * std::numbers::pi / 180.0;
constexpr double kMinEdge = 0.005;
// Vertex radii vary by up to this fraction: irregular shapes, mostly still convex.
constexpr double kRadiusJitter = 0.25;

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("scene generator: " + message);
}

void validate(const SceneGeneratorParams& p) {
  require(p.objects >= 0, "objects must be >= 0");
  require(p.min_sides >= 3 && p.min_sides <= p.max_sides,
          "sides must satisfy 3 <= min_sides <= max_sides");
  require(p.max_sides <= 64, "max_sides must be <= 64");
  require(std::isfinite(p.max_radius) && p.max_radius > 0, "max_radius must be positive");
  require(std::isfinite(p.min_grasp_width) && std::isfinite(p.max_grasp_width) &&
              p.min_grasp_width > 0 && p.min_grasp_width <= p.max_grasp_width,
          "grasp widths must satisfy 0 < min_grasp_width <= max_grasp_width");
  // A polygon's width never exceeds twice its circumradius.
  require(p.min_grasp_width < 2 * p.max_radius, "min_grasp_width must be < 2 * max_radius");
  require(std::isfinite(p.min_height) && std::isfinite(p.max_height) && p.min_height > 0 &&
              p.min_height <= p.max_height,
          "heights must satisfy 0 < min_height <= max_height");
  require(std::isfinite(p.coverage) && p.coverage > 0 && p.coverage < 1,
          "coverage must be in (0, 1)");
  if (p.workspace) {
    const Workspace& w = *p.workspace;
    require(std::isfinite(w.min.x) && std::isfinite(w.min.y) && std::isfinite(w.max.x) &&
                std::isfinite(w.max.y) && w.min.x < w.max.x && w.min.y < w.max.y,
            "workspace must be finite with min < max");
  }
}

// A box whose area is the circles' area over the coverage, 7:5 like the paper's table. An
// empty scene gets the box of one object so that the workspace is never degenerate.
Workspace default_workspace(const SceneGeneratorParams& p) {
  const double circles = std::max(p.objects, 1) * std::numbers::pi * p.max_radius * p.max_radius;
  const double area = circles / p.coverage;
  const double width = std::sqrt(area * 7.0 / 5.0);
  return {{0.0, 0.0}, {to_micrometre_grid(width), to_micrometre_grid(area / width)}};
}

// The vertices of an n-gon on the unit circle with jittered radii, counter-clockwise. The
// random first angle is the object's random rotation.
std::vector<Vec2> draw_star(Random& random, int sides) {
  const double turn = 2 * std::numbers::pi;
  const double min_gap = kMinAngularGapFraction * turn / sides;
  std::vector<double> shares(sides);
  double share_sum = 0.0;
  for (double& share : shares) {
    share = random.uniform(1e-9, 1.0);
    share_sum += share;
  }
  std::vector<Vec2> points;
  points.reserve(sides);
  double angle = random.uniform(0.0, turn);
  for (const double share : shares) {
    const double radius = 1.0 - kRadiusJitter * random.unit();
    points.push_back(unit_vector(angle) * radius);
    angle += min_gap + (turn - sides * min_gap) * share / share_sum;
  }
  return points;
}

// Whether every vertex is a corner a camera can see: the outline turns there by at least
// kMinCornerTurn, and every edge is at least kMinEdge long. The angular gap alone does not
// ensure it: radius jitter can flatten a vertex to a few degrees.
bool distinct_corners(const ConvexPolygon& polygon) {
  const auto& v = polygon.vertices();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[(i + v.size() - 1) % v.size()], b = v[i], c = v[(i + 1) % v.size()];
    if (norm(c - b) < kMinEdge) return false;
    if (std::abs(std::atan2(cross(b - a, c - b), dot(b - a, c - b))) < kMinCornerTurn) return false;
  }
  return true;
}

double circumradius(const ConvexPolygon& polygon) {
  double radius = 0.0;
  for (const Vec2 v : polygon.vertices()) radius = std::max(radius, norm(v - polygon.centroid()));
  return radius;
}

// A convex polygon with `sides` vertices and minimum width about `width`, on the micrometre
// grid, centred near the origin; nullopt when this draw misses the protocol's bounds.
std::optional<ConvexPolygon> draw_shape(Random& random, int sides, double width,
                                        const SceneGeneratorParams& p) {
  const std::vector<Vec2> star = draw_star(random, sides);
  try {
    const ConvexPolygon unit_shape = ConvexPolygon::from_points(star);
    if (static_cast<int>(unit_shape.size()) != sides) return std::nullopt;
    const double scale = width / minimum_width(unit_shape).width;
    std::vector<Vec2> scaled;
    scaled.reserve(star.size());
    for (const Vec2 v : unit_shape.vertices()) {
      scaled.push_back(to_micrometre_grid((v - unit_shape.centroid()) * scale));
    }
    ConvexPolygon shape = ConvexPolygon::from_points(scaled);
    if (static_cast<int>(shape.size()) != sides) return std::nullopt;
    if (circumradius(shape) > p.max_radius || !distinct_corners(shape)) return std::nullopt;
    // The grid moves the width by up to a micrometre: keep the range exact.
    const double snapped_width = minimum_width(shape).width;
    if (snapped_width < p.min_grasp_width || snapped_width > p.max_grasp_width) return std::nullopt;
    return shape;
  } catch (const InvalidPolygon&) {
    return std::nullopt;  // jitter made a reflex vertex: draw again
  }
}

ConvexPolygon make_shape(Random& random, const SceneGeneratorParams& p) {
  for (int attempt = 0; attempt < kShapeAttempts; ++attempt) {
    const int sides = random.integer(p.min_sides, p.max_sides);
    const double width = random.uniform(p.min_grasp_width, p.max_grasp_width);
    if (auto shape = draw_shape(random, sides, width, p)) return *std::move(shape);
  }
  throw std::invalid_argument("scene generator: no polygon of " + std::to_string(p.min_sides) +
                              ".." + std::to_string(p.max_sides) +
                              " sides with the requested minimum width fits max_radius");
}

// Centres of `count` non-overlapping circles of radius `radius` inside `workspace`, uniform by
// rejection sampling. Throws std::runtime_error when they do not fit.
std::vector<Vec2> place_circles(Random& random, int count, double radius,
                                const Workspace& workspace) {
  const double inset = radius + kPlacementMargin;
  const Vec2 lo{workspace.min.x + inset, workspace.min.y + inset};
  const Vec2 hi{workspace.max.x - inset, workspace.max.y - inset};
  std::vector<Vec2> centers;
  centers.reserve(count);
  const auto give_up = [&] {
    throw std::runtime_error("scene generator: placed " + std::to_string(centers.size()) +
                             " of " + std::to_string(count) +
                             " objects; the rest do not fit the workspace");
  };
  if (count > 0 && (lo.x > hi.x || lo.y > hi.y)) give_up();
  const double separation = 2 * radius + kPlacementMargin;
  // Cells one separation wide: a candidate's conflicts lie in the 3 x 3 cells around it.
  Aabb domain;
  domain.expand(lo);
  domain.expand(hi);
  SpatialGrid grid(domain, separation, 4 * static_cast<std::size_t>(count) + 16);
  std::vector<int> near;
  const auto fits = [&](Vec2 candidate) {
    Aabb reach;
    reach.expand(candidate);
    grid.query(reach.inflated(separation), near);
    return std::none_of(near.begin(), near.end(), [&](int other) {
      return norm(centers[static_cast<std::size_t>(other)] - candidate) < separation;
    });
  };
  while (static_cast<int>(centers.size()) < count) {
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementAttemptsPerObject && !placed; ++attempt) {
      const Vec2 candidate{random.uniform(lo.x, hi.x), random.uniform(lo.y, hi.y)};
      if (fits(candidate)) {
        Aabb at;
        at.expand(candidate);
        grid.insert(static_cast<int>(centers.size()), at);
        centers.push_back(candidate);
        placed = true;
      }
    }
    if (!placed) give_up();
  }
  return centers;
}

}  // namespace

Scene generate_scene(const SceneGeneratorParams& params) {
  validate(params);
  const Workspace workspace = params.workspace.value_or(default_workspace(params));
  Random random(params.seed);

  std::vector<ConvexPolygon> shapes;
  std::vector<double> heights;
  shapes.reserve(params.objects);
  heights.reserve(params.objects);
  for (int i = 0; i < params.objects; ++i) {
    shapes.push_back(make_shape(random, params));
    heights.push_back(to_micrometre_grid(random.uniform(params.min_height, params.max_height)));
  }
  const std::vector<Vec2> centers = place_circles(random, params.objects, params.max_radius,
                                                  workspace);

  std::vector<ObjectSpec> specs;
  specs.reserve(params.objects);
  for (int i = 0; i < params.objects; ++i) {
    // Snapping the offset keeps every vertex on the grid: grid + grid stays on the grid.
    const Vec2 offset = to_micrometre_grid(centers[i] - shapes[i].centroid());
    ObjectSpec spec{"o", {}, heights[i]};
    spec.id += std::to_string(i);  // not "o" + ...: GCC 12 warns falsely (-Wrestrict) on that
    spec.polygon.reserve(shapes[i].size());
    for (const Vec2 v : shapes[i].vertices()) spec.polygon.push_back(to_micrometre_grid(v + offset));
    specs.push_back(std::move(spec));
  }
  const Vec2 bin = to_micrometre_grid(Vec2{workspace.max.x + 0.15, (workspace.min.y + workspace.max.y) / 2});
  return build_scene(specs, workspace, bin);
}

}  // namespace pushmog::planner
