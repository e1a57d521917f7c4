#include "pushmog/drivers/camera/camera_uri.hpp"

#include <charconv>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pushmog/drivers/camera/file_camera.hpp"
#include "pushmog/drivers/camera/frame_files.hpp"
#include "pushmog/drivers/camera/http_camera.hpp"
#include "pushmog/drivers/camera/video_capture_camera.hpp"

namespace pushmog::drivers::camera {

namespace {

// The options of one URI; each is taken once, and any left over is an error, so that a typo
// in a configuration file is reported rather than ignored.
class Options {
 public:
  Options(std::string_view uri, std::string_view text) : uri_(uri) {
    while (!text.empty()) {
      const std::size_t amp = text.find('&');
      const std::string_view item = text.substr(0, amp);
      text = amp == std::string_view::npos ? std::string_view() : text.substr(amp + 1);
      const std::size_t equals = item.find('=');
      if (equals == std::string_view::npos || equals == 0) fail("option '" + std::string(item) + "' is not key=value");
      if (!values_.emplace(std::string(item.substr(0, equals)), std::string(item.substr(equals + 1))).second) {
        fail("option '" + std::string(item.substr(0, equals)) + "' is given twice");
      }
    }
  }

  std::optional<std::string> text(const std::string& key) {
    const auto it = values_.find(key);
    if (it == values_.end()) return std::nullopt;
    std::string value = std::move(it->second);
    values_.erase(it);
    return value;
  }

  bool flag(const std::string& key) {
    const std::optional<std::string> value = text(key);
    if (!value || *value == "false" || *value == "0") return false;
    if (*value == "true" || *value == "1") return true;
    fail("option " + key + "=" + *value + " is not true or false");
  }

  template <typename Number>
  std::optional<Number> number(const std::string& key) {
    const std::optional<std::string> value = text(key);
    if (!value) return std::nullopt;
    Number parsed{};
    const auto [end, ec] = std::from_chars(value->data(), value->data() + value->size(), parsed);
    if (ec != std::errc() || end != value->data() + value->size() || parsed < Number{}) {
      fail("option " + key + "=" + *value + " is not a non-negative number");
    }
    return parsed;
  }

  std::chrono::milliseconds millis(const std::string& key, std::chrono::milliseconds fallback) {
    const std::optional<long> value = number<long>(key);
    return value ? std::chrono::milliseconds(*value) : fallback;
  }

  // Call after taking every option the scheme knows.
  void finish() const {
    if (!values_.empty()) fail("unknown option '" + values_.begin()->first + "'");
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw std::invalid_argument("camera '" + std::string(uri_) + "': " + message);
  }

 private:
  std::string_view uri_;
  std::map<std::string, std::string> values_;
};

std::unique_ptr<Camera> open_local(std::string_view uri, std::string_view scheme, std::string_view rest) {
  const std::size_t question = rest.find('?');
  const std::string target(rest.substr(0, question));
  Options options(uri, question == std::string_view::npos ? std::string_view() : rest.substr(question + 1));
  if (target.empty()) options.fail("names no " + std::string(scheme == "v4l2" ? "device" : "file"));
  if (scheme == "v4l2") {
    VideoCaptureOptions video;
    video.width = options.number<int>("width").value_or(0);
    video.height = options.number<int>("height").value_or(0);
    video.fps = options.number<double>("fps").value_or(0.0);
    video.open_timeout = options.millis("open_timeout_ms", video.open_timeout);
    video.read_timeout = options.millis("read_timeout_ms", video.read_timeout);
    options.finish();
    return std::make_unique<VideoCaptureCamera>(target, video);
  }
  const std::optional<std::string> depth = options.text("depth");
  FileCameraOptions file;
  file.loop = options.flag("loop");
  const int start = scheme == "pattern" ? options.number<int>("start").value_or(0) : 0;
  options.finish();
  std::vector<FrameFiles> frames;
  if (scheme == "file") {
    frames.push_back({target, depth ? std::optional<std::filesystem::path>(*depth) : std::nullopt});
  } else if (scheme == "dir") {
    frames = frames_in_directory(target, depth ? std::optional<std::filesystem::path>(*depth) : std::nullopt);
  } else {
    frames = frames_of_pattern(target, depth, start);
  }
  return std::make_unique<FileCamera>(std::move(frames), std::string(uri), file);
}

std::unique_ptr<Camera> open_remote(std::string_view uri, std::string_view scheme, std::string_view rest) {
  const std::size_t hash = uri.find('#');
  const std::string url(scheme == "ffmpeg" ? rest.substr(0, rest.find('#')) : uri.substr(0, hash));
  Options options(uri, hash == std::string_view::npos ? std::string_view() : uri.substr(hash + 1));
  if (scheme == "ffmpeg") {
    VideoCaptureOptions video;
    video.backend = VideoBackend::ffmpeg;
    video.open_timeout = options.millis("open_timeout_ms", video.open_timeout);
    video.read_timeout = options.millis("read_timeout_ms", video.read_timeout);
    if (url.empty()) options.fail("names no stream");
    options.finish();
    return std::make_unique<VideoCaptureCamera>(url, video);
  }
  HttpCameraOptions http;
  http.connect_timeout = options.millis("connect_timeout_ms", http.connect_timeout);
  http.read_timeout = options.millis("read_timeout_ms", http.read_timeout);
  options.finish();
  return std::make_unique<HttpCamera>(url, http);
}

}  // namespace

std::unique_ptr<Camera> open_camera(std::string_view uri) {
  const std::size_t colon = uri.find(':');
  const std::string_view scheme = uri.substr(0, colon);
  const std::string_view rest = colon == std::string_view::npos ? std::string_view() : uri.substr(colon + 1);
  if (scheme == "file" || scheme == "dir" || scheme == "pattern" || scheme == "v4l2") {
    return open_local(uri, scheme, rest);
  }
  if (scheme == "ffmpeg" || scheme == "http" || scheme == "https") return open_remote(uri, scheme, rest);
  throw std::invalid_argument("camera '" + std::string(uri) +
                              "': unknown scheme (file:, dir:, pattern:, v4l2:, ffmpeg:, http://, https://)");
}

}  // namespace pushmog::drivers::camera
