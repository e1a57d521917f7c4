// Untrusted JSON text to a value, with the nesting depth capped during parsing.
#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

#include "pushmog/api/limits.hpp"

namespace pushmog::api {

// Throws MalformedJson (with the byte position) or NestingTooDeep.
nlohmann::json parse_json_text(std::string_view text, const Limits& limits = {});

}  // namespace pushmog::api
