#include "markers.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>

namespace pushmog::sim {
namespace {

// The names perception's calibration accepts.
cv::Ptr<cv::aruco::Dictionary> dictionary_named(const std::string& name) {
  static const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME> names{
      {"4X4_50", cv::aruco::DICT_4X4_50},     {"4X4_100", cv::aruco::DICT_4X4_100},
      {"4X4_250", cv::aruco::DICT_4X4_250},   {"4X4_1000", cv::aruco::DICT_4X4_1000},
      {"5X5_50", cv::aruco::DICT_5X5_50},     {"5X5_100", cv::aruco::DICT_5X5_100},
      {"5X5_250", cv::aruco::DICT_5X5_250},   {"5X5_1000", cv::aruco::DICT_5X5_1000},
      {"6X6_50", cv::aruco::DICT_6X6_50},     {"6X6_100", cv::aruco::DICT_6X6_100},
      {"6X6_250", cv::aruco::DICT_6X6_250},   {"6X6_1000", cv::aruco::DICT_6X6_1000},
      {"7X7_50", cv::aruco::DICT_7X7_50},     {"7X7_100", cv::aruco::DICT_7X7_100},
      {"7X7_250", cv::aruco::DICT_7X7_250},   {"7X7_1000", cv::aruco::DICT_7X7_1000},
      {"ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL}};
  const auto found = names.find(name);
  if (found == names.end()) throw std::invalid_argument("unknown marker dictionary \"" + name + "\"");
  return cv::aruco::getPredefinedDictionary(found->second);
}

// The table rectangle [x0, x1] x [y0, y1].
TableQuad rectangle(double x0, double y0, double x1, double y1) { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}; }

}  // namespace

std::vector<MarkerQuads> marker_quads(const perception::MarkerLayout& layout) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary = dictionary_named(layout.dictionary);
  if (!std::isfinite(layout.size) || !(layout.size > 0.0)) {
    throw std::invalid_argument("markers.size must be a positive length (metres)");
  }
  // The bitmap with its one-cell black border, one pixel per cell.
  const int cells = dictionary->markerSize + 2;
  const double cell = layout.size / cells;
  std::vector<MarkerQuads> out;
  std::set<int> seen;
  for (const perception::MarkerPlacement& marker : layout.markers) {
    if (marker.id < 0 || marker.id >= dictionary->bytesList.rows) {
      throw std::invalid_argument("marker id " + std::to_string(marker.id) + " is not in dictionary " +
                                  layout.dictionary);
    }
    if (!seen.insert(marker.id).second) {
      throw std::invalid_argument("marker id " + std::to_string(marker.id) + " is placed twice");
    }
    if (!std::isfinite(marker.centre.x) || !std::isfinite(marker.centre.y)) {
      throw std::invalid_argument("marker " + std::to_string(marker.id) + " has a non-finite centre");
    }
    cv::Mat bitmap;
    cv::aruco::drawMarker(dictionary, marker.id, cells, bitmap, 1);
    // Bitmap row r, column c is the cell whose top-left corner is at (left + c cell, top - r cell).
    const double left = marker.centre.x - layout.size / 2.0, top = marker.centre.y + layout.size / 2.0;
    MarkerQuads quads;
    quads.id = marker.id;
    quads.paper = rectangle(left - cell, top - layout.size - cell, left + layout.size + cell, top + cell);
    for (int r = 0; r < cells; ++r) {
      for (int c = 0; c < cells; ++c) {
        if (bitmap.at<std::uint8_t>(r, c) != 0) continue;
        quads.ink.push_back(rectangle(left + c * cell, top - (r + 1) * cell, left + (c + 1) * cell, top - r * cell));
      }
    }
    out.push_back(std::move(quads));
  }
  return out;
}

}  // namespace pushmog::sim
