#include "pushmog/planner/clustering.hpp"

#include <algorithm>
#include <numbers>
#include <numeric>
#include <optional>
#include <queue>

#include "pushmog/planner/spatial_grid.hpp"

namespace pushmog::planner {

std::vector<double> minimum_grasp_diameters(const Scene& scene) {
  std::vector<double> d;
  d.reserve(scene.objects.size());
  for (const Object& o : scene.objects) d.push_back(minimum_width(o.polygon).width);
  return d;
}

namespace {

struct Edge {
  int a, b;
  double d;
};

// Pairs of centroids within `h`, each once (a < b), found through a grid of cell h.
std::vector<Edge> near_pairs(std::span<const Vec2> c, double h) {
  Aabb domain;
  for (Vec2 p : c) domain.expand(p);
  SpatialGrid grid(domain, h, 4 * c.size() + 16);
  for (std::size_t i = 0; i < c.size(); ++i) grid.insert(static_cast<int>(i), Aabb{c[i], c[i]});
  std::vector<Edge> edges;
  std::vector<int> near;
  for (std::size_t i = 0; i < c.size(); ++i) {
    grid.query(Aabb{c[i], c[i]}.inflated(h), near);
    for (int j : near) {
      if (j <= static_cast<int>(i)) continue;
      const double d = norm(c[static_cast<std::size_t>(j)] - c[i]);
      if (d <= h) edges.push_back({static_cast<int>(i), j, d});
    }
  }
  return edges;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Agglomerative clustering of one part on its sparse graph. A pair absent from the graph is
// further apart than the cut height, so for complete linkage (max) a merged cluster keeps
// only the neighbours both halves had; for single linkage (min) it keeps either's.
std::vector<std::vector<int>> agglomerate(std::span<const int> part, const std::vector<Edge>& edges,
                                          Linkage linkage, double h) {
  const std::size_t n = part.size();
  using Neighbours = std::vector<std::pair<int, double>>;  // sorted by cluster id
  std::vector<Neighbours> nb(n);
  std::vector<std::vector<int>> members(n);
  std::vector<bool> alive(n, true);
  for (std::size_t i = 0; i < n; ++i) members[i] = {part[i]};
  for (const Edge& e : edges) {
    nb[e.a].push_back({e.b, e.d});
    nb[e.b].push_back({e.a, e.d});
  }
  for (auto& list : nb) std::sort(list.begin(), list.end());

  struct Candidate {
    double d;
    int a, b;
    bool operator>(const Candidate& o) const {
      return d != o.d ? d > o.d : (a != o.a ? a > o.a : b > o.b);
    }
  };
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap;
  for (const Edge& e : edges) heap.push({e.d, std::min(e.a, e.b), std::max(e.a, e.b)});

  auto distance = [&](int a, int b) -> double {
    const auto& list = nb[a];
    auto it = std::lower_bound(list.begin(), list.end(), std::pair<int, double>{b, -1.0});
    return it != list.end() && it->first == b ? it->second : -1.0;
  };

  while (!heap.empty()) {
    const Candidate top = heap.top();
    heap.pop();
    if (top.d > h) break;
    if (!alive[top.a] || !alive[top.b] || distance(top.a, top.b) != top.d) continue;
    const int a = top.a, b = top.b;  // merge b into a
    Neighbours merged;
    const auto& na = nb[a];
    const auto& nbb = nb[b];
    std::size_t i = 0, j = 0;
    while (i < na.size() || j < nbb.size()) {
      if (j == nbb.size() || (i < na.size() && na[i].first < nbb[j].first)) {
        if (linkage == Linkage::single && na[i].first != b) merged.push_back(na[i]);
        ++i;
      } else if (i == na.size() || nbb[j].first < na[i].first) {
        if (linkage == Linkage::single && nbb[j].first != a) merged.push_back(nbb[j]);
        ++j;
      } else {
        const double d = linkage == Linkage::single ? std::min(na[i].second, nbb[j].second)
                                                    : std::max(na[i].second, nbb[j].second);
        merged.push_back({na[i].first, d});
        ++i;
        ++j;
      }
    }
    alive[b] = false;
    members[a].insert(members[a].end(), members[b].begin(), members[b].end());
    members[b].clear();
    for (const auto& [c, d] : nb[a]) {
      if (c != b) std::erase_if(nb[c], [&](const auto& e) { return e.first == a; });
    }
    for (const auto& [c, d] : nb[b]) {
      if (c != a) std::erase_if(nb[c], [&](const auto& e) { return e.first == b; });
    }
    nb[b].clear();
    nb[a] = std::move(merged);
    for (const auto& [c, d] : nb[a]) {
      auto& list = nb[c];
      list.insert(std::lower_bound(list.begin(), list.end(), std::pair<int, double>{a, -1.0}), {a, d});
      heap.push({d, std::min(a, c), std::max(a, c)});
    }
  }
  std::vector<std::vector<int>> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (alive[i]) out.push_back(std::move(members[i]));
  }
  return out;
}

double summed(std::span<const int> members, std::span<const double> d) {
  double s = 0.0;
  for (int m : members) s += d[static_cast<std::size_t>(m)];
  return s;
}

// Splits until every cluster fits the opening; singletons stay as they are.
void split_to_fit(std::vector<int> cluster, std::span<const Vec2> c, std::span<const double> d, double max_opening,
                  int angles, std::vector<std::vector<int>>& out) {
  if (cluster.size() <= 1 || summed(cluster, d) <= max_opening) {
    out.push_back(std::move(cluster));
    return;
  }
  auto [left, right] = balanced_split(cluster, c, d, angles);
  split_to_fit(std::move(left), c, d, max_opening, angles, out);
  split_to_fit(std::move(right), c, d, max_opening, angles, out);
}

ConvexPolygon region_of(std::span<const int> members, const Scene& scene) {
  if (members.size() == 1) return scene.objects[static_cast<std::size_t>(members[0])].polygon;
  std::vector<Vec2> pts;
  for (int m : members) {
    const auto& v = scene.objects[static_cast<std::size_t>(m)].polygon.vertices();
    pts.insert(pts.end(), v.begin(), v.end());
  }
  return convex_hull(pts);
}

// Splits clusters whose hulls overlap another's until none do. Every split adds a cluster and
// single objects never overlap one another, so this ends.
std::vector<std::vector<int>> separate_hulls(std::vector<std::vector<int>> clusters, const Scene& scene,
                                             std::span<const Vec2> c, std::span<const double> d, int angles) {
  std::vector<std::optional<ConvexPolygon>> hull;
  std::vector<bool> alive;
  Aabb domain;
  for (const Object& o : scene.objects) domain.expand(o.polygon.bounds());
  double extent = 0.0;
  for (const auto& cl : clusters) {
    hull.push_back(region_of(cl, scene));
    alive.push_back(true);
    const Aabb& b = hull.back()->bounds();
    extent = std::max({extent, b.max.x - b.min.x, b.max.y - b.min.y});
  }
  SpatialGrid grid(domain, std::max(extent, 1e-3), 4 * clusters.size() + 16);
  for (std::size_t i = 0; i < clusters.size(); ++i) grid.insert(static_cast<int>(i), hull[i]->bounds());

  std::vector<int> work(clusters.size());
  std::iota(work.begin(), work.end(), 0);
  std::vector<int> near;
  auto add = [&](std::vector<int> members) {
    clusters.push_back(std::move(members));
    hull.push_back(region_of(clusters.back(), scene));
    alive.push_back(true);
    const int id = static_cast<int>(clusters.size() - 1);
    grid.insert(id, hull.back()->bounds());
    work.push_back(id);
  };
  while (!work.empty()) {
    const int i = work.back();
    work.pop_back();
    if (!alive[i]) continue;
    grid.query(hull[i]->bounds(), near);
    for (int j : near) {
      if (j == i || !alive[j] || !overlaps(*hull[i], *hull[j])) continue;
      // Split the bigger of the two (ties: the later one, which keeps earlier clusters whole).
      // Two single objects never overlap: the scene was checked for that.
      const std::size_t si = clusters[i].size(), sj = clusters[j].size();
      if (si < 2 && sj < 2) continue;
      const int victim = si != sj ? (si > sj ? i : j) : std::max(i, j);
      alive[victim] = false;
      grid.erase(victim, hull[victim]->bounds());
      auto [left, right] = balanced_split(clusters[victim], c, d, angles);
      add(std::move(left));
      add(std::move(right));
      if (victim == j) work.push_back(i);
      break;
    }
  }
  std::vector<std::vector<int>> out;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (alive[i]) out.push_back(std::move(clusters[i]));
  }
  return out;
}

}  // namespace

