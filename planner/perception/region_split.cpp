#include "region_split.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "mask_geometry.hpp"

namespace pushmog::perception {
namespace {

// Chromaticity (b, g over b + g + r) spread above which a region may hold two colours, and
// the distance between two colour centres that makes them two objects.
constexpr double kColourSpread = 0.02;
constexpr double kColourSeparation = 0.05;
// A one-object outline has no concavity deeper than noise; and cuts must leave convex parts.
constexpr double kMinDefectDepth = 2.5;  // pixels
constexpr double kMinPartSolidity = 0.9;
// A region this solid is one convex object, whatever its outline's pixel noise.
constexpr double kConvexEnough = 0.98;
constexpr int kMaxSplitDepth = 6;
// Tops that stand this far apart (metres) are two objects; a top rises less than kMaxTopSlope
// a pixel (depth noise is about a millimetre) and stands above kMinTopHeight; one object's top
// spreads by less than kMaxLevelSpread.
constexpr double kHeightSeparation = 0.008;
constexpr float kMaxTopSlope = 0.0015F;
constexpr float kMinTopHeight = 0.005F;
constexpr double kMaxLevelSpread = 0.0025;

double solidity(const std::vector<cv::Point>& contour) {
  std::vector<cv::Point> hull;
  cv::convexHull(contour, hull);
  const double hull_area = cv::contourArea(hull);
  return hull_area <= 0.0 ? 1.0 : cv::contourArea(contour) / hull_area;
}

// The connected parts of `mask` of at least `min_pixels`.
std::vector<cv::Mat> parts_of(const cv::Mat& mask, int min_pixels) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 4);
  std::vector<cv::Mat> parts;
  for (int label = 1; label < count; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) < min_pixels) continue;
    parts.push_back(labels == label);
  }
  return parts;
}

