#include "pushmog/drivers/camera/video_capture_camera.hpp"

#include <algorithm>
#include <cctype>
#include <exception>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "device_thread.hpp"
#include "frame_decoding.hpp"

namespace pushmog::drivers::camera {

struct VideoCaptureCamera::Device {
  cv::VideoCapture capture;
};

namespace {

bool is_index(const std::string& device) {
  return !device.empty() && device.size() <= 4 &&
         std::all_of(device.begin(), device.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string describe(const std::string& device, VideoBackend backend) {
  return (backend == VideoBackend::v4l2 ? "v4l2:" : "ffmpeg:") + device;
}

// What a device call left behind for the caller. Owned jointly with the job, so that a job
// that outlives its caller's wait writes into memory that still exists.
struct Outcome {
  bool ok = false;
  cv::Mat picture;
  std::string error;  // an exception OpenCV threw
};

void set_if(cv::VideoCapture& capture, int property, double value) {
  if (value > 0.0) capture.set(property, value);
}

perception::ColourImage to_colour_image(const cv::Mat& picture) {
  cv::Mat bgr;
  if (picture.type() == CV_8UC3) {
    bgr = picture;
  } else if (picture.type() == CV_8UC1) {
    cv::cvtColor(picture, bgr, cv::COLOR_GRAY2BGR);
  } else {
    cv::cvtColor(picture, bgr, cv::COLOR_BGRA2BGR);
  }
  perception::ColourImage image{bgr.cols, bgr.rows, std::vector<std::uint8_t>(bgr.total() * 3)};
  const std::size_t row_bytes = static_cast<std::size_t>(bgr.cols) * 3;
  for (int row = 0; row < bgr.rows; ++row) {
    std::copy_n(bgr.ptr<std::uint8_t>(row), row_bytes, image.bgr.data() + static_cast<std::size_t>(row) * row_bytes);
  }
  return image;
}

}  // namespace

VideoCaptureCamera::VideoCaptureCamera(std::string device, VideoCaptureOptions options)
    : device_name_(std::move(device)), options_(options), source_(describe(device_name_, options.backend)),
      thread_(std::make_unique<detail::DeviceThread>()) {
  open();
}

VideoCaptureCamera::~VideoCaptureCamera() = default;

void VideoCaptureCamera::open() {
  // A fresh device each time: one that a timed-out open still holds is never touched again.
  auto device = std::make_shared<Device>();
  auto outcome = std::make_shared<Outcome>();
  const int api = options_.backend == VideoBackend::v4l2 ? cv::CAP_V4L2 : cv::CAP_FFMPEG;
  // FFmpeg also bounds its own waits with these; V4L2 refuses parameters it does not know.
  std::vector<int> params;
  if (options_.backend == VideoBackend::ffmpeg) {
    params = {cv::CAP_PROP_OPEN_TIMEOUT_MSEC, static_cast<int>(options_.open_timeout.count()),
              cv::CAP_PROP_READ_TIMEOUT_MSEC, static_cast<int>(options_.read_timeout.count())};
  }
  const bool by_index = options_.backend == VideoBackend::v4l2 && is_index(device_name_);
  const VideoCaptureOptions& o = options_;
  auto job = [device, outcome, name = device_name_, api, params, by_index, o] {
    try {
      outcome->ok = by_index ? device->capture.open(std::stoi(name), api, params)
                             : device->capture.open(name, api, params);
      if (outcome->ok) {
        set_if(device->capture, cv::CAP_PROP_FRAME_WIDTH, o.width);
        set_if(device->capture, cv::CAP_PROP_FRAME_HEIGHT, o.height);
        set_if(device->capture, cv::CAP_PROP_FPS, o.fps);
      }
    } catch (const std::exception& e) {
      outcome->error = e.what();
    }
  };
  if (!thread_->run(std::move(job), options_.open_timeout)) {
    throw CameraError(CameraError::Reason::timeout, source_,
                      "opening did not end within " + std::to_string(options_.open_timeout.count()) + " ms");
  }
  if (!outcome->ok) {
    throw CameraError(CameraError::Reason::unavailable, source_,
                      outcome->error.empty() ? "cannot be opened (no such device, or busy)"
                                             : "cannot be opened: " + outcome->error);
  }
  device_ = std::move(device);
}

Frame VideoCaptureCamera::capture() {
  if (!device_) open();
  auto outcome = std::make_shared<Outcome>();
  auto job = [device = device_, outcome] {
    try {
      outcome->ok = device->capture.read(outcome->picture);
    } catch (const std::exception& e) {
      outcome->error = e.what();
    }
  };
  if (!thread_->run(std::move(job), options_.read_timeout)) {
    throw CameraError(CameraError::Reason::timeout, source_,
                      "no frame within " + std::to_string(options_.read_timeout.count()) + " ms");
  }
  if (!outcome->ok) {
    device_.reset();
    throw CameraError(CameraError::Reason::unavailable, source_,
                      outcome->error.empty() ? "the device delivered no frame (unplugged or stream ended)"
                                             : "reading failed: " + outcome->error);
  }
  const cv::Mat& picture = outcome->picture;
  if (picture.empty() || picture.depth() != CV_8U ||
      (picture.channels() != 1 && picture.channels() != 3 && picture.channels() != 4)) {
    throw CameraError(CameraError::Reason::bad_frame, source_,
                      "unsupported picture (" + std::to_string(picture.cols) + "x" + std::to_string(picture.rows) +
                          ", OpenCV type " + std::to_string(picture.type()) + ")");
  }
  Frame frame;
  frame.colour = to_colour_image(picture);
  return detail::stamp(std::move(frame), next_sequence_);
}

}  // namespace pushmog::drivers::camera
