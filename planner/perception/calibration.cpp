// Table calibration: the pixel-to-table homography from ArUco markers lying on the table, or
// from a homography or a camera pose given by the caller; and the camera centre, which the
// parallax correction of object tops and the depth-to-height conversion need.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pushmog/planner/perception.hpp"

namespace pushmog::perception {
namespace {

using planner::Matrix3;
using planner::Vec2;

// Fewer markers than this leave the homography to a single marker's corners, which
// extrapolate badly across the table.
constexpr std::size_t kMinMarkers = 3;
// Marker corners further than this from the fitted homography are outliers (a marker moved
// since it was measured); RMS error is over the inliers.
constexpr double kRansacThresholdPx = 3.0;

const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME>& dictionaries() {
  static const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME> names{
      {"4X4_50", cv::aruco::DICT_4X4_50},
      {"4X4_100", cv::aruco::DICT_4X4_100},
      {"4X4_250", cv::aruco::DICT_4X4_250},
      {"4X4_1000", cv::aruco::DICT_4X4_1000},
      {"5X5_50", cv::aruco::DICT_5X5_50},
      {"5X5_100", cv::aruco::DICT_5X5_100},
      {"5X5_250", cv::aruco::DICT_5X5_250},
      {"5X5_1000", cv::aruco::DICT_5X5_1000},
      {"6X6_50", cv::aruco::DICT_6X6_50},
      {"6X6_100", cv::aruco::DICT_6X6_100},
      {"6X6_250", cv::aruco::DICT_6X6_250},
      {"6X6_1000", cv::aruco::DICT_6X6_1000},
      {"7X7_50", cv::aruco::DICT_7X7_50},
      {"7X7_100", cv::aruco::DICT_7X7_100},
      {"7X7_250", cv::aruco::DICT_7X7_250},
      {"7X7_1000", cv::aruco::DICT_7X7_1000},
      {"ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL}};
  return names;
}

[[noreturn]] void fail(const std::string& message) {
  throw PerceptionError("calibration", PerceptionError::Reason::unusable, message);
}

std::string join_ids(const std::vector<int>& ids) {
  std::string text;
  for (int id : ids) text += (text.empty() ? "" : ", ") + std::to_string(id);
  return text;
}

Matrix3 from_cv(const cv::Mat& m) {
  Matrix3 out{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(r * 3 + c)] = m.at<double>(r, c);
  return out;
}

// The marker's corners on the table in the order detectMarkers reports them.
std::array<cv::Point2f, 4> table_corners(const MarkerPlacement& marker, double size) {
  const double h = size / 2.0;
  const auto point = [](double x, double y) { return cv::Point2f(static_cast<float>(x), static_cast<float>(y)); };
  return {point(marker.centre.x - h, marker.centre.y + h), point(marker.centre.x + h, marker.centre.y + h),
          point(marker.centre.x + h, marker.centre.y - h), point(marker.centre.x - h, marker.centre.y - h)};
}

void check_layout(const MarkerLayout& layout, const cv::Ptr<cv::aruco::Dictionary>& dictionary) {
  if (!std::isfinite(layout.size) || layout.size <= 0.0) fail("markers.size must be a positive length (metres)");
  if (layout.markers.empty()) fail("the marker layout names no markers");
  std::set<int> seen;
  for (const MarkerPlacement& marker : layout.markers) {
    if (marker.id < 0 || marker.id >= dictionary->bytesList.rows) {
      fail("marker id " + std::to_string(marker.id) + " is not in dictionary " + layout.dictionary + " (ids 0-" +
           std::to_string(dictionary->bytesList.rows - 1) + ")");
    }
    if (!seen.insert(marker.id).second) fail("marker id " + std::to_string(marker.id) + " is placed twice");
    if (!std::isfinite(marker.centre.x) || !std::isfinite(marker.centre.y)) {
      fail("marker " + std::to_string(marker.id) + " has a non-finite centre");
    }
  }
}

cv::Ptr<cv::aruco::Dictionary> dictionary_named(const std::string& name) {
  const auto found = dictionaries().find(name);
  if (found == dictionaries().end()) {
    std::string known;
    for (const auto& [key, value] : dictionaries()) known += (known.empty() ? "" : ", ") + key;
    fail("unknown marker dictionary \"" + name + "\" (known: " + known + ")");
  }
  return cv::aruco::getPredefinedDictionary(found->second);
}

// The camera that goes with a table-to-image homography.
planner::CameraModel camera_for(const Matrix3& table_to_image, const planner::Intrinsics& intrinsics) {
  try {
    return {intrinsics, planner::pose_from_homography(table_to_image, intrinsics)};
  } catch (const std::invalid_argument& e) {
    fail(std::string("the calibration does not place the table in front of the camera: ") + e.what());
  }
}

Calibration from_markers(const ColourImage& image, const CalibrationInput& input,
                         const planner::Intrinsics& intrinsics) {
  const MarkerLayout& layout = input.markers;
  const cv::Ptr<cv::aruco::Dictionary> dictionary = dictionary_named(layout.dictionary);
  check_layout(layout, dictionary);

  const cv::Mat colour(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  const cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
  // Sub-pixel corners: the homography's accuracy is the object map's accuracy.
  parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  // Two threshold windows rather than three (7 and 17 pixels: a marker's cell is several pixels
  // at any useful resolution), and no candidate whose perimeter is under 5 % of the image's
  // larger side (a 16-pixel marker at 1280 wide): 40 % of the detector's time saved.
  parameters->adaptiveThreshWinSizeMin = 7;
  parameters->adaptiveThreshWinSizeMax = 17;
  parameters->adaptiveThreshWinSizeStep = 10;
  parameters->minMarkerPerimeterRate = 0.05;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dictionary, corners, ids, parameters);

  std::map<int, std::size_t> detected;  // id -> index; a marker seen twice is ambiguous
  std::set<int> duplicated;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!detected.emplace(ids[i], i).second) duplicated.insert(ids[i]);
  }
  std::vector<cv::Point2f> table_points, image_points;
  std::vector<int> used, missing;
  for (const MarkerPlacement& marker : layout.markers) {
    const auto found = detected.find(marker.id);
    if (found == detected.end() || duplicated.count(marker.id) != 0) {
      missing.push_back(marker.id);
      continue;
    }
    const auto table = table_corners(marker, layout.size);
    for (std::size_t k = 0; k < 4; ++k) {
      table_points.push_back(table[k]);
      image_points.push_back(corners[found->second][k]);
    }
    used.push_back(marker.id);
  }
  const std::size_t needed = std::min(kMinMarkers, layout.markers.size());
  if (used.size() < needed) {
    fail("found " + std::to_string(used.size()) + " of the " + std::to_string(layout.markers.size()) + " " +
         layout.dictionary + " markers (missing ids " + join_ids(missing) + "); at least " + std::to_string(needed) +
         " are needed, or give image_to_table, or intrinsics with table_pose");
  }
  std::vector<unsigned char> inliers;
  const cv::Mat h = cv::findHomography(table_points, image_points, cv::RANSAC, kRansacThresholdPx, inliers);
  if (h.empty()) fail("the markers found (ids " + join_ids(used) + ") do not determine a homography");
  const Matrix3 table_to_image = from_cv(h);

  double squared = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < table_points.size(); ++i) {
    if (inliers[i] == 0) continue;
    const auto projected = planner::apply_homography(table_to_image, {table_points[i].x, table_points[i].y});
    if (!projected) continue;
    squared += std::pow(projected->x - image_points[i].x, 2) + std::pow(projected->y - image_points[i].y, 2);
    ++count;
  }
  Calibration calibration;
  calibration.source = Calibration::Source::markers;
  calibration.image_to_table = planner::inverse(table_to_image);
  calibration.camera = camera_for(table_to_image, intrinsics);
  std::sort(used.begin(), used.end());
  calibration.marker_ids = std::move(used);
  calibration.reprojection_error_px = count == 0 ? 0.0 : std::sqrt(squared / static_cast<double>(count));
  return calibration;
}

}  // namespace

