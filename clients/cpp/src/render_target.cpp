#include "render_target.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace pushmog::client {

std::string_view format_name(RenderFormat format) { return format == RenderFormat::png ? "png" : "svg"; }

std::string_view media_type(RenderFormat format) {
  return format == RenderFormat::png ? "image/png" : "image/svg+xml";
}

namespace detail {

std::string render_target(RenderFormat format, std::optional<double> pixels_per_metre) {
  std::string target = "/v1/render?format=" + std::string(format_name(format));
  if (!pixels_per_metre) return target;
  if (!std::isfinite(*pixels_per_metre)) throw std::invalid_argument("pixels_per_metre must be a finite number");
  char text[32];
  // The shortest text that reads back as the same double. An exponent's '+' would be read as a
  // space in a query: cpp-httplib escapes it as it sends the path (the tests check it arrives).
  const auto written = std::to_chars(text, text + sizeof text, *pixels_per_metre);
  target += "&pixels_per_metre=";
  target.append(text, written.ptr);
  return target;
}

}  // namespace detail
}  // namespace pushmog::client
