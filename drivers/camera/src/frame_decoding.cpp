#include "frame_decoding.hpp"

#include <chrono>
#include <utility>

namespace pushmog::drivers::camera::detail {

Frame decode_frame(std::span<const std::uint8_t> colour, std::optional<std::span<const std::uint8_t>> depth,
                   const perception::ImageLimits& limits, const std::string& source, const std::string& what) {
  Frame frame;
  try {
    frame.colour = perception::decode_colour_image(colour, limits);
    if (depth) frame.depth = perception::decode_depth_image(*depth, limits);
  } catch (const perception::PerceptionError& e) {
    throw CameraError(CameraError::Reason::bad_frame, source, what + ": " + e.part() + ": " + e.what());
  }
  if (frame.depth && (frame.depth->width != frame.colour.width || frame.depth->height != frame.colour.height)) {
    throw CameraError(CameraError::Reason::bad_frame, source,
                      what + ": depth is " + std::to_string(frame.depth->width) + "x" +
                          std::to_string(frame.depth->height) + ", colour " + std::to_string(frame.colour.width) + "x" +
                          std::to_string(frame.colour.height) + ": they must be aligned");
  }
  return frame;
}

Frame stamp(Frame frame, std::uint64_t& next_sequence) {
  frame.timestamp = std::chrono::system_clock::now();
  frame.sequence = next_sequence++;
  return frame;
}

}  // namespace pushmog::drivers::camera::detail
