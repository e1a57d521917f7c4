// fuse_positions: the table seen again corrected by what the plan expected, on hand-built tables
// and over seeded random ones (the fused estimate against the truth it was drawn from).
#include "pushmog/planner/position_fusion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scene_builders.hpp"

using namespace pushmog::planner;
using pushmog::testing::scene_of;
using pushmog::testing::square;

namespace {

constexpr double kCamera = 0.003;  // m, the bench's noisy camera

using Priors = std::vector<std::optional<PositionPrior>>;

void expect_same_shape_moved_by(const ConvexPolygon& before, const ConvexPolygon& after, Vec2 by) {
  ASSERT_EQ(before.vertices().size(), after.vertices().size());
  for (std::size_t k = 0; k < before.vertices().size(); ++k) {
    EXPECT_NEAR(after.vertices()[k].x, before.vertices()[k].x + by.x, 1e-12);
    EXPECT_NEAR(after.vertices()[k].y, before.vertices()[k].y + by.y, 1e-12);
  }
}

}  // namespace

TEST(PositionFusion, MovesTowardThePriorByTheProductOfTheTwoGaussians) {
  const Scene seen = scene_of({square("a", {0.1, 0.1}, 0.03), square("b", {0.3, 0.1}, 0.03)});
  // a was pushed (known to 1 mm), b is where an earlier image saw it (known as well as now).
  const Priors priors{PositionPrior::isotropic({0.104, 0.097}, 0.001), PositionPrior::isotropic({0.3, 0.106}, kCamera)};
  const FusedTable out = fuse_positions(seen, priors, {kCamera, 3.0});
  EXPECT_EQ(out.fused, 2);
  EXPECT_EQ(out.gated, 0);
  expect_same_shape_moved_by(seen.objects[0].polygon, out.scene.objects[0].polygon, Vec2{0.004, -0.003} * 0.9);
  expect_same_shape_moved_by(seen.objects[1].polygon, out.scene.objects[1].polygon, Vec2{0.0, 0.006} * 0.5);
}

TEST(PositionFusion, APushedObjectIsKnownAlongItsPushAndAcrossItAsSeenBefore) {
  const Scene seen = scene_of({square("a", {0.1, 0.1}, 0.03)});
  // Pushed along +x (1 mm along, the camera's 3 mm across): the gain is 0.9 along, 0.5 across.
  const FusedTable along_x = fuse_positions(
      seen, Priors{PositionPrior::after_push({0.103, 0.103}, {0.05, 0.0}, 0.001, kCamera)}, {kCamera, 3.0});
  EXPECT_EQ(along_x.fused, 1);
  expect_same_shape_moved_by(seen.objects[0].polygon, along_x.scene.objects[0].polygon, {0.9 * 0.003, 0.5 * 0.003});
  // The same push turned by 90 degrees swaps the two; along the diagonal, an offset along the
  // diagonal gets the along gain in both coordinates.
  const FusedTable along_y = fuse_positions(
      seen, Priors{PositionPrior::after_push({0.103, 0.103}, {0.0, -0.02}, 0.001, kCamera)}, {kCamera, 3.0});
  expect_same_shape_moved_by(seen.objects[0].polygon, along_y.scene.objects[0].polygon, {0.5 * 0.003, 0.9 * 0.003});
  const FusedTable diagonal = fuse_positions(
      seen, Priors{PositionPrior::after_push({0.103, 0.103}, {1.0, 1.0}, 0.001, kCamera)}, {kCamera, 3.0});
  expect_same_shape_moved_by(seen.objects[0].polygon, diagonal.scene.objects[0].polygon, {0.9 * 0.003, 0.9 * 0.003});
  // The gate is the Mahalanobis distance: 12 mm across a push is within 3 combined errors
  // (3 sqrt(18) = 12.7 mm), 10 mm along it is not (3 sqrt(10) = 9.5 mm).
  EXPECT_EQ(fuse_positions(seen, Priors{PositionPrior::after_push({0.1, 0.112}, {1.0, 0.0}, 0.001, kCamera)},
                           {kCamera, 3.0}).fused, 1);
  EXPECT_EQ(fuse_positions(seen, Priors{PositionPrior::after_push({0.110, 0.1}, {1.0, 0.0}, 0.001, kCamera)},
                           {kCamera, 3.0}).gated, 1);
}

