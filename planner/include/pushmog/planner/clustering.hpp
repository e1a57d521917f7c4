// Alg. 2 of the paper: hierarchical clustering of object centroids, split until every cluster
// fits the gripper, with clusters that do not interfere with one another.
#pragma once

#include <span>
#include <vector>

#include "pushmog/planner/params.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::planner {

// Each object's minimum grasp diameter d* (its minimum width), in scene order.
std::vector<double> minimum_grasp_diameters(const Scene& scene);

// Partitions the objects into clusters (object indices, ascending; clusters ordered by their
// first member) such that:
//  - every cluster's summed d* fits `max_opening` (a single object always forms a cluster,
//    even when it alone does not fit: the grasp planner then reports it infeasible);
//  - with complete linkage, no two members' centroids are further apart than the cut height;
//  - the convex hulls of the clusters' polygons pairwise do not overlap, so their centroid
//    sets are linearly separable.
// Steps: the "centroids within cut height" graph partitions the scene (no cluster can span
// two parts, so memory stays O(n + edges)); each part is clustered agglomeratively with the
// chosen linkage on that sparse graph; clusters that do not fit are split by the line through
// their mean that best balances the two halves' summed d* (scanning the half-turn),
// recursively; clusters whose hulls overlap are split the same way until none do.
std::vector<std::vector<int>> cluster_objects(const Scene& scene, std::span<const double> grasp_diameters,
                                              const ClusteringParams& params, double max_opening);

// The balancing split of one cluster: members on each side of the best line through their
// mean. Both halves are non-empty for clusters of two or more members.
std::pair<std::vector<int>, std::vector<int>> balanced_split(std::span<const int> members,
                                                              std::span<const Vec2> centroids,
                                                              std::span<const double> grasp_diameters,
                                                              int angles);

}  // namespace pushmog::planner
