// A camera behind an HTTP snapshot URL: the simulated cell's camera, or a network camera's
// still-image URL. Each capture is one GET; the answer is a PNG or JPEG image, or a multipart
// body whose part named "image" is the colour image and part named "depth" (a 16-bit PNG) the
// depth image taken with it.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "pushmog/drivers/camera/camera.hpp"

namespace httplib {
class Client;
}

namespace pushmog::drivers::camera {

struct HttpCameraOptions {
  std::chrono::milliseconds connect_timeout{1000};
  // The longest wait for data, for the answer's headers and for each piece of its body.
  std::chrono::milliseconds read_timeout{3000};
  perception::ImageLimits limits;
};

class HttpCamera final : public Camera {
 public:
  // `url` is http://host[:port]/path[?query] (or https://). A fragment (#...) is never sent.
  // Throws std::invalid_argument for another form. Nothing is connected before capture().
  explicit HttpCamera(std::string url, HttpCameraOptions options = {});
  ~HttpCamera() override;
  HttpCamera(const HttpCamera&) = delete;
  HttpCamera& operator=(const HttpCamera&) = delete;

  // Throws CameraError: unavailable when the server cannot be reached, closes the connection
  // early or answers another status than 200 (the status and the start of the body are in the
  // message); timeout when connecting or waiting for data takes longer than configured;
  // bad_frame when the body is not an image, a well-formed multipart body with an "image" part,
  // or is larger than kMaxEncodedFrameBytes.
  Frame capture() override;
  const std::string& source() const override { return url_; }

 private:
  std::string url_;
  std::string path_;
  HttpCameraOptions options_;
  std::unique_ptr<httplib::Client> client_;
  std::uint64_t next_sequence_ = 0;
};

}  // namespace pushmog::drivers::camera
