// The empty table's appearance and what differs from it. The table's colour varies smoothly
// (lighting gradient, vignetting), so it is modelled as a quadratic colour field fitted to the
// table's own pixels; objects and shadows are rejected from the fit as outliers.
#pragma once

#include <opencv2/core.hpp>

namespace pushmog::perception {

struct TableModel {
  cv::Mat colour;            // CV_32FC3: the table's colour at every pixel of the region
  double noise_sigma = 0.0;  // grey levels: the spread of table pixels about the field
};

// `image` is CV_8UC3, `region` CV_8U (non-zero: the table region to model).
TableModel fit_table_model(const cv::Mat& image, const cv::Mat& region);

// CV_8U mask of the region's pixels that are neither table nor table in shadow: coloured
// unlike the table, brighter than it, or darker than its shadows.
cv::Mat foreground_mask(const cv::Mat& image, const TableModel& table, const cv::Mat& region);

}  // namespace pushmog::perception
