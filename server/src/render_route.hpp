// POST /v1/render as functions from the query and body to a picture, independent of HTTP: they
// throw BadQueryParameter, the api's request errors, the planner's errors and DeadlineExceeded,
// which the server maps to problem answers.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "planning_routes.hpp"
#include "pushmog/api/limits.hpp"

namespace pushmog::server {

enum class RenderFormat { svg, png };

struct RenderQuery {
  RenderFormat format = RenderFormat::svg;
  double pixels_per_metre = 1000.0;
};

// `format` and `pixels_per_metre` as the query gives them (nullopt when absent); without a
// format, an Accept header that ranks image/png above image/svg+xml asks for PNG.
RenderQuery parse_render_query(const std::optional<std::string>& format,
                               const std::optional<std::string>& pixels_per_metre, std::string_view accept);

struct Picture {
  std::string bytes;
  std::string content_type;
};

// The scene's plan (made here when the body has none) drawn as the query asks, under the
// body's deadline_ms like POST /v1/plan.
Picture answer_render(std::string_view body, const RenderQuery& query, const api::Limits& limits, Received received);

}  // namespace pushmog::server
