#include "pushmog/drivers/camera/file_camera.hpp"

#include <fstream>
#include <optional>
#include <span>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "frame_decoding.hpp"

namespace pushmog::drivers::camera {
namespace fs = std::filesystem;

namespace {

std::vector<std::uint8_t> read_file(const fs::path& path, const std::string& source) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw CameraError(CameraError::Reason::unavailable, source, path.string() + ": " + ec.message());
  if (size > kMaxEncodedFrameBytes) {
    throw CameraError(CameraError::Reason::bad_frame, source,
                      path.string() + " is " + std::to_string(size) + " bytes, over the frame limit of " +
                          std::to_string(kMaxEncodedFrameBytes));
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) {
    throw CameraError(CameraError::Reason::unavailable, source, path.string() + ": cannot be read");
  }
  return bytes;
}

}  // namespace

FileCamera::FileCamera(std::vector<FrameFiles> frames, std::string source, FileCameraOptions options)
    : frames_(std::move(frames)), source_(std::move(source)), options_(options) {
  if (frames_.empty()) throw std::invalid_argument("FileCamera " + source_ + ": no frames");
}

Frame FileCamera::capture() {
  if (next_file_ == frames_.size()) {
    if (!options_.loop) {
      throw CameraError(CameraError::Reason::exhausted, source_,
                        "all " + std::to_string(frames_.size()) + " frames were replayed");
    }
    next_file_ = 0;
  }
  const FrameFiles& files = frames_[next_file_++];
  const std::vector<std::uint8_t> colour = read_file(files.colour, source_);
  std::optional<std::vector<std::uint8_t>> depth;
  if (files.depth) depth = read_file(*files.depth, source_);
  std::optional<std::span<const std::uint8_t>> depth_bytes;
  if (depth) depth_bytes = *depth;
  return detail::stamp(detail::decode_frame(colour, depth_bytes, options_.limits, source_, files.colour.string()),
                       next_sequence_);
}

}  // namespace pushmog::drivers::camera
