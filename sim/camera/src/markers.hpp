// The calibration markers as flat quads on the table: each marker's white paper (the black
// square and a one-cell quiet zone around it) and its black cells, in the convention of
// perception.hpp (corner 0, the bitmap's top-left, at the marker's -x, +y corner).
#pragma once

#include <array>
#include <vector>

#include "pushmog/planner/geometry.hpp"
#include "pushmog/planner/perception.hpp"

namespace pushmog::sim {

using TableQuad = std::array<planner::Vec2, 4>;

struct MarkerQuads {
  int id = 0;
  TableQuad paper;
  std::vector<TableQuad> ink;  // one per black cell
};

// Throws std::invalid_argument for an unknown dictionary, a non-positive size, a non-finite
// centre, or an id outside the dictionary or placed twice.
std::vector<MarkerQuads> marker_quads(const perception::MarkerLayout& layout);

}  // namespace pushmog::sim
