// A uniform grid of boxes for "what is near here" queries in O(1) average per hit, so that
// nothing in the planner costs O(n^2) on large scenes.
#pragma once

#include <cstdint>
#include <vector>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::planner {

class SpatialGrid {
 public:
  // Cells of side `cell_size` over `domain`; boxes outside the domain land in its border
  // cells (still found, only slower). The cell count is capped near `max_cells`.
  SpatialGrid(const Aabb& domain, double cell_size, std::size_t max_cells);

  void insert(int id, const Aabb& box);
  void erase(int id, const Aabb& box);
  // Ids inserted into any cell that `box` touches (a superset of those whose box intersects
  // it), each once, in ascending order.
  void query(const Aabb& box, std::vector<int>& out) const;

 private:
  struct CellRange {
    int x0, y0, x1, y1;
  };
  CellRange cells_of(const Aabb& box) const;

  Vec2 origin_;
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
};

}  // namespace pushmog::planner
