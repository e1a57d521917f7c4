#include "pushmog/drivers/camera/camera.hpp"

#include <utility>

namespace pushmog::drivers::camera {

CameraError::CameraError(Reason reason, std::string source, const std::string& message)
    : std::runtime_error(source + ": " + to_string(reason) + ": " + message), reason_(reason),
      source_(std::move(source)) {}

const char* to_string(CameraError::Reason reason) {
  switch (reason) {
    case CameraError::Reason::unavailable: return "unavailable";
    case CameraError::Reason::timeout: return "timeout";
    case CameraError::Reason::bad_frame: return "bad frame";
    case CameraError::Reason::exhausted: return "exhausted";
  }
  return "unknown";
}

}  // namespace pushmog::drivers::camera
