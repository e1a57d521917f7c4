// Perception: an overhead colour image (and optionally an aligned depth image) in, the table's
// object map out (Alg. 1, lines 2-3). The only planner part that uses OpenCV, and only inside
// its .cpp files: this interface speaks plain value types.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushmog/planner/camera_model.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::perception {

// 8-bit colour, 3 channels in OpenCV's B, G, R order, rows top to bottom.
struct ColourImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bgr;
};

// 16-bit depth aligned with the colour image: value * depth_scale = metres along the optical
// axis; 0 means no reading.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> depth;
};

struct ImageLimits {
  int max_side = 8192;                      // pixels, either dimension
  std::int64_t max_pixels = 4096LL * 4096;  // width * height
};

// What is wrong with an input: `part` names it ("image", "depth" or "calibration"), the
// reason says what kind of wrong (a service maps it to a status), the message says what is
// wrong in words a caller can act on.
class PerceptionError : public std::invalid_argument {
 public:
  enum class Reason {
    unreadable,  // not an image, empty, truncated, corrupt, zero size
    too_large,   // dimensions over the ImageLimits
    unusable,    // decoded, but not what perception needs (wrong depth format or size, no markers, ...)
  };
  PerceptionError(std::string part, Reason reason, const std::string& message);
  const std::string& part() const { return part_; }
  Reason reason() const { return reason_; }

 private:
  std::string part_;
  Reason reason_;
};

// PNG or JPEG bytes to a colour image (grey, alpha and 16-bit images are converted). The
// dimensions are read from the file's header and checked against `limits` before anything is
// decoded. Throws PerceptionError("image", ...): unreadable for an empty, unknown, truncated or
// corrupt image, too_large over the limits.
ColourImage decode_colour_image(std::span<const std::uint8_t> bytes, const ImageLimits& limits = {});
// A 16-bit single-channel PNG. Throws PerceptionError("depth", ...): as above, and unusable
// for a JPEG or a PNG of another format.
DepthImage decode_depth_image(std::span<const std::uint8_t> bytes, const ImageLimits& limits = {});
std::vector<std::uint8_t> encode_png(const ColourImage& image);
std::vector<std::uint8_t> encode_png(const DepthImage& image);
std::vector<std::uint8_t> encode_jpeg(const ColourImage& image, int quality = 92);

// An ArUco marker lying flat on the table, its edges along the table's axes and its top-left
// corner (as drawn) toward -x, +y.
struct MarkerPlacement {
  int id = 0;
  planner::Vec2 centre;
};

struct MarkerLayout {
  std::string dictionary = "4X4_50";
  double size = 0.05;  // side of the black square, metres
  std::vector<MarkerPlacement> markers;
};

// Ids 0-3 just outside the corners of `workspace` (0 at min x min y, then counter-clockwise).
MarkerLayout default_marker_layout(const planner::Workspace& workspace);
// The same for the default workspace.
MarkerLayout default_marker_layout();

// How the image relates to the table. With neither a homography nor a pose, the markers are
// found in the image. Intrinsics, when given, make the camera centre exact (it corrects the
// parallax of object tops and turns depth into heights); otherwise nominal_intrinsics().
struct CalibrationInput {
  MarkerLayout markers = default_marker_layout();
  std::optional<planner::Matrix3> image_to_table;  // a homography: pixels to table metres
  std::optional<planner::Intrinsics> intrinsics;
  std::optional<planner::CameraPose> table_pose;  // with intrinsics: the whole camera
};

struct Calibration {
  enum class Source { markers, homography, camera_pose };
  Source source = Source::markers;
  planner::Matrix3 image_to_table{};
  planner::CameraModel camera;
  bool intrinsics_given = false;
  std::vector<int> marker_ids;         // the markers found and used, ascending
  double reprojection_error_px = 0.0;  // markers: RMS of their corners through the homography
};

// Throws PerceptionError("calibration", ...): markers missing (naming which), a homography or
// pose that does not map the table in front of the camera, an unknown dictionary.
Calibration calibrate(const ColourImage& image, const CalibrationInput& input);

struct PerceptionOptions {
  planner::Workspace region;     // objects are looked for inside this table rectangle
  double depth_scale = 0.001;    // metres per depth unit
  double default_height = 0.03;  // reported when neither depth nor parallax measures it
  double min_area = 1.5e-4;      // m^2: smaller regions are noise, not objects
  std::size_t max_objects = 1000;
};

struct PerceivedObject {
  enum class HeightSource { depth, parallax, assumed };
  std::string id;                      // "p1", "p2", ... in image order
  std::vector<planner::Vec2> polygon;  // footprint, convex, 3-8 vertices, counter-clockwise
  double height = 0.0;
  HeightSource height_source = HeightSource::assumed;
  double confidence = 0.0;                // 0-1: how well the polygon explains the pixels
  std::vector<planner::Vec2> contour_px;  // the outline found in the image, pixels
};

struct Perception {
  Calibration calibration;
  std::vector<PerceivedObject> objects;
};

// Throws PerceptionError for a depth image of another size than the colour image ("depth") or
// a calibration that fails ("calibration").
Perception perceive(const ColourImage& image, const DepthImage* depth, const CalibrationInput& calibration,
                    const PerceptionOptions& options);
// The same with a calibration already made (a fixed camera calibrates once).
Perception perceive(const ColourImage& image, const DepthImage* depth, const Calibration& calibration,
                    const PerceptionOptions& options);

}  // namespace pushmog::perception
