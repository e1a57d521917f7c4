#include "mask_geometry.hpp"

#include <opencv2/imgproc.hpp>

namespace pushmog::perception {

std::vector<cv::Point> largest_contour(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<cv::Point> best;
  double best_area = -1.0;
  for (auto& contour : contours) {
    const double area = cv::contourArea(contour);
    if (area > best_area) {
      best_area = area;
      best = std::move(contour);
    }
  }
  return best;
}

}  // namespace pushmog::perception