MarkerLayout default_marker_layout(const planner::Workspace& workspace) {
  MarkerLayout layout;
  // Each marker's white quiet zone (one cell of a 4x4 marker's 6) and a 5 mm gap stay outside
  // the workspace, so no marker is mistaken for an object.
  const double offset = layout.size / 2.0 + layout.size / 6.0 + 0.005;
  const Vec2 lo = workspace.min, hi = workspace.max;
  layout.markers = {{0, {lo.x - offset, lo.y - offset}},
                    {1, {hi.x + offset, lo.y - offset}},
                    {2, {hi.x + offset, hi.y + offset}},
                    {3, {lo.x - offset, hi.y + offset}}};
  return layout;
}

MarkerLayout default_marker_layout() { return default_marker_layout(planner::Workspace{}); }

Calibration calibrate(const ColourImage& image, const CalibrationInput& input) {
  if (image.width <= 0 || image.height <= 0) fail("the image is empty");
  const planner::Intrinsics intrinsics =
      input.intrinsics.value_or(planner::nominal_intrinsics(image.width, image.height));
  if (input.table_pose) {
    if (!input.intrinsics) fail("table_pose needs intrinsics");
    Calibration calibration;
    calibration.source = Calibration::Source::camera_pose;
    calibration.camera = {intrinsics, *input.table_pose};
    try {
      calibration.image_to_table = planner::inverse(calibration.camera.plane_to_image(0.0));
    } catch (const std::invalid_argument&) {
      fail("the table_pose looks at the table edge-on");
    }
    if (!(calibration.camera.centre().z > 0.0)) fail("the table_pose puts the camera at or below the table");
    calibration.intrinsics_given = true;
    return calibration;
  }
  Calibration calibration;
  if (input.image_to_table) {
    Matrix3 table_to_image;
    try {
      table_to_image = planner::inverse(*input.image_to_table);
    } catch (const std::invalid_argument&) {
      fail("image_to_table is singular");
    }
    calibration.source = Calibration::Source::homography;
    calibration.image_to_table = *input.image_to_table;
    calibration.camera = camera_for(table_to_image, intrinsics);
  } else {
    calibration = from_markers(image, input, intrinsics);
  }
  calibration.intrinsics_given = input.intrinsics.has_value();
  return calibration;
}

}  // namespace pushmog::perception
