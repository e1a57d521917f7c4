#include "table_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "mask_geometry.hpp"

namespace pushmog::perception {
namespace {

// The fit runs on a reduced image: the field is smooth, and the fit then costs little.
constexpr int kFitReduction = 4;
constexpr int kFitRounds = 4;
// Before the first fit the model is the median colour; table pixels are within this of it
// even under a strong gradient, and most objects are not.
constexpr float kFirstInlierDistance = 45.0F;
// Pixels further than this many noise sigmas (and at least kMinInlierDistance) from the
// field are not table.
constexpr float kInlierSigmas = 4.0F;
constexpr float kMinInlierDistance = 6.0F;

constexpr int kTerms = 6;  // 1, x, y, x^2, xy, y^2
using Basis = std::array<double, kTerms>;

Basis basis(double x, double y) { return {1.0, x, y, x * x, x * y, y * y}; }

struct Sample {
  double x, y;
  cv::Vec3f colour;
};

struct Field {
  std::array<Basis, 3> coefficients{};  // per channel
  cv::Vec3f at(double x, double y) const {
    const Basis b = basis(x, y);
    cv::Vec3f out;
    for (int c = 0; c < 3; ++c) {
      double v = 0.0;
      for (int k = 0; k < kTerms; ++k)
        v += coefficients[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] * b[static_cast<std::size_t>(k)];
      out[c] = static_cast<float>(v);
    }
    return out;
  }
};

// Least squares over the inliers; false when they do not determine the field.
bool fit(const std::vector<Sample>& samples, const std::vector<bool>& inlier, Field& field) {
  cv::Matx<double, kTerms, kTerms> normal = cv::Matx<double, kTerms, kTerms>::zeros();
  std::array<cv::Matx<double, kTerms, 1>, 3> rhs{};
  std::size_t used = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!inlier[i]) continue;
    const Basis b = basis(samples[i].x, samples[i].y);
    for (int r = 0; r < kTerms; ++r) {
      for (int c = 0; c < kTerms; ++c) normal(r, c) += b[static_cast<std::size_t>(r)] * b[static_cast<std::size_t>(c)];
      for (int ch = 0; ch < 3; ++ch)
        rhs[static_cast<std::size_t>(ch)](r) += b[static_cast<std::size_t>(r)] * samples[i].colour[ch];
    }
    ++used;
  }
  if (used < 4 * kTerms) return false;
  for (int ch = 0; ch < 3; ++ch) {
    cv::Matx<double, kTerms, 1> solution;
    if (!cv::solve(normal, rhs[static_cast<std::size_t>(ch)], solution, cv::DECOMP_SVD)) return false;
    for (int k = 0; k < kTerms; ++k)
      field.coefficients[static_cast<std::size_t>(ch)][static_cast<std::size_t>(k)] = solution(k);
  }
  return true;
}

}  // namespace

TableModel fit_table_model(const cv::Mat& image, const cv::Mat& region) {
  const double half_w = image.cols / 2.0, half_h = image.rows / 2.0;
  cv::Mat small, small_region;
  cv::resize(image, small, {}, 1.0 / kFitReduction, 1.0 / kFitReduction, cv::INTER_AREA);
  cv::resize(region, small_region, small.size(), 0, 0, cv::INTER_NEAREST);
  std::vector<Sample> samples;
  for (int r = 0; r < small.rows; ++r) {
    for (int c = 0; c < small.cols; ++c) {
      if (small_region.at<std::uint8_t>(r, c) == 0) continue;
      const cv::Vec3b v = small.at<cv::Vec3b>(r, c);
      const double x = ((c + 0.5) * kFitReduction - half_w) / half_w, y = ((r + 0.5) * kFitReduction - half_h) / half_h;
      samples.push_back({x, y, cv::Vec3f(v[0], v[1], v[2])});
    }
  }
  Field field;
  if (samples.empty()) return {cv::Mat(image.size(), CV_32FC3, cv::Scalar::all(0)), 0.0};
  for (int ch = 0; ch < 3; ++ch) {
    std::vector<float> channel(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) channel[i] = samples[i].colour[ch];
    field.coefficients[static_cast<std::size_t>(ch)][0] = median(std::move(channel));
  }
  float threshold = kFirstInlierDistance;
  float sigma = 0.0F;
  std::vector<bool> inlier(samples.size());
  for (int round = 0; round < kFitRounds; ++round) {
    std::vector<float> distances;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const float d = static_cast<float>(cv::norm(samples[i].colour - field.at(samples[i].x, samples[i].y)));
      inlier[i] = d < threshold;
      if (inlier[i]) distances.push_back(d);
    }
    if (!fit(samples, inlier, field)) break;
    // A colour vector's length over three channels of noise sigma is about 1.6 sigma at its
    // median.
    sigma = median(std::move(distances)) / 1.6F;
    threshold = std::max(kMinInlierDistance, kInlierSigmas * 1.6F * sigma);
  }
  TableModel model;
  model.noise_sigma = sigma * static_cast<float>(kFitReduction);  // the reduced image averaged the noise
  // Evaluated on the reduced grid and interpolated up: over a few pixels the quadratic field is
  // linear to well under a grey level, and this is most of the fit's cost saved.
  cv::Mat reduced(small.size(), CV_32FC3);
  for (int r = 0; r < small.rows; ++r) {
    auto* row = reduced.ptr<cv::Vec3f>(r);
    const double y = ((r + 0.5) * kFitReduction - half_h) / half_h;
    for (int c = 0; c < small.cols; ++c) row[c] = field.at(((c + 0.5) * kFitReduction - half_w) / half_w, y);
  }
  cv::resize(reduced, model.colour, image.size(), 0, 0, cv::INTER_LINEAR);
  return model;
}

cv::Mat foreground_mask(const cv::Mat& image, const TableModel& table, const cv::Mat& region) {
  // A shadow keeps the table's chromaticity and dims it by at most this much.
  constexpr float kDarkestShadow = 0.3F;
  const float sigma = static_cast<float>(table.noise_sigma);
  const float distance = std::max(18.0F, 6.0F * sigma);
  const float chroma = std::max(10.0F, 4.0F * sigma);
  cv::Mat mask(image.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < image.rows; ++r) {
    const auto* pixels = image.ptr<cv::Vec3b>(r);
    const auto* field = table.colour.ptr<cv::Vec3f>(r);
    const auto* inside = region.ptr<std::uint8_t>(r);
    auto* out = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < image.cols; ++c) {
      if (inside[c] == 0) continue;
      const cv::Vec3f colour(pixels[c][0], pixels[c][1], pixels[c][2]);
      const cv::Vec3f& table_colour = field[c];
      const cv::Vec3f difference = colour - table_colour;
      if (difference.dot(difference) < distance * distance) continue;
      const float ratio = colour.dot(table_colour) / std::max(1.0F, table_colour.dot(table_colour));
      const cv::Vec3f off_axis = colour - ratio * table_colour;
      const bool shadow = ratio > kDarkestShadow && ratio < 1.0F && off_axis.dot(off_axis) < chroma * chroma;
      if (!shadow) out[c] = 255;
    }
  }
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
  return mask;
}

}  // namespace pushmog::perception
