// The table seen again after pushes, corrected by what the plan expected of it.
//
// A camera's error is mostly noise from one image to the next; a push's outcome is mostly where
// the pads put the object. After a fork push into contact the plan knows the pushed object's
// place better than a single image does, and an object nothing touched was seen before as well as
// now. Planning the grasp on the image alone turns camera noise into spurious "the pair no longer
// fits" (a second push, or a fresh plan); planning on the prediction alone misses an object the
// push turned or let slide. Fusing the two keeps what each knows: every object's observed
// centroid moves toward its prior by the Kalman gain of the two Gaussians' product, when the two
// agree within a gate (Mahalanobis); beyond it the object has moved (drift) and stays as seen.
// Footprint shapes and orientations stay as seen: a push's turn is its least predictable part.
//
// Pure function over value types; deterministic.
#pragma once

#include <optional>
#include <span>

#include "pushmog/planner/scene.hpp"

namespace pushmog::planner {

// Where an object is expected before it is seen again, with the covariance of that expectation
// (m^2). A fork push fixes its object's place along the push (the pads stop it there) far better
// than across it (where the object was seen before the push, with the camera's error).
struct PositionPrior {
  Vec2 centroid;
  double xx = 0.0, xy = 0.0, yy = 0.0;

  static PositionPrior isotropic(Vec2 centroid, double sigma);
  // `direction` need not be unit; a zero direction gives `across` all round.
  static PositionPrior after_push(Vec2 centroid, Vec2 direction, double along, double across);
};

struct FusionParams {
  double observation_sigma = 0.0;  // m, the camera's standard error per coordinate; 0: trust the image
  double gate_sigmas = 3.0;        // agree when within this Mahalanobis distance of each other
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct FusedTable {
  Scene scene;
  int fused = 0;      // objects moved toward their prior
  int gated = 0;      // objects whose observation disagreed beyond the gate: left as seen
  int separated = 0;  // overlaps the moves made, moved apart (separate_footprints)
  // The moved footprints could not be separated: `scene` is the table as seen, nothing fused.
  bool kept_as_seen = false;
};

// `priors[k]` is object k's of `observed` (nullopt: nothing known before). Moves that make
// footprints overlap (two objects pressed together, each estimated with its own error) are
// resolved as an observation's are, half each way along the shallowest axis, so the result is a
// valid scene whenever `observed` is. Throws std::invalid_argument when the sizes differ or a
// prior is not finite or its covariance not positive semi-definite.
FusedTable fuse_positions(const Scene& observed, std::span<const std::optional<PositionPrior>> priors,
                          const FusionParams& params);

}  // namespace pushmog::planner
