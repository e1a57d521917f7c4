// Recorded cameras: one file, a directory in name order, a numbered pattern, each with depth
// beside it; every bad file ends in the CameraError that says why.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "camera_test_support.hpp"
#include "pushmog/drivers/camera/file_camera.hpp"
#include "pushmog/drivers/camera/frame_files.hpp"

namespace pushmog {
namespace {

using drivers::camera::CameraError;
using drivers::camera::FileCamera;
using drivers::camera::FileCameraOptions;
using drivers::camera::Frame;
using drivers::camera::FrameFiles;
using drivers::camera::frames_in_directory;
using drivers::camera::frames_of_pattern;
using Reason = CameraError::Reason;
using testing::camera_error;
using testing::depth_map;
using testing::mentions;
using testing::picture;
using testing::TempDir;
using testing::write_bytes;
using testing::write_text;

TEST(FileCamera, OneFileWithDepthOnceThenExhausted) {
  TempDir dir;
  const auto colour = picture(32, 24, 1);
  const auto depth = depth_map(32, 24, 1);
  write_bytes(dir / "table.png", perception::encode_png(colour));
  write_bytes(dir / "depth.png", perception::encode_png(depth));
  FileCamera camera({{dir / "table.png", dir / "depth.png"}}, "file:table.png");

  const auto before = std::chrono::system_clock::now();
  const Frame frame = camera.capture();
  EXPECT_EQ(frame.colour.width, 32);
  EXPECT_EQ(frame.colour.bgr, colour.bgr);
  ASSERT_TRUE(frame.depth.has_value());
  EXPECT_EQ(frame.depth->depth, depth.depth);
  EXPECT_EQ(frame.sequence, 0u);
  EXPECT_GE(frame.timestamp, before);
  EXPECT_LE(frame.timestamp, std::chrono::system_clock::now());

  const CameraError end = camera_error([&] { camera.capture(); });
  EXPECT_EQ(end.reason(), Reason::exhausted);
  EXPECT_EQ(end.source(), "file:table.png");
}

TEST(FileCamera, LoopingGoesOnWithNewSequenceNumbers) {
  TempDir dir;
  write_bytes(dir / "a.jpg", perception::encode_jpeg(picture(16, 16, 2)));
  FileCameraOptions options;
  options.loop = true;
  FileCamera camera({{dir / "a.jpg", std::nullopt}}, "loop", options);
  for (std::uint64_t i = 0; i < 3; ++i) {
    const Frame frame = camera.capture();
    EXPECT_EQ(frame.sequence, i);
    EXPECT_EQ(frame.colour.width, 16);
    EXPECT_FALSE(frame.depth.has_value());
  }
}

TEST(FileCamera, DirectoryReplaysInNameOrderWithMatchingDepth) {
  TempDir dir;
  // Written out of order, with things that are not images beside them.
  const std::vector<std::string> names{"frame-002.png", "frame-000.png", "frame-001.jpeg"};
  for (int i : {2, 0}) {
    write_bytes(dir / ("colour/frame-00" + std::to_string(i) + ".png"), perception::encode_png(picture(10 + i, 8, i)));
  }
  write_bytes(dir / "colour/frame-001.jpeg", perception::encode_jpeg(picture(11, 8, 1)));
  write_text(dir / "colour/notes.txt", "not an image");
  std::filesystem::create_directories(dir / "colour/sub.png");
  for (const std::string& name : names) {
    const int i = name[8] - '0';
    write_bytes(dir / ("depth/" + name), perception::encode_png(depth_map(10 + i, 8, i)));
  }

  const std::vector<FrameFiles> files = frames_in_directory(dir / "colour", dir / "depth");
  ASSERT_EQ(files.size(), 3u);
  FileCamera camera(files, "dir");
  EXPECT_EQ(camera.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const Frame frame = camera.capture();
    EXPECT_EQ(frame.colour.width, 10 + i) << "frame " << i;
    ASSERT_TRUE(frame.depth.has_value());
    EXPECT_EQ(frame.depth->depth, depth_map(10 + i, 8, i).depth);
  }
  if (::testing::Test::HasFailure()) return;
  EXPECT_EQ(camera_error([&] { camera.capture(); }).reason(), Reason::exhausted);
}

TEST(FileCamera, DirectoryProblemsAreUnavailable) {
  TempDir dir;
  const auto missing = camera_error([&] { frames_in_directory(dir / "nowhere"); });
  EXPECT_EQ(missing.reason(), Reason::unavailable);
  EXPECT_TRUE(mentions(missing, "nowhere"));

  write_text(dir / "empty/readme.md", "no images here");
  const auto empty = camera_error([&] { frames_in_directory(dir / "empty"); });
  EXPECT_EQ(empty.reason(), Reason::unavailable);
  EXPECT_TRUE(mentions(empty, "no .png"));

  write_bytes(dir / "colour/a.png", perception::encode_png(picture(4, 4, 0)));
  write_bytes(dir / "colour/b.png", perception::encode_png(picture(4, 4, 1)));
  write_bytes(dir / "depth/a.png", perception::encode_png(depth_map(4, 4, 0)));
  const auto unpaired = camera_error([&] { frames_in_directory(dir / "colour", dir / "depth"); });
  EXPECT_EQ(unpaired.reason(), Reason::unavailable);
  EXPECT_TRUE(mentions(unpaired, "b.png"));
}

TEST(FileCamera, PatternNumbersFilesFromStartToTheFirstGap) {
  TempDir dir;
  for (int i : {1, 2, 4}) {  // 4 comes after the gap at 3: not part of the recording
    const std::string n = std::to_string(i);
    write_bytes(dir / ("c%-00" + n + ".png"), perception::encode_png(picture(5 + i, 4, i)));
    write_bytes(dir / ("d" + n + ".png"), perception::encode_png(depth_map(5 + i, 4, i)));
  }
  const std::string base = dir.path().string();
  const std::vector<FrameFiles> files = frames_of_pattern(base + "/c%%-%03d.png", base + "/d%d.png", 1);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].colour, dir / "c%-001.png");
  EXPECT_EQ(files[1].depth, dir / "d2.png");
  FileCamera camera(files, "pattern");
  for (int i = 1; i <= 2; ++i) {
    const Frame frame = camera.capture();
    EXPECT_EQ(frame.colour.width, 5 + i);
    ASSERT_TRUE(frame.depth.has_value());
    EXPECT_EQ(frame.depth->depth, depth_map(5 + i, 4, i).depth);
  }

