// A convex polygon fitted to a region's outline with sub-pixel edges: the mask gives each
// edge roughly, then the edge is moved to where the image colour is halfway between the
// colours either side of it. Blur and anti-aliasing move a thresholded mask's boundary by a
// pixel or so depending on contrast; the halfway crossing does not move.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace pushmog::perception {

struct Outline {
  std::vector<cv::Point2d> vertices;  // image pixels, convex, in the contour's order
  double residual_px = 0.0;           // RMS distance of the edge crossings from their lines
  double contrast = 0.0;              // median colour distance across the edges, grey levels
};

// `contour` is the region's outer contour in `image` (CV_8UC3) coordinates. The colour outside
// an edge is read `outside_reach` pixels beyond the mask's boundary: far enough to be past the
// blur, near enough not to be past a thin band of another colour (a wall seen edge-on). Nullopt
// when the region is too small to have a polygon.
std::optional<Outline> fit_outline(const std::vector<cv::Point>& contour, const cv::Mat& image, int max_vertices,
                                   double outside_reach);

}  // namespace pushmog::perception
