// The path and query of a POST /v1/render.
#pragma once

#include <optional>
#include <string>

#include "pushmog/client/rendering.hpp"

namespace pushmog::client::detail {

// "/v1/render?format=...", with "&pixels_per_metre=..." when one is given. The range is the
// service's to check; throws std::invalid_argument for a pixels_per_metre that is not finite,
// which no query can carry as a number.
std::string render_target(RenderFormat format, std::optional<double> pixels_per_metre);

}  // namespace pushmog::client::detail