TEST(PositionFusion, AnObjectSeenBeyondTheGateHasMovedAndStaysAsSeen) {
  const Scene seen = scene_of({square("a", {0.1, 0.1}, 0.03)});
  // Gate: 3 x sqrt(3^2 + 1^2) mm = 9.49 mm.
  const FusedTable far = fuse_positions(seen, Priors{PositionPrior::isotropic({0.1095, 0.1}, 0.001)}, {kCamera, 3.0});
  EXPECT_EQ(far.gated, 1);
  EXPECT_EQ(far.fused, 0);
  expect_same_shape_moved_by(seen.objects[0].polygon, far.scene.objects[0].polygon, {0.0, 0.0});
  const FusedTable near = fuse_positions(seen, Priors{PositionPrior::isotropic({0.1094, 0.1}, 0.001)}, {kCamera, 3.0});
  EXPECT_EQ(near.fused, 1);
}

TEST(PositionFusion, AnExactCameraOrNoPriorLeavesTheTableAsSeen) {
  const Scene seen = scene_of({square("a", {0.1, 0.1}, 0.03), square("b", {0.3, 0.1}, 0.03)});
  const FusedTable exact = fuse_positions(seen, Priors{PositionPrior::isotropic({0.102, 0.1}, 0.001), std::nullopt}, {0.0, 3.0});
  EXPECT_EQ(exact.fused, 0);
  const FusedTable none = fuse_positions(seen, Priors{std::nullopt, std::nullopt}, {kCamera, 3.0});
  EXPECT_EQ(none.fused + none.gated, 0);
  for (const FusedTable* t : {&exact, &none}) {
    for (std::size_t k = 0; k < 2; ++k) {
      expect_same_shape_moved_by(seen.objects[k].polygon, t->scene.objects[k].polygon, {0.0, 0.0});
    }
  }
}

TEST(PositionFusion, AMoveIntoANeighbourIsResolvedAsAnObservationsOverlapIs) {
  // b lies 2 mm right of a; a's prior is 6 mm right: a moves 5.4 mm, 3.4 mm into b, and the two
  // are moved apart half each way along the shallowest axis (x).
  const Scene seen = scene_of({square("a", {0.1, 0.1}, 0.03), square("b", {0.132, 0.1}, 0.03)});
  const FusedTable out =
      fuse_positions(seen, Priors{PositionPrior::isotropic({0.106, 0.1}, 0.001), std::nullopt}, {kCamera, 3.0});
  EXPECT_EQ(out.fused, 1);
  EXPECT_EQ(out.separated, 1);
  EXPECT_FALSE(out.kept_as_seen);
  const double half = 0.5 * (0.0034 + 1e-6);
  expect_same_shape_moved_by(seen.objects[0].polygon, out.scene.objects[0].polygon, {0.0054 - half, 0.0});
  expect_same_shape_moved_by(seen.objects[1].polygon, out.scene.objects[1].polygon, {half, 0.0});
  EXPECT_FALSE(overlaps(out.scene.objects[0].polygon, out.scene.objects[1].polygon));
}

// Objects in a row 3 mm apart, each expected exactly (sigma 0) at one point, the gate wide open:
// four are piled and moved apart again into a valid table; twelve cannot be separated in the
// separation's 100 rounds, and the table stays as seen.
TEST(PositionFusion, PriorsPilingObjectsOnOnePlaceGiveAValidTableOrTheTableAsSeen) {
  for (const int n : {4, 12}) {
    std::vector<pushmog::planner::ObjectSpec> specs;
    Priors priors;
    for (int k = 0; k < n; ++k) {
      specs.push_back(square(std::string("o").append(std::to_string(k)), {0.03 + 0.033 * k, 0.2}, 0.03));
      priors.push_back(PositionPrior::isotropic({0.03 + 0.0165 * n, 0.2}, 0.0));
    }
    const Scene seen = scene_of(specs, {{0.0, 0.0}, {1.0, 0.4}});
    const FusedTable out = fuse_positions(seen, priors, {kCamera, 1000.0});
    EXPECT_EQ(out.kept_as_seen, n == 12) << n;
    EXPECT_EQ(out.fused, n == 12 ? 0 : n) << n;
    if (n == 12) {
      for (std::size_t k = 0; k < specs.size(); ++k) {
        expect_same_shape_moved_by(seen.objects[k].polygon, out.scene.objects[k].polygon, {0.0, 0.0});
      }
    } else {
      EXPECT_GT(out.separated, 0);
    }
    for (std::size_t a = 0; a < specs.size(); ++a) {
      for (std::size_t b = a + 1; b < specs.size(); ++b) {
        EXPECT_FALSE(overlaps(out.scene.objects[a].polygon, out.scene.objects[b].polygon)) << n << ": " << a << " " << b;
      }
    }
  }
}

