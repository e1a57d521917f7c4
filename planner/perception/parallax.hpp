// The tops of objects are nearer the camera than the table. Mapped to the table through its
// homography, an object's top face is its footprint scaled by s = c / (c - h) about the nadir
// N (the table point under the camera centre, c the centre's height, h the object's), and its
// silhouette is the hull of the two. Uncorrected, an object 4 cm tall 30 cm from the nadir
// would grow by 14 mm.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::perception {

// s measured from the image: in directions toward the nadir the silhouette's extent is the
// footprint's, the top face's is s times further from N. Nullopt when the object covers the
// nadir or no direction gives a plausible scale.
// `open_edges[i]` says whether silhouette edge i (vertex i to i + 1) has table beyond it:
// an edge against another object is where the two meet, not a footprint edge.
std::optional<double> parallax_scale(std::span<const planner::Vec2> silhouette, const std::vector<bool>& open_edges,
                                     std::span<const planner::Vec2> top, planner::Vec2 nadir);

// The footprint: the silhouette intersected with itself scaled by 1/s about the nadir (both
// contain the footprint; the silhouette's extra lies away from N, the scaled copy's toward it).
// `silhouette` is convex, counter-clockwise.
std::vector<planner::Vec2> footprint_from_silhouette(std::span<const planner::Vec2> silhouette, planner::Vec2 nadir,
                                                     double scale);

}  // namespace pushmog::perception
