// The bodies a call sends: JSON with the client's deadline filled in, and an image request's
// multipart/form-data parts.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "pushmog/client/image_input.hpp"

namespace pushmog::client::detail {

// The body's text, with `deadline_ms` added when a deadline is given and the body (an object)
// has none of its own.
std::string json_body_text(const nlohmann::json& body, std::optional<std::chrono::milliseconds> deadline);

// The text of a POST /v1/render's body: as json_body_text, but for an image's plan answer (with
// `perceived_scene` beside `steps`) the deadline goes into the perceived scene, which is where
// the service reads it: the answer's own fields are the plan's.
std::string render_body_text(const nlohmann::json& body, std::optional<std::chrono::milliseconds> deadline);

// The parts `image`, then `depth` and `request` when there are any (a `request` part is sent
// for a deadline alone).
httplib::MultipartFormDataItems image_parts(const ImageInput& input, std::optional<std::chrono::milliseconds> deadline);

}  // namespace pushmog::client::detail