// Splits by a per-pixel feature into two classes when the region's interior clearly has two;
// nullopt when it does not. `feature` is CV_32FC(k); `valid` marks pixels that have one.
std::optional<std::vector<cv::Mat>> split_by_feature(const cv::Mat& region, const cv::Mat& feature,
                                                     const cv::Mat& valid, double spread, double separation,
                                                     int min_pixels) {
  cv::Mat interior;
  cv::erode(region, interior, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  interior &= valid;
  const int channels = feature.channels();
  cv::Mat samples(0, channels, CV_32F);
  for (int r = 0; r < region.rows; ++r) {
    for (int c = 0; c < region.cols; ++c) {
      if (interior.at<std::uint8_t>(r, c) == 0) continue;
      samples.push_back(cv::Mat(1, channels, CV_32F, const_cast<float*>(feature.ptr<float>(r) + c * channels)));
    }
  }
  if (samples.rows < 2 * min_pixels) return std::nullopt;
  cv::Mat mean, covariance;
  cv::calcCovarMatrix(samples, covariance, mean, cv::COVAR_NORMAL | cv::COVAR_ROWS | cv::COVAR_SCALE, CV_64F);
  cv::Mat eigenvalues;
  cv::eigen(covariance, eigenvalues);
  if (std::sqrt(std::max(0.0, eigenvalues.at<double>(0))) < spread) return std::nullopt;
  cv::Mat labels, centres;
  cv::kmeans(samples, 2, labels, {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 1e-4}, 2, cv::KMEANS_PP_CENTERS,
             centres);
  if (cv::norm(centres.row(0), centres.row(1)) < separation) return std::nullopt;
  // Every pixel of the region (edges included) to its nearer centre; the opening then drops
  // the thin rims that blending with the table gives the wrong class.
  std::vector<cv::Mat> classes(2);
  for (cv::Mat& m : classes) m = cv::Mat::zeros(region.size(), CV_8U);
  for (int r = 0; r < region.rows; ++r) {
    for (int c = 0; c < region.cols; ++c) {
      if (region.at<std::uint8_t>(r, c) == 0) continue;
      const cv::Mat value(1, channels, CV_32F, const_cast<float*>(feature.ptr<float>(r) + c * channels));
      const int nearer = cv::norm(value, centres.row(0)) <= cv::norm(value, centres.row(1)) ? 0 : 1;
      classes[static_cast<std::size_t>(nearer)].at<std::uint8_t>(r, c) = 255;
    }
  }
  std::vector<cv::Mat> parts;
  for (cv::Mat& m : classes) {
    cv::morphologyEx(m, m, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    for (cv::Mat& part : parts_of(m, min_pixels)) parts.push_back(std::move(part));
  }
  if (parts.size() < 2) return std::nullopt;
  return parts;
}

// Splits a region whose top faces stand at two heights clearly apart. Only flat pixels above
// the table count (tops; walls slope through every height), and each of the two levels must be
// flat itself: a wall seen broad-on is not a second object. The other pixels (walls, edges) go
// to the level whose pixels are nearest.
std::optional<std::vector<cv::Mat>> split_by_height(const cv::Mat& region, const cv::Mat& heights, int min_pixels) {
  cv::Mat dx, dy;
  cv::Sobel(heights, dx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(heights, dy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::Mat interior;
  cv::erode(region, interior, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  const cv::Mat flat = ((cv::abs(dx) + cv::abs(dy)) < kMaxTopSlope) & (heights > kMinTopHeight) & interior;
  std::vector<float> levels;
  for (int r = 0; r < region.rows; ++r)
    for (int c = 0; c < region.cols; ++c)
      if (flat.at<std::uint8_t>(r, c) != 0) levels.push_back(heights.at<float>(r, c));
  if (static_cast<int>(levels.size()) < 2 * min_pixels) return std::nullopt;
  const auto [lowest, highest] = std::minmax_element(levels.begin(), levels.end());
  if (*highest - *lowest < kHeightSeparation) return std::nullopt;
  // Two-means in one dimension.
  double threshold = 0.5 * (*lowest + *highest);
  std::array<double, 2> mean{}, spread{};
  std::array<std::size_t, 2> count{};
  for (int round = 0; round < 20; ++round) {
    std::array<double, 2> sum{}, squares{};
    count = {};
    for (const float h : levels) {
      const std::size_t k = h < threshold ? 0 : 1;
      sum[k] += h;
      squares[k] += static_cast<double>(h) * h;
      ++count[k];
    }
    if (count[0] == 0 || count[1] == 0) return std::nullopt;
    for (std::size_t k = 0; k < 2; ++k) {
      mean[k] = sum[k] / static_cast<double>(count[k]);
      spread[k] = std::sqrt(std::max(0.0, squares[k] / static_cast<double>(count[k]) - mean[k] * mean[k]));
    }
    threshold = 0.5 * (mean[0] + mean[1]);
  }
  if (mean[1] - mean[0] < kHeightSeparation || spread[0] > kMaxLevelSpread || spread[1] > kMaxLevelSpread ||
      static_cast<int>(std::min(count[0], count[1])) < min_pixels / 2) {
    return std::nullopt;
  }
  std::array<cv::Mat, 2> distance;
  for (std::size_t k = 0; k < 2; ++k) {
    const cv::Mat level = k == 0 ? flat & (heights < threshold) : flat & (heights >= threshold);
    cv::distanceTransform(~level, distance[k], cv::DIST_L2, 3);
  }
  std::vector<cv::Mat> parts;
  for (std::size_t k = 0; k < 2; ++k) {
    cv::Mat mine = region & (k == 0 ? distance[0] <= distance[1] : distance[1] < distance[0]);
    cv::morphologyEx(mine, mine, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
    for (cv::Mat& part : parts_of(mine, min_pixels)) parts.push_back(std::move(part));
  }
  if (parts.size() < 2) return std::nullopt;
  return parts;
}

// Cuts a concave region along the straight line that leaves the most convex parts: between
// its two deepest concavities, or along an edge continued from the deepest one.
std::optional<std::vector<cv::Mat>> split_by_shape(const cv::Mat& region, int min_pixels) {
  const std::vector<cv::Point> contour = largest_contour(region);
  if (contour.size() < 8 || solidity(contour) >= kConvexEnough) return std::nullopt;
  std::vector<int> hull;
  cv::convexHull(contour, hull, false, false);
  if (hull.size() < 3) return std::nullopt;
  std::vector<cv::Vec4i> defects;
  try {
    cv::convexityDefects(contour, hull, defects);
  } catch (const cv::Exception&) {
    return std::nullopt;  // a self-touching contour has no defects OpenCV will compute
  }
  std::sort(defects.begin(), defects.end(), [](const cv::Vec4i& a, const cv::Vec4i& b) { return a[3] > b[3]; });
  while (!defects.empty() && defects.back()[3] / 256.0 < kMinDefectDepth) defects.pop_back();
  if (defects.empty()) return std::nullopt;

  const double diameter = std::hypot(region.cols, region.rows);
  const auto at = [&](int i) {
    const int n = static_cast<int>(contour.size());
    return cv::Point2d(contour[static_cast<std::size_t>(((i % n) + n) % n)]);
  };
  const double before = solidity(contour);
  // The parts a straight cut leaves, when they are convex enough and more so than the region.
  const auto try_cut = [&](cv::Point2d from, cv::Point2d to) -> std::optional<std::pair<double, std::vector<cv::Mat>>> {
    cv::Mat cut = region.clone();
    cv::line(cut, from, to, cv::Scalar(0), 2, cv::LINE_8);
    std::vector<cv::Mat> parts = parts_of(cut, min_pixels);
    if (parts.size() < 2) return std::nullopt;
    double score = 1.0;
    for (const cv::Mat& part : parts) score = std::min(score, solidity(largest_contour(part)));
    if (score < kMinPartSolidity || score <= before + 0.02) return std::nullopt;
    return std::pair{score, std::move(parts)};
  };
  const int deepest = defects[0][2];
  const cv::Point2d corner = at(deepest);
  // Two objects that touch leave a concavity either side of where they meet: the cut joins
  // the two, and is tried first.
  if (defects.size() >= 2) {
    const cv::Point2d other = at(defects[1][2]);
    cv::Point2d along = other - corner;
    if (cv::norm(along) < 1.0) {
      // Both at one point (a corner touching an edge): across the neck, from one
      // concavity's mouth toward the other's.
      along = 0.5 * (at(defects[1][0]) + at(defects[1][1])) - 0.5 * (at(defects[0][0]) + at(defects[0][1]));
    }
    const double length = cv::norm(along);
    if (length > 1e-9) {
      along /= length;
      if (auto parts = try_cut(corner - 2.0 * along, other + 2.0 * along)) return std::move(parts->second);
    }
  }
  // One concavity (an edge of one object continuing an edge of the other): the cut continues
  // one of the two edges that meet there, whichever leaves the more convex parts.
  std::optional<std::vector<cv::Mat>> best;
  double best_score = 0.0;
  for (int side : {-1, 1}) {
    const cv::Point2d d = corner - at(deepest + side * 5);
    const double length = cv::norm(d);
    if (length <= 0.5) continue;
    if (auto parts = try_cut(corner - 1.0 * d / length, corner + diameter * d / length);
        parts && parts->first > best_score) {
      best_score = parts->first;
      best = std::move(parts->second);
    }
  }
  return best;
}

}  // namespace

std::vector<cv::Mat> split_region(const cv::Mat& region, const cv::Mat& image, const cv::Mat& heights,
                                  int min_pixels) {
  cv::Mat chroma(image.size(), CV_32FC2);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b v = image.at<cv::Vec3b>(r, c);
      const float sum = static_cast<float>(v[0]) + v[1] + v[2] + 1.0F;
      chroma.at<cv::Vec2f>(r, c) = {v[0] / sum, v[1] / sum};
    }
  }
  const cv::Mat everywhere(image.size(), CV_8U, cv::Scalar(255));

  std::vector<std::pair<cv::Mat, int>> work{{region, 0}};
  std::vector<cv::Mat> objects;
  while (!work.empty()) {
    auto [mask, depth] = std::move(work.back());
    work.pop_back();
    std::optional<std::vector<cv::Mat>> parts;
    if (depth < kMaxSplitDepth) {
      parts = split_by_feature(mask, chroma, everywhere, kColourSpread, kColourSeparation, min_pixels);
      if (!parts && !heights.empty()) parts = split_by_height(mask, heights, min_pixels);
      if (!parts) parts = split_by_shape(mask, min_pixels);
    }
    if (!parts) {
      objects.push_back(std::move(mask));
      continue;
    }
    for (cv::Mat& part : *parts) work.emplace_back(std::move(part), depth + 1);
  }
  return objects;
}

}  // namespace pushmog::perception
