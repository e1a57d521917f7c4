#include "pushmog/drivers/camera/http_camera.hpp"

#include <optional>
#include <span>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include <httplib.h>

#include "frame_decoding.hpp"
#include "multipart.hpp"

namespace pushmog::drivers::camera {

namespace {

using Clock = std::chrono::steady_clock;

std::span<const std::uint8_t> bytes_of(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

// What a body looks like in an error message: its start, printable characters only.
std::string excerpt(const std::string& body) {
  std::string out;
  for (char c : body.substr(0, 200)) out.push_back(c >= 0x20 && c < 0x7f ? c : ' ');
  return out;
}

}  // namespace

HttpCamera::HttpCamera(std::string url, HttpCameraOptions options) : url_(std::move(url)), options_(options) {
  const std::size_t scheme_end = url_.find("://");
  const std::string scheme = url_.substr(0, scheme_end);
  if (scheme_end == std::string::npos || (scheme != "http" && scheme != "https")) {
    throw std::invalid_argument("camera URL '" + url_ + "' is not http:// or https://");
  }
  const std::size_t path_start = url_.find('/', scheme_end + 3);
  const std::string origin = url_.substr(0, path_start);
  if (origin.size() == scheme_end + 3) throw std::invalid_argument("camera URL '" + url_ + "' has no host");
  path_ = path_start == std::string::npos ? "/" : url_.substr(path_start, url_.find('#') - path_start);
  client_ = std::make_unique<httplib::Client>(origin);
  client_->set_connection_timeout(options_.connect_timeout);
  client_->set_read_timeout(options_.read_timeout);
  client_->set_write_timeout(options_.read_timeout);
  client_->set_tcp_nodelay(true);  // a snapshot request is small: without it Nagle delays it
  client_->set_keep_alive(true);
}

HttpCamera::~HttpCamera() = default;

Frame HttpCamera::capture() {
  Clock::time_point last_data = Clock::now();
  bool too_large = false;
  httplib::Result result = client_->Get(path_, [&](std::uint64_t received, std::uint64_t total) {
    last_data = Clock::now();
    too_large = received > kMaxEncodedFrameBytes || total > kMaxEncodedFrameBytes;
    return !too_large;
  });
  if (!result) {
    const httplib::Error error = result.error();
    if (too_large) {
      throw CameraError(CameraError::Reason::bad_frame, url_,
                        "the answer is larger than " + std::to_string(kMaxEncodedFrameBytes) + " bytes");
    }
    if (error == httplib::Error::ConnectionTimeout) {
      throw CameraError(CameraError::Reason::timeout, url_,
                        "no connection within " + std::to_string(options_.connect_timeout.count()) + " ms");
    }
    // httplib reports a read that timed out and a connection closed early alike, as Read:
    // only the silence before it tells them apart.
    if (error == httplib::Error::Read && Clock::now() - last_data >= options_.read_timeout) {
      throw CameraError(CameraError::Reason::timeout, url_,
                        "no data for " + std::to_string(options_.read_timeout.count()) + " ms");
    }
    throw CameraError(CameraError::Reason::unavailable, url_, "request failed: " + httplib::to_string(error));
  }
  const httplib::Response& response = *result;
  if (response.status != 200) {
    throw CameraError(CameraError::Reason::unavailable, url_,
                      "HTTP " + std::to_string(response.status) + ": " + excerpt(response.body));
  }
  const std::optional<std::string> boundary = detail::multipart_boundary(response.get_header_value("Content-Type"));
  if (!boundary) {
    return detail::stamp(detail::decode_frame(bytes_of(response.body), std::nullopt, options_.limits, url_, path_),
                         next_sequence_);
  }
  std::vector<detail::BodyPart> parts;
  try {
    parts = detail::split_multipart(response.body, *boundary);
  } catch (const std::invalid_argument& e) {
    throw CameraError(CameraError::Reason::bad_frame, url_, e.what());
  }
  std::optional<std::span<const std::uint8_t>> colour;
  std::optional<std::span<const std::uint8_t>> depth;
  for (const detail::BodyPart& part : parts) {
    if (part.name == "image") colour = bytes_of(part.body);
    if (part.name == "depth") depth = bytes_of(part.body);
  }
  if (!colour) {
    throw CameraError(CameraError::Reason::bad_frame, url_,
                      "the multipart answer has no part named \"image\" (" + std::to_string(parts.size()) + " parts)");
  }
  return detail::stamp(detail::decode_frame(*colour, depth, options_.limits, url_, path_), next_sequence_);
}

}  // namespace pushmog::drivers::camera
