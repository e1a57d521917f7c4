#include "pushmog/planner/spatial_grid.hpp"

#include <algorithm>
#include <cmath>

namespace pushmog::planner {

SpatialGrid::SpatialGrid(const Aabb& domain, double cell_size, std::size_t max_cells) : origin_(domain.min) {
  const double w = std::max(domain.max.x - domain.min.x, 1e-9);
  const double h = std::max(domain.max.y - domain.min.y, 1e-9);
  cell_ = std::max(cell_size, 1e-6);
  const double cap = static_cast<double>(std::max<std::size_t>(max_cells, 1));
  if ((w / cell_) * (h / cell_) > cap) cell_ = std::sqrt(w * h / cap);
  nx_ = std::max(1, static_cast<int>(std::ceil(w / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(h / cell_)));
  cells_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
}

SpatialGrid::CellRange SpatialGrid::cells_of(const Aabb& box) const {
  auto clamp_index = [](double v, int n) {
    if (!(v > 0.0)) return 0;  // also catches NaN
    return v >= n - 1 ? n - 1 : static_cast<int>(v);
  };
  return {clamp_index((box.min.x - origin_.x) / cell_, nx_), clamp_index((box.min.y - origin_.y) / cell_, ny_),
          clamp_index((box.max.x - origin_.x) / cell_, nx_), clamp_index((box.max.y - origin_.y) / cell_, ny_)};
}

void SpatialGrid::insert(int id, const Aabb& box) {
  const CellRange r = cells_of(box);
  for (int y = r.y0; y <= r.y1; ++y)
    for (int x = r.x0; x <= r.x1; ++x) cells_[static_cast<std::size_t>(y) * nx_ + x].push_back(id);
}

void SpatialGrid::erase(int id, const Aabb& box) {
  const CellRange r = cells_of(box);
  for (int y = r.y0; y <= r.y1; ++y) {
    for (int x = r.x0; x <= r.x1; ++x) {
      auto& cell = cells_[static_cast<std::size_t>(y) * nx_ + x];
      cell.erase(std::remove(cell.begin(), cell.end(), id), cell.end());
    }
  }
}

void SpatialGrid::query(const Aabb& box, std::vector<int>& out) const {
  out.clear();
  const CellRange r = cells_of(box);
  for (int y = r.y0; y <= r.y1; ++y)
    for (int x = r.x0; x <= r.x1; ++x) {
      const auto& cell = cells_[static_cast<std::size_t>(y) * nx_ + x];
      out.insert(out.end(), cell.begin(), cell.end());
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace pushmog::planner
