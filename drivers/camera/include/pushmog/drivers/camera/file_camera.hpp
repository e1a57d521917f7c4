// A recorded camera: frames replayed from image files (one, a directory or a numbered pattern,
// see frame_files.hpp), for tests, CI and re-running a cell session offline.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pushmog/drivers/camera/camera.hpp"
#include "pushmog/drivers/camera/frame_files.hpp"

namespace pushmog::drivers::camera {

struct FileCameraOptions {
  bool loop = false;  // start again after the last frame instead of reporting exhausted
  perception::ImageLimits limits;
};

class FileCamera final : public Camera {
 public:
  // Throws std::invalid_argument for an empty list. Files are read at capture, so a
  // recording can be replaced between runs without reopening.
  FileCamera(std::vector<FrameFiles> frames, std::string source, FileCameraOptions options = {});

  // The next file's frame. Every call consumes one file, so a bad file is reported once
  // (bad_frame; unavailable when it has gone) and the replay moves on. Throws
  // CameraError(exhausted) after the last frame unless looping.
  Frame capture() override;
  const std::string& source() const override { return source_; }
  std::size_t size() const { return frames_.size(); }

 private:
  std::vector<FrameFiles> frames_;
  std::string source_;
  FileCameraOptions options_;
  std::size_t next_file_ = 0;
  std::uint64_t next_sequence_ = 0;
};

}  // namespace pushmog::drivers::camera
