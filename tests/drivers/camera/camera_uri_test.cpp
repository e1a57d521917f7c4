// Cameras named by configuration strings: each scheme opens its source with its options, and a
// typo in a configuration file is an error that names it rather than a default taken silently.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "camera_test_support.hpp"
#include "pushmog/drivers/camera/camera_uri.hpp"

namespace pushmog {
namespace {

using drivers::camera::Camera;
using drivers::camera::CameraError;
using drivers::camera::open_camera;
using Reason = CameraError::Reason;
using testing::camera_error;
using testing::depth_map;
using testing::mentions;
using testing::picture;
using testing::TempDir;
using testing::write_bytes;

TEST(CameraUri, FileWithDepth) {
  TempDir dir;
  write_bytes(dir / "t.png", perception::encode_png(picture(9, 7, 0)));
  write_bytes(dir / "d.png", perception::encode_png(depth_map(9, 7, 0)));
  const std::string uri = "file:" + (dir / "t.png").string() + "?depth=" + (dir / "d.png").string();
  const auto camera = open_camera(uri);
  EXPECT_EQ(camera->source(), uri);
  const auto frame = camera->capture();
  EXPECT_EQ(frame.colour.width, 9);
  EXPECT_TRUE(frame.depth.has_value());
  EXPECT_EQ(camera_error([&] { camera->capture(); }).reason(), Reason::exhausted);
}

TEST(CameraUri, DirectoryLooping) {
  TempDir dir;
  write_bytes(dir / "a.png", perception::encode_png(picture(3, 3, 0)));
  write_bytes(dir / "b.png", perception::encode_png(picture(4, 3, 1)));
  const auto camera = open_camera("dir:" + dir.path().string() + "?loop=true");
  for (int width : {3, 4, 3}) EXPECT_EQ(camera->capture().colour.width, width);
}

TEST(CameraUri, PatternWithStart) {
  TempDir dir;
  write_bytes(dir / "f07.png", perception::encode_png(picture(7, 2, 0)));
  write_bytes(dir / "f08.png", perception::encode_png(picture(8, 2, 0)));
  const auto camera = open_camera("pattern:" + dir.path().string() + "/f%02d.png?start=7&loop=0");
  EXPECT_EQ(camera->capture().colour.width, 7);
  EXPECT_EQ(camera->capture().colour.width, 8);
  EXPECT_EQ(camera_error([&] { camera->capture(); }).reason(), Reason::exhausted);
}

TEST(CameraUri, HttpOptionsFollowTheFragment) {
  // Port 1 on loopback refuses at once: the URL (without the fragment) is what was asked for.
  const auto camera =
      open_camera("http://127.0.0.1:1/snapshot.png?channel=2#connect_timeout_ms=300&read_timeout_ms=300");
  EXPECT_EQ(camera->source(), "http://127.0.0.1:1/snapshot.png?channel=2");
  const auto started = std::chrono::steady_clock::now();
  const CameraError error = camera_error([&] { camera->capture(); });
  EXPECT_EQ(error.reason(), Reason::unavailable) << error.what();
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(2));
}

TEST(CameraUri, MistakesAreNamed) {
  TempDir dir;
  write_bytes(dir / "a.png", perception::encode_png(picture(3, 3, 0)));
  const std::string a = (dir / "a.png").string();
  const struct {
    std::string uri;
    std::string named;
  } cases[] = {
      {"camera0", "unknown scheme"},
      {"rtsp://10.0.0.1/live", "unknown scheme"},
      {"file:", "names no file"},
      {"file:" + a + "?lop=true", "unknown option 'lop'"},
      {"file:" + a + "?loop=maybe", "loop=maybe"},
      {"file:" + a + "?loop=1&loop=0", "given twice"},
      {"file:" + a + "?start=1", "unknown option 'start'"},
      {"file:" + a + "?depth", "not key=value"},
      {"pattern:" + dir.path().string() + "/%d.png?start=-2", "start=-2"},
      {"pattern:" + dir.path().string() + "/%d.png?start=one", "start=one"},
      {"pattern:" + dir.path().string() + "/a.png", "no %d"},
      {"v4l2:0?width=wide", "width=wide"},
      {"v4l2:0?exposure=3", "unknown option 'exposure'"},
      {"http://127.0.0.1:1/#timeout=5", "unknown option 'timeout'"},
      {"http://", "no host"},
      {"ffmpeg:", "names no stream"},
  };
  for (const auto& c : cases) {
    try {
      open_camera(c.uri);
      ADD_FAILURE() << c.uri << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(mentions(e, c.named)) << c.uri << ": " << e.what();
    }
  }
}

TEST(CameraUri, MissingSourcesAreUnavailable) {
  TempDir dir;
  EXPECT_EQ(camera_error([&] { open_camera("dir:" + (dir / "none").string()); }).reason(), Reason::unavailable);
  EXPECT_EQ(camera_error([&] { open_camera("v4l2:/dev/pushmog-no-such-camera"); }).reason(), Reason::unavailable);
  // A single file is read at capture, so that a recording can be replaced between runs.
  const auto later = open_camera("file:" + (dir / "none.png").string());
  EXPECT_EQ(camera_error([&] { later->capture(); }).reason(), Reason::unavailable);
}

}  // namespace
}  // namespace pushmog