std::pair<std::vector<int>, std::vector<int>> balanced_split(std::span<const int> members,
                                                              std::span<const Vec2> centroids,
                                                              std::span<const double> grasp_diameters,
                                                              int angles) {
  Vec2 mean;
  for (int m : members) mean += centroids[static_cast<std::size_t>(m)];
  mean = mean / static_cast<double>(members.size());
  const double total = summed(members, grasp_diameters);
  double best_balance = std::numeric_limits<double>::infinity();
  std::vector<int> best_left, best_right;
  std::vector<int> left, right;
  for (int k = 0; k < angles; ++k) {
    const Vec2 dir = unit_vector(std::numbers::pi * k / angles);
    left.clear();
    right.clear();
    double s_left = 0.0;
    for (int m : members) {
      if (cross(dir, centroids[static_cast<std::size_t>(m)] - mean) > 0.0) {
        left.push_back(m);
        s_left += grasp_diameters[static_cast<std::size_t>(m)];
      } else {
        right.push_back(m);
      }
    }
    if (left.empty() || right.empty()) continue;
    const double balance = std::abs(2.0 * s_left - total);
    if (balance < best_balance) {
      best_balance = balance;
      best_left = left;
      best_right = right;
    }
  }
  if (best_left.empty()) {
    // Every centroid coincides: no line separates them, so split the list itself.
    const auto half = static_cast<std::ptrdiff_t>(members.size() / 2);
    best_left.assign(members.begin(), members.begin() + half);
    best_right.assign(members.begin() + half, members.end());
  }
  return {std::move(best_left), std::move(best_right)};
}

