// Perception's inputs: image bytes refused for what is wrong with them (and for the right
// reason, which the service turns into a status), and every way of calibrating agreeing.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "pushmog/planner/perception.hpp"
#include "pushmog/planner/scene_generator.hpp"
#include "pushmog/sim/scene_renderer.hpp"

namespace pushmog {
namespace {

using perception::ColourImage;
using perception::PerceptionError;
using Reason = PerceptionError::Reason;

ColourImage gradient(int width, int height) {
  ColourImage image{width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width * height * 3))};
  for (std::size_t i = 0; i < image.bgr.size(); ++i) image.bgr[i] = static_cast<std::uint8_t>(i % 251);
  return image;
}

// Runs `decode` and returns the error it throws; fails when it throws none.
template <typename Decode>
PerceptionError refusal(Decode&& decode) {
  try {
    decode();
  } catch (const PerceptionError& e) {
    return e;
  }
  ADD_FAILURE() << "no PerceptionError";
  return PerceptionError("none", Reason::unusable, "none");
}

bool mentions(const PerceptionError& e, const std::string& text) {
  return std::string(e.what()).find(text) != std::string::npos;
}

void set_be32(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint32_t value) {
  for (int k = 0; k < 4; ++k)
    bytes[at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(value >> (24 - 8 * k));
}

TEST(ImageCodec, PngAndJpegRoundTrip) {
  const ColourImage image = gradient(64, 48);
  const ColourImage png = perception::decode_colour_image(perception::encode_png(image));
  EXPECT_EQ(png.width, 64);
  EXPECT_EQ(png.height, 48);
  EXPECT_EQ(png.bgr, image.bgr);
  const ColourImage jpeg = perception::decode_colour_image(perception::encode_jpeg(image, 95));
  EXPECT_EQ(jpeg.width, 64);
  EXPECT_EQ(jpeg.height, 48);
  perception::DepthImage depth{8, 4, std::vector<std::uint16_t>(32)};
  for (std::size_t i = 0; i < depth.depth.size(); ++i) depth.depth[i] = static_cast<std::uint16_t>(1000 + 37 * i);
  EXPECT_EQ(perception::decode_depth_image(perception::encode_png(depth)).depth, depth.depth);
}

TEST(ImageCodec, BytesThatAreNoImageAreUnreadable) {
  const std::vector<std::uint8_t> png = perception::encode_png(gradient(64, 48));
  const std::vector<std::uint8_t> jpeg = perception::encode_jpeg(gradient(64, 48));
  const std::vector<std::uint8_t> text{'h', 'e', 'l', 'l', 'o'};
  const std::vector<std::uint8_t> none;
  const std::vector<std::uint8_t> short_png(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(png.size() / 2));
  const std::vector<std::uint8_t> short_jpeg(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(jpeg.size() / 2));
  const std::vector<std::uint8_t> header_only(png.begin(), png.begin() + 20);
  struct Case {
    const char* name;
    const std::vector<std::uint8_t>& bytes;
    const char* says;
  };
  for (const Case& c : {Case{"text", text, "not a PNG or JPEG"}, Case{"empty", none, "empty"},
                        Case{"half a PNG", short_png, "truncated"}, Case{"half a JPEG", short_jpeg, "truncated"},
                        Case{"PNG cut in its header", header_only, "IHDR"}}) {
    const PerceptionError e = refusal([&] { perception::decode_colour_image(c.bytes); });
    EXPECT_EQ(e.part(), "image") << c.name;
    EXPECT_EQ(e.reason(), Reason::unreadable) << c.name;
    EXPECT_TRUE(mentions(e, c.says)) << c.name << ": " << e.what();
  }
  std::vector<std::uint8_t> zero = png;
  set_be32(zero, 16, 0);
  const PerceptionError e = refusal([&] { perception::decode_colour_image(zero); });
  EXPECT_EQ(e.reason(), Reason::unreadable);
  EXPECT_TRUE(mentions(e, "zero size")) << e.what();
}

TEST(ImageCodec, HugeDimensionsAreRefusedFromTheHeader) {
  // 100000 x 100000 declared in a 30-byte file: refused before any allocation.
  std::vector<std::uint8_t> huge = perception::encode_png(gradient(4, 4));
  huge.resize(33);
  set_be32(huge, 16, 100000);
  set_be32(huge, 20, 100000);
  const PerceptionError e = refusal([&] { perception::decode_colour_image(huge); });
  EXPECT_EQ(e.reason(), Reason::too_large);
  EXPECT_TRUE(mentions(e, "100000x100000")) << e.what();
  const perception::ImageLimits small{32, 32 * 32};
  const PerceptionError wide =
      refusal([&] { perception::decode_colour_image(perception::encode_png(gradient(33, 4)), small); });
  EXPECT_EQ(wide.reason(), Reason::too_large);
}

TEST(ImageCodec, DepthMustBeSixteenBitPng) {
  const PerceptionError colour =
      refusal([&] { perception::decode_depth_image(perception::encode_png(gradient(8, 8))); });
  EXPECT_EQ(colour.part(), "depth");
  EXPECT_EQ(colour.reason(), Reason::unusable);
  EXPECT_TRUE(mentions(colour, "16-bit")) << colour.what();
  const PerceptionError jpeg =
      refusal([&] { perception::decode_depth_image(perception::encode_jpeg(gradient(8, 8))); });
  EXPECT_EQ(jpeg.reason(), Reason::unusable);
}

struct Rendered {
  planner::Scene scene = planner::generate_scene({});
  sim::Rendering rendering = [this] {
    sim::RenderSettings settings;
    settings.tilt = 0.06;
    settings.tilt_direction = 2.0;
    return sim::render_scene(scene, settings);
  }();
};

const Rendered& rendered() {
  static const Rendered r;
  return r;
}

perception::PerceptionOptions options_for(const planner::Scene& scene) {
  perception::PerceptionOptions options;
  options.region = scene.workspace;
  return options;
}

TEST(Calibration, MarkersHomographyAndPoseAgree) {
  const Rendered& r = rendered();
  perception::CalibrationInput markers;
  markers.markers = r.rendering.markers;
  const perception::Calibration found = perception::calibrate(r.rendering.colour, markers);
  EXPECT_EQ(found.source, perception::Calibration::Source::markers);
  EXPECT_FALSE(found.intrinsics_given);
  const planner::Vec3 truth = r.rendering.camera.centre(), estimate = found.camera.centre();
  EXPECT_NEAR(estimate.x, truth.x, 0.002);
  EXPECT_NEAR(estimate.y, truth.y, 0.002);
  EXPECT_NEAR(estimate.z, truth.z, 0.002);

  perception::CalibrationInput homography;
  homography.image_to_table = planner::inverse(r.rendering.camera.plane_to_image(0.0));
  perception::CalibrationInput pose;
  pose.intrinsics = r.rendering.camera.intrinsics;
  pose.table_pose = r.rendering.camera.pose;
  const auto options = options_for(r.scene);
  const auto by_markers = perception::perceive(r.rendering.colour, nullptr, markers, options);
  const std::array<perception::CalibrationInput, 2> others{homography, pose};
  for (const perception::CalibrationInput& other : others) {
    const auto seen = perception::perceive(r.rendering.colour, nullptr, other, options);
    ASSERT_EQ(seen.objects.size(), by_markers.objects.size());
    for (std::size_t i = 0; i < seen.objects.size(); ++i) {
      const planner::Vec2 a = planner::ConvexPolygon::from_points(seen.objects[i].polygon).centroid();
      const planner::Vec2 b = planner::ConvexPolygon::from_points(by_markers.objects[i].polygon).centroid();
      EXPECT_LT(planner::norm(a - b), 0.001) << seen.objects[i].id;
    }
  }
  EXPECT_EQ(perception::calibrate(r.rendering.colour, pose).source, perception::Calibration::Source::camera_pose);
}

TEST(Calibration, RefusalsSayWhatIsMissing) {
  const Rendered& r = rendered();
  // A plain image has no markers: each missing id is named.
  const ColourImage grey{320, 240, std::vector<std::uint8_t>(320 * 240 * 3, 128)};
  const PerceptionError none = refusal([&] { perception::calibrate(grey, {}); });
  EXPECT_EQ(none.part(), "calibration");
  EXPECT_EQ(none.reason(), Reason::unusable);
  EXPECT_TRUE(mentions(none, "missing ids 0, 1, 2, 3")) << none.what();

  perception::CalibrationInput unknown;
  unknown.markers.dictionary = "9X9_7";
  EXPECT_TRUE(
      mentions(refusal([&] { perception::calibrate(r.rendering.colour, unknown); }), "unknown marker dictionary"));
  perception::CalibrationInput twice;
  twice.markers = r.rendering.markers;
  twice.markers.markers[1].id = twice.markers.markers[0].id;
  EXPECT_TRUE(mentions(refusal([&] { perception::calibrate(r.rendering.colour, twice); }), "placed twice"));
  perception::CalibrationInput pose_alone;
  pose_alone.table_pose = r.rendering.camera.pose;
  EXPECT_TRUE(mentions(refusal([&] { perception::calibrate(r.rendering.colour, pose_alone); }), "needs intrinsics"));
  perception::CalibrationInput singular;
  singular.image_to_table = planner::Matrix3{1, 2, 3, 2, 4, 6, 0, 0, 1};
  EXPECT_TRUE(mentions(refusal([&] { perception::calibrate(r.rendering.colour, singular); }), "singular"));

  // Depth of another size than the colour image.
  perception::CalibrationInput markers;
  markers.markers = r.rendering.markers;
  const perception::DepthImage small{10, 10, std::vector<std::uint16_t>(100, 900)};
  const PerceptionError depth =
      refusal([&] { perception::perceive(r.rendering.colour, &small, markers, options_for(r.scene)); });
  EXPECT_EQ(depth.part(), "depth");
  EXPECT_TRUE(mentions(depth, "10x10")) << depth.what();
}

// A client's homography may send the workspace anywhere in the image, or far outside it. Found
// by tests/fuzz: a workspace squeezed to two pixels' width reached OpenCV's resize with an empty
// size (a 500 from the service), and one blown up overflowed the smallest object's pixel count.
TEST(Calibration, AWorkspaceTheCalibrationSqueezesOrFlingsIsRefused) {
  const ColourImage grey{320, 240, std::vector<std::uint8_t>(320 * 240 * 3, 128)};
  const auto calibration = [](const planner::Matrix3& image_to_table) {
    perception::Calibration c;
    c.source = perception::Calibration::Source::homography;
    c.image_to_table = image_to_table;
    return c;
  };
  perception::PerceptionOptions options;  // the default workspace, 0.6 x 0.4 m

  // 1 m a pixel across, 2 mm down: the workspace is 2 pixels wide at the image's left edge.
  const PerceptionError squeezed =
      refusal([&] { perception::perceive(grey, nullptr, calibration({1.0, 0, 0, 0, 0.002, 0, 0, 0, 1}), options); });
  EXPECT_EQ(squeezed.part(), "calibration");
  EXPECT_EQ(squeezed.reason(), Reason::unusable);
  EXPECT_TRUE(mentions(squeezed, "too few to find objects in")) << squeezed.what();

  // The workspace's far side a hair short of the camera's horizon, 6e11 pixels out.
  const planner::Matrix3 toward_horizon{1, 0, 0, 0, 1, 0, -(1.0 - 1e-12) / 0.6, 0, 1};
  const PerceptionError flung = refusal(
      [&] { perception::perceive(grey, nullptr, calibration(planner::inverse(toward_horizon)), options); });
  EXPECT_EQ(flung.part(), "calibration");
  EXPECT_TRUE(mentions(flung, "does not project into the image")) << flung.what();

  // 2 um a pixel: the workspace spans the whole image many times over, and min_area's square
  // metre is 2.5e11 pixels. The smallest object can be no larger than the image.
  options.min_area = 1.0;
  const perception::Perception blown_up =
      perception::perceive(grey, nullptr, calibration({2e-6, 0, 0, 0, 2e-6, 0, 0, 0, 1}), options);
  EXPECT_TRUE(blown_up.objects.empty());
}

}  // namespace
}  // namespace pushmog
