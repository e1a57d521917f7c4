// Objects that touch (as they do after pushes) merge into one foreground region. A region is
// split where its colours differ and where its outline is not convex: every object is convex,
// so a concave outline holds more than one.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace pushmog::perception {

// `region` is a CV_8U mask of one connected region, `image` the CV_8UC3 pixels of the same
// size. Returns one mask per object, each at least `min_pixels` large.
std::vector<cv::Mat> split_region(const cv::Mat& region, const cv::Mat& image, int min_pixels);

}  // namespace pushmog::perception
