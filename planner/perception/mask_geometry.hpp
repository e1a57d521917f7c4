// Small pieces the perception stages share: a mask's outline and the median of a sample.
#pragma once

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>

namespace pushmog::perception {

// The outer contour (every boundary pixel) of the mask's largest connected region; empty for
// an empty mask.
std::vector<cv::Point> largest_contour(const cv::Mat& mask);

// The median (the upper one of an even count); 0 for no values.
template <typename T>
T median(std::vector<T> values) {
  if (values.empty()) return T{};
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace pushmog::perception
