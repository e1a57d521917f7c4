// An answer of the service to what the caller gets: the body of a 2xx (JSON, or a drawing), or
// the exception that says why there is none.
#pragma once

#include <chrono>
#include <optional>
#include <string_view>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "pushmog/client/rendering.hpp"

namespace pushmog::client::detail {

// Retry-After as delay-seconds; absent when empty, an HTTP date, or not a number of seconds.
std::optional<std::chrono::seconds> parse_retry_after(std::string_view value);

// The body of a 2xx answer, which must be application/json. Throws ProblemError for any other
// status with an application/problem+json object body, UnexpectedResponse otherwise.
nlohmann::json json_answer(const httplib::Response& response);

// A 2xx answer, which must be of `media_type` (its parameters aside), as a Rendering. Throws as
// json_answer does for any other status.
Rendering rendering_answer(httplib::Response&& response, std::string_view media_type);

}  // namespace pushmog::client::detail
