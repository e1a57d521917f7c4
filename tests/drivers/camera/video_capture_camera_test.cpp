// Live cameras through VideoCapture. This machine has no camera: a missing device must be
// reported at once. A stream that stalls or never opens is made from a FIFO read through
// FFmpeg, whose reads block in the kernel where no timeout of OpenCV's reaches: the camera's
// own timeouts must end them, and the camera must be destructible while one is stuck.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "camera_test_support.hpp"
#include "pushmog/drivers/camera/video_capture_camera.hpp"

namespace pushmog {
namespace {

using drivers::camera::CameraError;
using drivers::camera::VideoBackend;
using drivers::camera::VideoCaptureCamera;
using drivers::camera::VideoCaptureOptions;
using Reason = CameraError::Reason;
using testing::camera_error;
using testing::TempDir;
using Clock = std::chrono::steady_clock;

TEST(VideoCaptureCamera, MissingDeviceIsUnavailableAtOnce) {
  for (const std::string device : {"97", "/dev/video97", "/dev/pushmog-no-such-camera"}) {
    const auto started = Clock::now();
    const CameraError error = camera_error([&] { VideoCaptureCamera camera(device); });
    EXPECT_EQ(error.reason(), Reason::unavailable) << device << ": " << error.what();
    EXPECT_EQ(error.source(), "v4l2:" + device);
    EXPECT_LT(Clock::now() - started, std::chrono::seconds(2)) << device;
  }
}

// A FIFO with a writer the test controls. Opening the read end blocks until a writer comes, and
// reading blocks while the writer stays silent: a camera that hangs, on demand.
class Fifo {
 public:
  explicit Fifo(std::string path) : path_(std::move(path)) { EXPECT_EQ(::mkfifo(path_.c_str(), 0600), 0); }
  ~Fifo() {
    close_writer();
    release_reader();
  }
  const std::string& path() const { return path_; }

  // Blocks until a reader has the FIFO open.
  void open_writer() { writer_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC); }
  void write(const std::string& bytes) const {
    for (std::size_t at = 0; at < bytes.size();) {
      const ssize_t n = ::write(writer_, bytes.data() + at, bytes.size() - at);
      ASSERT_GT(n, 0);
      at += static_cast<std::size_t>(n);
    }
  }
  void close_writer() {
    if (writer_ >= 0) ::close(writer_);
    writer_ = -1;
  }
  // A reader stuck in open() (a camera that timed out opening) is let go: a writer comes and
  // leaves at once, the reader sees the end of the stream and its open fails.
  void release_reader() const {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) ::close(fd);
  }

 private:
  std::string path_;
  int writer_ = -1;
};

// Raw 16x16 video: enough frames that FFmpeg's probing while opening is satisfied without
// waiting for more.
std::string y4m_stream(int frames) {
  std::string stream = "YUV4MPEG2 W16 H16 F30:1 Ip A1:1 C420jpeg\n";
  for (int i = 0; i < frames; ++i) stream += "FRAME\n" + std::string(16 * 16 * 3 / 2, static_cast<char>(60 + i % 100));
  return stream;
}

TEST(VideoCaptureCamera, StalledStreamTimesOutAndEndedStreamIsUnavailable) {
  TempDir dir;
  Fifo fifo((dir / "stream.y4m").string());
  std::thread producer([&] {
    fifo.open_writer();
    fifo.write(y4m_stream(300));
  });
  VideoCaptureOptions options;
  options.backend = VideoBackend::ffmpeg;
  options.open_timeout = std::chrono::milliseconds(5000);
  options.read_timeout = std::chrono::milliseconds(300);
  VideoCaptureCamera camera(fifo.path(), options);
  producer.join();

  // Every frame written is delivered, then the silent writer stalls the next read.
  int delivered = 0;
  CameraError stalled(Reason::unavailable, "none", "none");
  for (; delivered < 400; ++delivered) {
    try {
      const auto frame = camera.capture();
      ASSERT_EQ(frame.colour.width, 16);
      ASSERT_EQ(frame.sequence, static_cast<std::uint64_t>(delivered));
    } catch (const CameraError& e) {
      stalled = e;
      break;
    }
  }
  EXPECT_GE(delivered, 250);
  EXPECT_EQ(stalled.reason(), Reason::timeout) << stalled.what();

  // The writer leaves: the stuck read ends, and the next one finds the stream over.
  fifo.close_writer();
  const auto started = Clock::now();
  const CameraError ended = camera_error([&] { camera.capture(); });
  EXPECT_EQ(ended.reason(), Reason::unavailable) << ended.what();
  EXPECT_LT(Clock::now() - started, std::chrono::seconds(2));
}

TEST(VideoCaptureCamera, OpenThatNeverEndsTimesOutAndDestructionDoesNotHang) {
  TempDir dir;
  Fifo fifo((dir / "never.y4m").string());  // no writer ever comes
  VideoCaptureOptions options;
  options.backend = VideoBackend::ffmpeg;
  options.open_timeout = std::chrono::milliseconds(300);
  const auto started = Clock::now();
  const CameraError error = camera_error([&] { VideoCaptureCamera camera(fifo.path(), options); });
  EXPECT_EQ(error.reason(), Reason::timeout) << error.what();
  EXPECT_EQ(error.source(), "ffmpeg:" + fifo.path());
  // The open timeout, then at most the shutdown grace for the stuck thread.
  EXPECT_LT(Clock::now() - started, std::chrono::seconds(2));
  fifo.release_reader();
  // The released thread ends on its own; give it the moment it needs before the test's files go.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
}

}  // namespace
}  // namespace pushmog
