// A figure as an SVG document or a PNG image.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushmog/drawing/figure.hpp"

namespace pushmog::drawing {

// Raster limits: a figure is refused before any pixel is allocated.
inline constexpr double kMaxRasterSide = 8192.0;       // px
inline constexpr double kMaxRasterPixels = 32'000'000;  // px

class FigureTooLarge : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// UTF-8 text; ids and captions are escaped, and characters XML cannot carry are replaced.
std::string to_svg(const Figure& figure);

// Whether to_png would refuse the figure's size.
bool fits_raster(const Figure& figure);
// An 8-bit colour PNG, the figure's size rounded up. Text outside printable ASCII is drawn as
// '?': the raster fonts have no other glyphs. Throws FigureTooLarge past the raster limits.
std::vector<std::uint8_t> to_png(const Figure& figure);

}  // namespace pushmog::drawing
