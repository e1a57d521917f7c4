// The published contract: api/openapi.yaml (OpenAPI 3.1), converted to JSON at build time and
// compiled in (library pushmog_openapi), so that the server serves the document it was built with.
#pragma once

#include <string_view>

namespace pushmog::api {

// The OpenAPI document as compact JSON (ASCII; data() is NUL-terminated). What
// GET /v1/openapi.json answers.
std::string_view openapi_json();

}  // namespace pushmog::api