  const auto no_first = camera_error([&] { frames_of_pattern(base + "/c%%-%03d.png", std::nullopt, 0); });
  EXPECT_EQ(no_first.reason(), Reason::unavailable);
  EXPECT_TRUE(mentions(no_first, "c%-000.png")) << no_first.what();
  std::filesystem::remove(dir / "d2.png");
  const auto unpaired = camera_error([&] { frames_of_pattern(base + "/c%%-%03d.png", base + "/d%d.png", 1); });
  EXPECT_EQ(unpaired.reason(), Reason::unavailable);
  EXPECT_TRUE(mentions(unpaired, "d2.png")) << unpaired.what();
}

TEST(FileCamera, PatternsOtherThanOneIntegerConversionAreRefused) {
  // Formatted here, never by snprintf: a pattern is data from a configuration file.
  for (const char* bad : {"plain.png", "%s.png", "%x.png", "%-4d.png", "%d-%d.png", "%123d.png", "%"}) {
    EXPECT_THROW(frames_of_pattern(bad, std::nullopt), std::invalid_argument) << bad;
  }
  EXPECT_THROW(frames_of_pattern("%d.png", std::string_view("%s.png")), std::invalid_argument);
  EXPECT_THROW(frames_of_pattern("%d.png", std::nullopt, -1), std::invalid_argument);
}

TEST(FileCamera, BadFilesAreBadFramesAndTheReplayMovesOn) {
  TempDir dir;
  const auto good = perception::encode_png(picture(12, 10, 3));
  write_text(dir / "0-text.png", "this is not a PNG");
  write_bytes(dir / "1-truncated.png", std::vector<std::uint8_t>(good.begin(), good.begin() + good.size() / 2));
  write_bytes(dir / "2-empty.png", {});
  write_bytes(dir / "3-good.png", good);
  write_bytes(dir / "4-gone.png", good);
  FileCamera camera(frames_in_directory(dir.path()), "dir:bad");
  std::filesystem::remove(dir / "4-gone.png");

  for (const char* name : {"0-text.png", "1-truncated.png", "2-empty.png"}) {
    const CameraError error = camera_error([&] { camera.capture(); });
    EXPECT_EQ(error.reason(), Reason::bad_frame) << name << ": " << error.what();
    EXPECT_TRUE(mentions(error, name)) << error.what();
  }
  EXPECT_EQ(camera.capture().sequence, 0u);  // only delivered frames are numbered
  const CameraError gone = camera_error([&] { camera.capture(); });
  EXPECT_EQ(gone.reason(), Reason::unavailable) << gone.what();
  EXPECT_EQ(camera_error([&] { camera.capture(); }).reason(), Reason::exhausted);
}

TEST(FileCamera, DepthThatIsNotAlignedSixteenBitIsABadFrame) {
  TempDir dir;
  write_bytes(dir / "c.png", perception::encode_png(picture(12, 10, 0)));
  write_bytes(dir / "small.png", perception::encode_png(depth_map(6, 5, 0)));
  write_bytes(dir / "colour-as-depth.png", perception::encode_png(picture(12, 10, 1)));
  FileCamera camera({{dir / "c.png", dir / "small.png"}, {dir / "c.png", dir / "colour-as-depth.png"}}, "pairs");
  const CameraError misaligned = camera_error([&] { camera.capture(); });
  EXPECT_EQ(misaligned.reason(), Reason::bad_frame);
  EXPECT_TRUE(mentions(misaligned, "aligned")) << misaligned.what();
  const CameraError eight_bit = camera_error([&] { camera.capture(); });
  EXPECT_EQ(eight_bit.reason(), Reason::bad_frame);
  EXPECT_TRUE(mentions(eight_bit, "depth")) << eight_bit.what();
}

TEST(FileCamera, AnEmptyListIsRefused) {
  EXPECT_THROW(FileCamera({}, "nothing"), std::invalid_argument);
}

}  // namespace
}  // namespace pushmog
