#include "pushmog/planner/clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "pushmog/planner/exact_geometry.hpp"
#include "pushmog/planner/scene_generator.hpp"
#include "scene_builders.hpp"

using namespace pushmog::planner;
using pushmog::testing::scene_of;
using pushmog::testing::square;

namespace {

std::vector<std::vector<int>> cluster(const Scene& s, ClusteringParams p = {}, double opening = 0.085) {
  const auto d = minimum_grasp_diameters(s);
  return cluster_objects(s, d, p, opening);
}

}  // namespace

TEST(Clustering, FarGroupsStayApartAndNearObjectsJoin) {
  const Scene s = scene_of({square("a", {0.1, 0.1}, 0.02), square("b", {0.14, 0.1}, 0.02),
                            square("c", {0.45, 0.3}, 0.02), square("d", {0.45, 0.34}, 0.02)});
  const auto c = cluster(s);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(c[1], (std::vector<int>{2, 3}));
}

TEST(Clustering, CutHeightBoundsCompleteLinkageDiameter) {
  // Three in a row 6 cm apart: a and c are 12 cm apart, beyond a 10 cm cut.
  const Scene s = scene_of({square("a", {0.1, 0.2}, 0.02), square("b", {0.16, 0.2}, 0.02),
                            square("c", {0.22, 0.2}, 0.02)});
  const auto c = cluster(s);
  ASSERT_EQ(c.size(), 2u);
  for (const auto& members : c) {
    for (int i : members)
      for (int j : members)
        EXPECT_LE(norm(s.objects[i].polygon.centroid() - s.objects[j].polygon.centroid()), 0.1 + 1e-12);
  }
  ClusteringParams single;
  single.linkage = Linkage::single;
  EXPECT_EQ(cluster(s, single).size(), 1u);  // a chain: 0.06 fits the gripper three times over
}

TEST(Clustering, SplitsWhatDoesNotFitTheOpeningIntoBalancedHalves) {
  // Four 30 mm squares in a 2x2 block: 120 mm of d* cannot fit 85 mm.
  const Scene s = scene_of({square("a", {0.1, 0.1}, 0.03), square("b", {0.14, 0.1}, 0.03),
                            square("c", {0.1, 0.14}, 0.03), square("d", {0.14, 0.14}, 0.03)});
  const auto c = cluster(s);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].size(), 2u);
  EXPECT_EQ(c[1].size(), 2u);
}

TEST(Clustering, BalancedSplitHalvesAreSeparableAndBalanced) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(0.0, 0.1), width(0.01, 0.05);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 9;
    std::vector<Vec2> c(n);
    std::vector<double> d(n);
    std::vector<int> members(n);
    for (int i = 0; i < n; ++i) {
      c[i] = {coord(rng), coord(rng)};
      d[i] = width(rng);
      members[i] = i;
    }
    const auto [left, right] = balanced_split(members, c, d, 180);
    ASSERT_FALSE(left.empty());
    ASSERT_FALSE(right.empty());
    ASSERT_EQ(left.size() + right.size(), static_cast<std::size_t>(n));
    std::vector<Vec2> lp, rp;
    for (int i : left) lp.push_back(c[i]);
    for (int i : right) rp.push_back(c[i]);
    EXPECT_TRUE(exact::hulls_disjoint(lp, rp)) << "trial " << trial;
    // No line through the mean at the scanned angles balances better than the chosen one.
    double sl = 0, sr = 0;
    for (int i : left) sl += d[i];
    for (int i : right) sr += d[i];
    Vec2 mean;
    for (Vec2 p : c) mean += p;
    mean = mean / n;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 180; ++k) {
      const Vec2 dir = unit_vector(M_PI * k / 180);
      double a = 0, b = 0;
      int na = 0;
      for (int i = 0; i < n; ++i) {
        if (cross(dir, c[i] - mean) > 0) {
          a += d[i];
          ++na;
        } else {
          b += d[i];
        }
      }
      if (na > 0 && na < n) best = std::min(best, std::abs(a - b));
    }
    EXPECT_NEAR(std::abs(sl - sr), best, 1e-12) << "trial " << trial;
  }
}

TEST(Clustering, PropertiesHoldOnRandomScenesForBothLinkages) {
  for (Linkage linkage : {Linkage::complete, Linkage::single}) {
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
      SceneGeneratorParams g;
      g.objects = 5 + static_cast<int>(seed * 7 % 56);
      g.seed = seed;
      const Scene s = generate_scene(g);
      ClusteringParams p;
      p.linkage = linkage;
      p.cut_height = 0.05 + 0.01 * static_cast<double>(seed % 12);
      const auto d = minimum_grasp_diameters(s);
      const auto clusters = cluster_objects(s, d, p, 0.085);
      std::vector<int> seen(s.objects.size(), 0);
      for (const auto& members : clusters) {
        double summed = 0;
        for (int i : members) {
          ++seen[i];
          summed += d[i];
        }
        if (members.size() > 1) {
          EXPECT_LE(summed, 0.085 + 1e-12);
        }
        if (linkage == Linkage::complete) {
          for (int i : members)
            for (int j : members)
              EXPECT_LE(norm(s.objects[i].polygon.centroid() - s.objects[j].polygon.centroid()), p.cut_height + 1e-12);
        }
      }
      for (int k : seen) EXPECT_EQ(k, 1);
      for (std::size_t a = 0; a < clusters.size(); ++a) {
        for (std::size_t b = a + 1; b < clusters.size(); ++b) {
          std::vector<Vec2> ca, cb, pa, pb;
          for (int i : clusters[a]) {
            ca.push_back(s.objects[i].polygon.centroid());
            pa.insert(pa.end(), s.objects[i].polygon.vertices().begin(), s.objects[i].polygon.vertices().end());
          }
          for (int i : clusters[b]) {
            cb.push_back(s.objects[i].polygon.centroid());
            pb.insert(pb.end(), s.objects[i].polygon.vertices().begin(), s.objects[i].polygon.vertices().end());
          }
          EXPECT_TRUE(exact::hulls_disjoint(ca, cb)) << "seed " << seed;
          EXPECT_LE(exact::hull_intersection_area(pa, pb), 1e-12) << "seed " << seed;
        }
      }
    }
  }
}

TEST(Clustering, SingleObjectTooWideForTheGripperStaysAlone) {
  const Scene s = scene_of({square("big", {0.2, 0.2}, 0.1), square("small", {0.28, 0.2}, 0.02)});
  const auto c = cluster(s);
  EXPECT_EQ(c.size(), 2u);
}

TEST(Clustering, TwentyThousandObjectsCluster) {
  SceneGeneratorParams g;
  g.objects = 20000;
  g.seed = 3;
  const Scene s = generate_scene(g);
  const auto d = minimum_grasp_diameters(s);
  const auto clusters = cluster_objects(s, d, {}, 0.085);
  std::size_t total = 0;
  for (const auto& c : clusters) total += c.size();
  EXPECT_EQ(total, s.objects.size());
  EXPECT_LT(clusters.size(), s.objects.size());  // some objects do share clusters
}
