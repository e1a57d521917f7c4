#include "pushmog/planner/position_fusion.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "pushmog/planner/footprint_separation.hpp"

namespace pushmog::planner {

namespace {

// Footprints moved apart end this far from touching, as the bench's observer leaves them.
constexpr double kSeparationGap = 1e-6;  // m

}  // namespace

PositionPrior PositionPrior::isotropic(Vec2 centroid, double sigma) {
  return {centroid, sigma * sigma, 0.0, sigma * sigma};
}

PositionPrior PositionPrior::after_push(Vec2 centroid, Vec2 direction, double along, double across) {
  const double n = norm(direction);
  if (!(n > 0.0)) return isotropic(centroid, across);
  const Vec2 u = direction / n;
  const double a2 = along * along, c2 = across * across;
  return {centroid, a2 * u.x * u.x + c2 * u.y * u.y, (a2 - c2) * u.x * u.y, a2 * u.y * u.y + c2 * u.x * u.x};
}

void FusionParams::validate() const {
  if (!std::isfinite(observation_sigma) || observation_sigma < 0.0) {
    throw std::invalid_argument("observation_sigma: must be a non-negative number (m)");
  }
  if (!std::isfinite(gate_sigmas) || gate_sigmas <= 0.0) {
    throw std::invalid_argument("gate_sigmas: must be a positive number");
  }
}

FusedTable fuse_positions(const Scene& observed, std::span<const std::optional<PositionPrior>> priors,
                          const FusionParams& params) {
  params.validate();
  if (priors.size() != observed.objects.size()) {
    throw std::invalid_argument("priors: " + std::to_string(priors.size()) + " for " +
                                std::to_string(observed.objects.size()) + " objects");
  }
  for (std::size_t k = 0; k < priors.size(); ++k) {
    const auto& p = priors[k];
    if (p && !(std::isfinite(p->centroid.x) && std::isfinite(p->centroid.y) && std::isfinite(p->xx) &&
               std::isfinite(p->xy) && std::isfinite(p->yy) && p->xx >= 0.0 && p->yy >= 0.0 &&
               p->xx * p->yy - p->xy * p->xy >= -1e-24)) {
      throw std::invalid_argument("priors/" + std::to_string(k) +
                                  ": centroid and covariance must be finite, the covariance positive semi-definite");
    }
  }
  FusedTable out{observed, 0, 0, 0, false};
  const double so2 = params.observation_sigma * params.observation_sigma;
  if (so2 == 0.0) return out;
  for (std::size_t k = 0; k < priors.size(); ++k) {
    if (!priors[k]) continue;
    const PositionPrior& p = *priors[k];
    const ConvexPolygon& seen = out.scene.objects[k].polygon;
    const Vec2 d = p.centroid - seen.centroid();
    // S = camera + prior covariance; the move is the gain camera * S^-1 applied to d.
    const double sxx = so2 + p.xx, sxy = p.xy, syy = so2 + p.yy;
    const double det = sxx * syy - sxy * sxy;
    const Vec2 s_inv_d{(syy * d.x - sxy * d.y) / det, (sxx * d.y - sxy * d.x) / det};
    if (dot(d, s_inv_d) > params.gate_sigmas * params.gate_sigmas) {
      ++out.gated;
      continue;
    }
    out.scene.objects[k].polygon = seen.translated(s_inv_d * so2);
    ++out.fused;
  }
  if (out.fused == 0) return out;
  std::vector<std::vector<Vec2>> footprints;
  for (const Object& o : out.scene.objects) footprints.push_back(o.polygon.vertices());
  try {
    out.separated = separate_footprints(footprints, kSeparationGap).resolved;
  } catch (const SeparationFailed&) {
    return FusedTable{observed, 0, out.gated, 0, true};
  }
  for (std::size_t k = 0; k < footprints.size(); ++k) {
    ConvexPolygon& polygon = out.scene.objects[k].polygon;
    polygon = polygon.translated(footprints[k].front() - polygon.vertices().front());
  }
  return out;
}

}  // namespace pushmog::planner
