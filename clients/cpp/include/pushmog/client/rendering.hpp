// A drawing of a plan, as POST /v1/render answers it: SVG or PNG.
#pragma once

#include <string>
#include <string_view>

namespace pushmog::client {

enum class RenderFormat { svg, png };

// The query value that asks for the format: "svg", "png".
std::string_view format_name(RenderFormat format);
// The media type of its drawing: "image/svg+xml", "image/png".
std::string_view media_type(RenderFormat format);

struct Rendering {
  // The answer's Content-Type as sent, parameters included ("image/svg+xml; charset=utf-8").
  std::string content_type;
  // The SVG's UTF-8 text, or the PNG's bytes.
  std::string bytes;
};

}  // namespace pushmog::client
