// A live camera through OpenCV's VideoCapture: a V4L2 device (a USB or UVC camera, or a
// RealSense's colour stream through its V4L2 node) or, through FFmpeg, a stream such as a
// network camera's RTSP URL. Every device call has a timeout, so a missing, stalled or
// unplugged device ends in a CameraError rather than a hang.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "pushmog/drivers/camera/camera.hpp"

namespace pushmog::drivers::camera {

namespace detail {
class DeviceThread;
}

enum class VideoBackend { v4l2, ffmpeg };

struct VideoCaptureOptions {
  VideoBackend backend = VideoBackend::v4l2;
  std::chrono::milliseconds open_timeout{3000};
  std::chrono::milliseconds read_timeout{2000};
  // Asked of the device after opening; 0 keeps its own. A device may pick the nearest it has.
  int width = 0;
  int height = 0;
  double fps = 0.0;
};

class VideoCaptureCamera final : public Camera {
 public:
  // `device`: for V4L2 an index ("0" is /dev/video0) or a device path; for FFmpeg a file path
  // or URL. Opens it: throws CameraError(unavailable) when it cannot be opened, (timeout) when
  // opening does not end within open_timeout.
  explicit VideoCaptureCamera(std::string device, VideoCaptureOptions options = {});
  ~VideoCaptureCamera() override;
  VideoCaptureCamera(const VideoCaptureCamera&) = delete;
  VideoCaptureCamera& operator=(const VideoCaptureCamera&) = delete;

  // The device's next frame (colour only). A device that stops delivering is released and
  // reported unavailable; the next call opens it again, so an unplugged camera comes back when
  // it is plugged in. Throws CameraError(timeout) when a read (or that reopening) does not end
  // in time, (bad_frame) for an empty or unsupported picture (8-bit grey, BGR and BGRA are
  // taken).
  Frame capture() override;
  const std::string& source() const override { return source_; }

 private:
  struct Device;
  void open();

  std::string device_name_;
  VideoCaptureOptions options_;
  std::string source_;
  std::unique_ptr<detail::DeviceThread> thread_;
  std::shared_ptr<Device> device_;  // null while not open
  std::uint64_t next_sequence_ = 0;
};

}  // namespace pushmog::drivers::camera