TEST(PositionFusion, BadInputNamesWhatIsWrong) {
  const Scene seen = scene_of({square("a", {0.1, 0.1}, 0.03)});
  const auto message = [&](const Priors& priors, FusionParams params) -> std::string {
    try {
      fuse_positions(seen, priors, params);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message({}, {kCamera, 3.0}), "priors: 0 for 1 objects");
  EXPECT_EQ(message({PositionPrior{{0.1, 0.1}, -1e-6, 0.0, 1e-6}}, {kCamera, 3.0}).rfind("priors/0:", 0), 0u);
  EXPECT_EQ(message({PositionPrior{{0.1, 0.1}, 1e-6, 2e-6, 1e-6}}, {kCamera, 3.0}).rfind("priors/0:", 0), 0u);
  EXPECT_EQ(message({PositionPrior::isotropic({NAN, 0.1}, 0.001)}, {kCamera, 3.0}).rfind("priors/0:", 0), 0u);
  EXPECT_EQ(message({std::nullopt}, {-0.001, 3.0}).rfind("observation_sigma:", 0), 0u);
  EXPECT_EQ(message({std::nullopt}, {kCamera, 0.0}).rfind("gate_sigmas:", 0), 0u);
}

// Objects on a 0.1 m grid, each truly a few mm from its grid point; the prior and the image each
// err by their own Gaussian. Fused, the error is close to the optimum of the two (0.95 mm per
// coordinate for 1 mm and 3 mm), where the image alone errs by 3 mm; an object that truly moved
// beyond the gate (one in ten, by 3 cm) is left where it was seen.
TEST(PositionFusion, OverSeededTablesTheFusedPositionsAreCloserToTheTruth) {
  double seen_error = 0.0, fused_error = 0.0;
  int kept = 0, fused_objects = 0;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> camera(0.0, kCamera), prediction(0.0, 0.001);
    std::uniform_real_distribution<double> place(-0.005, 0.005), side(0.02, 0.04);
    std::bernoulli_distribution drifted(0.1);
    std::vector<pushmog::planner::ObjectSpec> specs;
    Priors priors;
    std::vector<Vec2> truth;
    std::vector<bool> moved;
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 3; ++j) {
        const Vec2 at{0.06 + 0.1 * i + place(rng), 0.06 + 0.1 * j + place(rng)};
        const Vec2 seen_at{at.x + camera(rng), at.y + camera(rng)};
        specs.push_back(square(std::string("o").append(std::to_string(specs.size())), seen_at, side(rng)));
        const bool drift = drifted(rng);
        const Vec2 expected = drift ? at + Vec2{0.03, 0.0} : Vec2{at.x + prediction(rng), at.y + prediction(rng)};
        priors.push_back(PositionPrior::isotropic(expected, 0.001));
        truth.push_back(at);
        moved.push_back(drift);
      }
    }
    const Scene seen = scene_of(specs);
    const FusedTable out = fuse_positions(seen, priors, {kCamera, 3.0});
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const Vec2 s = seen.objects[k].polygon.centroid(), f = out.scene.objects[k].polygon.centroid();
      if (moved[k]) {
        EXPECT_NEAR(norm(f - s), 0.0, 1e-12) << "seed " << seed << ", object " << k;
        continue;
      }
      seen_error += std::pow(norm(s - truth[k]), 2);
      fused_error += std::pow(norm(f - truth[k]), 2);
      ++kept;
    }
    for (std::size_t a = 0; a < truth.size(); ++a) {
      for (std::size_t b = a + 1; b < truth.size(); ++b) {
        EXPECT_FALSE(overlaps(out.scene.objects[a].polygon, out.scene.objects[b].polygon)) << "seed " << seed;
      }
    }
    fused_objects += out.fused;
  }
  ASSERT_GT(kept, 500);
  // About 1 % of those that did not move disagree beyond the gate by chance and stay as seen.
  EXPECT_GT(fused_objects, 0.97 * kept);
  // Per coordinate, RMS: about 3 mm as seen, 0.95 mm fused, a little more with those gated.
  EXPECT_LT(std::sqrt(fused_error / (2 * kept)), 0.5 * std::sqrt(seen_error / (2 * kept)));
}