std::vector<std::vector<int>> cluster_objects(const Scene& scene, std::span<const double> grasp_diameters,
                                              const ClusteringParams& params, double max_opening) {
  const std::size_t n = scene.objects.size();
  std::vector<Vec2> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = scene.objects[i].polygon.centroid();

  const std::vector<Edge> edges = near_pairs(c, params.cut_height);
  UnionFind uf(n);
  for (const Edge& e : edges) uf.unite(e.a, e.b);

  // Parts in order of their first object; local indices inside each part.
  std::vector<int> part_of(n), local(n);
  std::vector<std::vector<int>> parts;
  std::vector<int> part_index(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const int root = uf.find(static_cast<int>(i));
    if (part_index[root] < 0) {
      part_index[root] = static_cast<int>(parts.size());
      parts.emplace_back();
    }
    part_of[i] = part_index[root];
    local[i] = static_cast<int>(parts[part_of[i]].size());
    parts[part_of[i]].push_back(static_cast<int>(i));
  }
  std::vector<std::vector<Edge>> part_edges(parts.size());
  for (const Edge& e : edges) part_edges[part_of[e.a]].push_back({local[e.a], local[e.b], e.d});

  std::vector<std::vector<int>> fitted;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    for (auto& cl : agglomerate(parts[p], part_edges[p], params.linkage, params.cut_height)) {
      split_to_fit(std::move(cl), c, grasp_diameters, max_opening, params.split_angles, fitted);
    }
  }
  auto clusters = separate_hulls(std::move(fitted), scene, c, grasp_diameters, params.split_angles);
  for (auto& cl : clusters) std::sort(cl.begin(), cl.end());
  std::sort(clusters.begin(), clusters.end());
  return clusters;
}

}  // namespace pushmog::planner
