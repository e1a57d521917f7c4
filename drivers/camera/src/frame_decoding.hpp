// Encoded images (file contents, HTTP bodies) to a frame, with perception's decoding errors
// turned into the camera's: what a camera delivers is judged as a frame, not as a request.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "pushmog/drivers/camera/camera.hpp"

namespace pushmog::drivers::camera::detail {

// Throws CameraError(bad_frame) for bytes that do not decode, and for a depth image of
// another size than the colour image; `what` (a file name, a URL) starts its message.
Frame decode_frame(std::span<const std::uint8_t> colour, std::optional<std::span<const std::uint8_t>> depth,
                   const perception::ImageLimits& limits, const std::string& source, const std::string& what);

// Gives a finished frame its timestamp (now) and the next sequence number.
Frame stamp(Frame frame, std::uint64_t& next_sequence);

}  // namespace pushmog::drivers::camera::detail
