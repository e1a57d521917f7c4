// A camera over the table, whatever delivers the pictures: image files, a V4L2 device or
// stream, an HTTP snapshot URL (the simulated cell's camera or a network camera). Frames come
// as perception's plain image types, ready for perception::perceive.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "pushmog/planner/perception.hpp"

namespace pushmog::drivers::camera {

struct Frame {
  perception::ColourImage colour;
  std::optional<perception::DepthImage> depth;  // aligned with colour, when the source has depth
  // Wall-clock time at which the frame was complete here, comparable with logs and other
  // processes (a source that cannot say when the sensor exposed it reports arrival).
  std::chrono::system_clock::time_point timestamp;
  // Counts the frames this camera delivered, from 0: a gap never happens, a repeat never does.
  std::uint64_t sequence = 0;
};

// `source` names the camera as configured (its URI, path or device), so that a log line says
// which one failed.
class CameraError : public std::runtime_error {
 public:
  enum class Reason {
    unavailable,  // not there or not answering: no device, no file, refused, HTTP error status
    timeout,      // there, but no frame within the configured time
    bad_frame,    // something arrived that is not a usable frame (corrupt, wrong format or size)
    exhausted,    // a recorded sequence has no more frames
  };
  CameraError(Reason reason, std::string source, const std::string& message);
  Reason reason() const { return reason_; }
  const std::string& source() const { return source_; }

 private:
  Reason reason_;
  std::string source_;
};

const char* to_string(CameraError::Reason reason);

// Encoded frames larger than this are refused unread: an uncompressed frame at perception's
// largest size (8192 x 8192 x 3) fits, a runaway stream does not fill memory.
inline constexpr std::size_t kMaxEncodedFrameBytes = std::size_t{256} << 20;

// A source of frames. Not thread-safe: one owner thread calls capture().
class Camera {
 public:
  virtual ~Camera() = default;
  // The next frame. Throws CameraError; after unavailable or timeout a later call may
  // succeed (the source is retried), after exhausted none does.
  virtual Frame capture() = 0;
  // The source as configured, as CameraError::source() names it.
  virtual const std::string& source() const = 0;
};

}  // namespace pushmog::drivers::camera
