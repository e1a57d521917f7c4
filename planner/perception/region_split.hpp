// Objects that touch (as they do after pushes) merge into one foreground region. A region is
// split where its colours differ, where its tops stand at different heights (with depth), and
// where its outline is not convex: every object is convex, so a concave outline holds more
// than one.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace pushmog::perception {

// `region` is a CV_8U mask of one connected region, `image` the CV_8UC3 pixels and `heights`
// (CV_32F metres above the table, or empty without depth) of the same size. Returns one mask
// per object, each at least `min_pixels` large.
std::vector<cv::Mat> split_region(const cv::Mat& region, const cv::Mat& image, const cv::Mat& heights,
                                  int min_pixels);

}  // namespace pushmog::perception
