// The HTTP camera against the simulated cell's snapshot endpoint over loopback: the picture it
// gets is the scene as rendered (perception calibrates on it), depth comes with it, and each
// injected fault ends in the documented CameraError within its timeout.
#include <gtest/gtest.h>

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "camera_test_support.hpp"
#include "pushmog/drivers/camera/http_camera.hpp"
#include "pushmog/sim/cell/snapshot_endpoint.hpp"
#include "scene_builders.hpp"

namespace pushmog {
namespace {

using drivers::camera::CameraError;
using drivers::camera::Frame;
using drivers::camera::HttpCamera;
using drivers::camera::HttpCameraOptions;
using sim::cell::CameraFrame;
using sim::cell::SnapshotEndpoint;
using sim::cell::SnapshotFault;
using Reason = CameraError::Reason;
using testing::camera_error;
using testing::mentions;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

sim::RenderSettings small_camera() {
  sim::RenderSettings settings;
  settings.width = 640;
  settings.height = 400;
  settings.mm_per_pixel = 1.5;  // the workspace and its corner markers fill the picture
  settings.depth = true;
  return settings;
}

TEST(SnapshotCamera, DeliversTheRenderedSceneThatPerceptionCalibratesOn) {
  const planner::Scene scene = testing::example_scene();
  const sim::Rendering truth = sim::render_scene(scene, small_camera());
  SnapshotEndpoint endpoint(std::make_shared<sim::cell::SceneFrameProvider>(scene, small_camera()));
  ASSERT_GT(endpoint.port(), 0);
  HttpCamera camera(endpoint.url("/snapshot.png"));

  const Frame frame = camera.capture();
  EXPECT_EQ(frame.colour.width, 640);
  EXPECT_EQ(frame.colour.height, 400);
  EXPECT_EQ(frame.colour.bgr, truth.colour.bgr);  // PNG is lossless
  EXPECT_FALSE(frame.depth.has_value());
  const perception::Calibration calibration = perception::calibrate(frame.colour, {});
  EXPECT_EQ(calibration.marker_ids, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_LT(calibration.reprojection_error_px, 1.0);

  const Frame again = camera.capture();
  EXPECT_EQ(again.sequence, 1u);
  EXPECT_GE(again.timestamp, frame.timestamp);
}

TEST(SnapshotCamera, MultipartCarriesTheDepthTakenWithTheImage) {
  const planner::Scene scene = testing::example_scene();
  const sim::Rendering truth = sim::render_scene(scene, small_camera());
  auto provider = std::make_shared<sim::cell::SceneFrameProvider>(scene, small_camera());
  SnapshotEndpoint endpoint(provider);
  HttpCamera camera(endpoint.url("/snapshot"));
  const Frame frame = camera.capture();
  EXPECT_EQ(frame.colour.bgr, truth.colour.bgr);
  ASSERT_TRUE(frame.depth.has_value());
  EXPECT_EQ(frame.depth->depth, truth.depth->depth);

  HttpCamera depth_only(endpoint.url("/depth.png"));  // a depth PNG decodes as a (grey) picture
  EXPECT_EQ(depth_only.capture().colour.width, 640);

  // The table changes: the next snapshot shows it.
  planner::Scene cleared = scene;
  cleared.objects.pop_back();
  provider->set_scene(cleared);
  EXPECT_EQ(camera.capture().colour.bgr, sim::render_scene(cleared, small_camera()).colour.bgr);
}

// A fixed small frame, so that the fault tests cost no rendering; and a provider that fails.
class FixedFrames final : public sim::cell::FrameProvider {
 public:
  explicit FixedFrames(bool with_depth) {
    frame_ = std::make_shared<CameraFrame>(CameraFrame{testing::picture(48, 32, 4), std::nullopt});
    if (with_depth) frame_->depth = testing::depth_map(48, 32, 4);
  }
  std::shared_ptr<const CameraFrame> frame() override { return frame_; }

 private:
  std::shared_ptr<CameraFrame> frame_;
};

class BrokenProvider final : public sim::cell::FrameProvider {
 public:
  std::shared_ptr<const CameraFrame> frame() override { throw std::runtime_error("renderer out of memory"); }
};

HttpCameraOptions quick() {
  HttpCameraOptions options;
  options.connect_timeout = milliseconds(300);
  options.read_timeout = milliseconds(300);
  return options;
}

// Runs `capture` and checks that it throws `reason` within `limit`.
template <typename Capture>
CameraError fails_within(Capture&& capture, Reason reason, milliseconds limit) {
  const auto started = Clock::now();
  const CameraError error = camera_error(capture);
  EXPECT_EQ(error.reason(), reason) << error.what();
  EXPECT_LT(Clock::now() - started, limit) << error.what();
  return error;
}

TEST(SnapshotCamera, FailingCameraIsUnavailableAndRecovers) {
  SnapshotEndpoint endpoint(std::make_shared<FixedFrames>(false));
  HttpCamera camera(endpoint.url(), quick());
  endpoint.set_fault(SnapshotFault::fail);
  const CameraError error = fails_within([&] { camera.capture(); }, Reason::unavailable, milliseconds(2000));
  EXPECT_TRUE(mentions(error, "HTTP 503")) << error.what();
  EXPECT_TRUE(mentions(error, "injected")) << error.what();
  endpoint.set_fault(SnapshotFault::none);
  EXPECT_EQ(camera.capture().colour.width, 48);
}

TEST(SnapshotCamera, HangingCameraTimesOutAndRecovers) {
  SnapshotEndpoint endpoint(std::make_shared<FixedFrames>(true));
  HttpCamera camera(endpoint.url("/snapshot"), quick());
  endpoint.set_fault(SnapshotFault::hang);
  fails_within([&] { camera.capture(); }, Reason::timeout, milliseconds(2000));
  endpoint.set_fault(SnapshotFault::none);
  const Frame frame = camera.capture();
  EXPECT_TRUE(frame.depth.has_value());
  EXPECT_EQ(frame.sequence, 0u);  // failed captures are not numbered
}

TEST(SnapshotCamera, SlowCameraTimesOutOnlyBeyondTheReadTimeout) {
  SnapshotEndpoint endpoint(std::make_shared<FixedFrames>(false));
  endpoint.set_delay(milliseconds(150));
  HttpCameraOptions patient = quick();
  patient.read_timeout = milliseconds(1500);
  HttpCamera slow_but_fine(endpoint.url(), patient);
  const auto started = Clock::now();
  EXPECT_EQ(slow_but_fine.capture().colour.width, 48);
  EXPECT_GE(Clock::now() - started, milliseconds(150));

  endpoint.set_delay(milliseconds(1000));
  HttpCamera impatient(endpoint.url(), quick());
  fails_within([&] { impatient.capture(); }, Reason::timeout, milliseconds(900));
}

TEST(SnapshotCamera, ConnectionTheEndpointClosedWhileIdleIsReopened) {
  sim::cell::SnapshotEndpointConfig config;
  config.keep_alive_timeout = std::chrono::seconds(1);
  SnapshotEndpoint endpoint(std::make_shared<FixedFrames>(false), config);
  HttpCamera camera(endpoint.url(), quick());
  EXPECT_EQ(camera.capture().sequence, 0u);
  std::this_thread::sleep_for(milliseconds(1300));  // a cell captures every few seconds
  EXPECT_EQ(camera.capture().sequence, 1u);
}

TEST(SnapshotCamera, CorruptImagesAreBadFrames) {
  SnapshotEndpoint endpoint(std::make_shared<FixedFrames>(true));
  endpoint.set_fault(SnapshotFault::corrupt);
  for (const char* path : {"/snapshot.png", "/snapshot"}) {
    HttpCamera camera(endpoint.url(path), quick());
    fails_within([&] { camera.capture(); }, Reason::bad_frame, milliseconds(2000));
  }
}

TEST(SnapshotCamera, StoppedOrWrongEndpointIsUnavailable) {
  auto endpoint = std::make_unique<SnapshotEndpoint>(std::make_shared<FixedFrames>(false));
  HttpCamera missing_path(endpoint->url("/nothing-here"), quick());
  EXPECT_TRUE(
      mentions(fails_within([&] { missing_path.capture(); }, Reason::unavailable, milliseconds(2000)), "HTTP 404"));
  HttpCamera no_depth(endpoint->url("/depth.png"), quick());
  EXPECT_TRUE(mentions(fails_within([&] { no_depth.capture(); }, Reason::unavailable, milliseconds(2000)), "no depth"));

  HttpCamera camera(endpoint->url(), quick());
  EXPECT_EQ(camera.capture().colour.width, 48);
  endpoint.reset();
  fails_within([&] { camera.capture(); }, Reason::unavailable, milliseconds(2000));
}

TEST(SnapshotCamera, FailingProviderIsReportedByTheEndpoint) {
  SnapshotEndpoint endpoint(std::make_shared<BrokenProvider>());
  HttpCamera camera(endpoint.url(), quick());
  const CameraError error = fails_within([&] { camera.capture(); }, Reason::unavailable, milliseconds(2000));
  EXPECT_TRUE(mentions(error, "HTTP 500")) << error.what();
  EXPECT_TRUE(mentions(error, "renderer out of memory")) << error.what();
}

TEST(SnapshotCamera, StopReleasesHangingRequests) {
  auto endpoint = std::make_unique<SnapshotEndpoint>(std::make_shared<FixedFrames>(false));
  endpoint->set_fault(SnapshotFault::hang);
  HttpCameraOptions patient = quick();
  patient.read_timeout = milliseconds(10000);
  HttpCamera camera(endpoint->url(), patient);
  std::atomic<bool> answered{false};
  std::thread waiting([&] {
    camera_error([&] { camera.capture(); });
    answered = true;
  });
  std::this_thread::sleep_for(milliseconds(200));
  const auto started = Clock::now();
  endpoint->stop();
  EXPECT_LT(Clock::now() - started, milliseconds(3000));
  waiting.join();
  EXPECT_TRUE(answered);
}

// A network camera's multipart answer need not look like the simulated one's: a preamble, a
// quoted boundary, bare line feeds, depth before the image.
class HandWrittenServer {
 public:
  HandWrittenServer(std::string content_type, std::string body) {
    http_.Get("/", [content_type, body](const httplib::Request&, httplib::Response& response) {
      response.set_content(body, content_type);
    });
    port_ = http_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { http_.listen_after_bind(); });
    while (!http_.is_running()) std::this_thread::sleep_for(milliseconds(1));
  }
  ~HandWrittenServer() {
    http_.stop();
    thread_.join();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/"; }

 private:
  httplib::Server http_;
  int port_ = 0;
  std::thread thread_;
};

std::string text_of(const std::vector<std::uint8_t>& bytes) {
  return {bytes.begin(), bytes.end()};
}

TEST(SnapshotCamera, MultipartFromOtherCamerasIsUnderstood) {
  const std::string image = text_of(perception::encode_png(testing::picture(20, 10, 7)));
  const std::string depth = text_of(perception::encode_png(testing::depth_map(20, 10, 7)));
  const std::string body =
      "This is a preamble.\n--frame b\nContent-Disposition: form-data; name=\"depth\"\n"
      "Content-Type: image/png\n\n" +
      depth +
      "\n--frame b\nContent-Type: image/png\n"
      "Content-Disposition: form-data; name=image\n\n" +
      image + "\n--frame b--\nepilogue";
  {
    HandWrittenServer server("multipart/form-data; boundary=\"frame b\"", body);
    HttpCamera camera(server.url(), quick());
    const Frame frame = camera.capture();
    EXPECT_EQ(frame.colour.bgr, testing::picture(20, 10, 7).bgr);
    ASSERT_TRUE(frame.depth.has_value());
    EXPECT_EQ(frame.depth->depth, testing::depth_map(20, 10, 7).depth);
  }
  {
    HandWrittenServer server("multipart/mixed; boundary=x",
                             "--x\r\nContent-Type: image/png\r\n\r\n" + image + "\r\n--x--\r\n");
    HttpCamera camera(server.url(), quick());
    EXPECT_TRUE(mentions(fails_within([&] { camera.capture(); }, Reason::bad_frame, milliseconds(2000)),
                         "no part named \"image\""));
  }
  {
    HandWrittenServer server("multipart/mixed; boundary=x",
                             "--x\r\nContent-Disposition: inline; name=image\r\n\r\n" + image);
    HttpCamera camera(server.url(), quick());
    EXPECT_TRUE(
        mentions(fails_within([&] { camera.capture(); }, Reason::bad_frame, milliseconds(2000)), "closing boundary"));
  }
  {
    HandWrittenServer server("text/html", "<html>login required</html>");
    HttpCamera camera(server.url(), quick());
    fails_within([&] { camera.capture(); }, Reason::bad_frame, milliseconds(2000));
  }
}

}  // namespace
}  // namespace pushmog
