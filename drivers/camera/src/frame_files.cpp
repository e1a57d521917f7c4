#include "pushmog/drivers/camera/frame_files.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>
#include <system_error>

#include "pushmog/drivers/camera/camera.hpp"

namespace pushmog::drivers::camera {
namespace fs = std::filesystem;

namespace {

bool is_image(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

bool is_file(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// A pattern split around its one conversion. The numbering is formatted here rather than by
// snprintf, so that a pattern from a configuration file can never be a format-string attack.
struct Numbering {
  std::string prefix;
  std::string suffix;
  std::size_t width = 0;
  bool zero_pad = false;

  std::string name(int index) const {
    std::string digits = std::to_string(index);
    if (digits.size() < width) digits.insert(0, width - digits.size(), zero_pad ? '0' : ' ');
    return prefix + digits + suffix;
  }
};

Numbering parse_numbering(std::string_view pattern) {
  Numbering numbering;
  std::string* part = &numbering.prefix;
  bool converted = false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      part->push_back(pattern[i]);
      continue;
    }
    std::size_t j = i + 1;
    if (j < pattern.size() && pattern[j] == '%') {
      part->push_back('%');
      i = j;
      continue;
    }
    if (converted) throw std::invalid_argument("pattern '" + std::string(pattern) + "' has more than one conversion");
    if (j < pattern.size() && pattern[j] == '0') {
      numbering.zero_pad = true;
      ++j;
    }
    std::size_t width_digits = 0;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) && width_digits < 2) {
      numbering.width = numbering.width * 10 + static_cast<std::size_t>(pattern[j] - '0');
      ++j;
      ++width_digits;
    }
    if (j >= pattern.size() || pattern[j] != 'd') {
      throw std::invalid_argument("pattern '" + std::string(pattern) +
                                  "': only %d, %<width>d and %0<width>d conversions are allowed");
    }
    converted = true;
    part = &numbering.suffix;
    i = j;
  }
  if (!converted) throw std::invalid_argument("pattern '" + std::string(pattern) + "' has no %d conversion");
  return numbering;
}

CameraError missing(const fs::path& path, const std::string& what) {
  return CameraError(CameraError::Reason::unavailable, path.string(), what);
}

}  // namespace

std::vector<FrameFiles> frames_in_directory(const fs::path& directory, const std::optional<fs::path>& depth_directory) {
  std::vector<fs::path> images;
  std::error_code ec;
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    if (is_image(it->path()) && is_file(it->path())) images.push_back(it->path());
  }
  if (ec) throw missing(directory, "cannot list the directory: " + ec.message());
  if (images.empty()) throw missing(directory, "no .png, .jpg or .jpeg image in the directory");
  std::sort(images.begin(), images.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });
  std::vector<FrameFiles> frames;
  frames.reserve(images.size());
  for (fs::path& image : images) {
    FrameFiles frame{std::move(image), std::nullopt};
    if (depth_directory) {
      fs::path depth = *depth_directory / frame.colour.filename();
      if (!is_file(depth)) throw missing(depth, "no depth image for " + frame.colour.string());
      frame.depth = std::move(depth);
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

std::vector<FrameFiles> frames_of_pattern(std::string_view pattern, std::optional<std::string_view> depth_pattern,
                                          int start) {
  if (start < 0) throw std::invalid_argument("pattern start " + std::to_string(start) + " is negative");
  const Numbering colour = parse_numbering(pattern);
  const std::optional<Numbering> depth =
      depth_pattern ? std::optional<Numbering>(parse_numbering(*depth_pattern)) : std::nullopt;
  std::vector<FrameFiles> frames;
  for (int index = start; is_file(colour.name(index)); ++index) {
    FrameFiles frame{colour.name(index), std::nullopt};
    if (depth) {
      fs::path depth_file = depth->name(index);
      if (!is_file(depth_file)) throw missing(depth_file, "no depth image for " + frame.colour.string());
      frame.depth = std::move(depth_file);
    }
    frames.push_back(std::move(frame));
  }
  if (frames.empty()) throw missing(colour.name(start), "the pattern's first file does not exist");
  return frames;
}

}  // namespace pushmog::drivers::camera
