#include "response.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <string>

#include "pushmog/client/errors.hpp"

namespace pushmog::client::detail {
namespace {

// Answers of the service nest a few levels; copying or dumping a deeply nested value recurses,
// so a hostile or broken peer is refused while parsing.
constexpr int kMaxDepth = 64;
// A day: anything longer is no delay to wait for, and the cap applies anyway.
constexpr long long kMaxRetryAfterSeconds = 86400;

struct TooDeep {};

// The media type without parameters, in lower case.
std::string media_type_of(std::string_view content_type) {
  std::string type(content_type.substr(0, content_type.find(';')));
  type.erase(std::remove_if(type.begin(), type.end(), [](unsigned char c) { return std::isspace(c); }), type.end());
  std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::tolower(c); });
  return type;
}

std::optional<nlohmann::json> parse_capped(const std::string& text) {
  try {
    return nlohmann::json::parse(text, [](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
      if (depth > kMaxDepth) throw TooDeep{};
      return true;
    });
  } catch (const nlohmann::json::parse_error&) {
    return std::nullopt;
  } catch (const TooDeep&) {
    return std::nullopt;
  }
}

bool succeeded(const httplib::Response& response) { return response.status >= 200 && response.status < 300; }

nlohmann::json json_body(const httplib::Response& response, const std::string& content_type) {
  std::optional<nlohmann::json> body = parse_capped(response.body);
  if (!body) throw UnexpectedResponse(response.status, content_type, response.body, "the body is not JSON");
  return std::move(*body);
}

// A non-2xx answer: the ProblemError its problem body says, else UnexpectedResponse.
[[noreturn]] void throw_failure(const httplib::Response& response) {
  const std::string content_type = response.get_header_value("Content-Type");
  if (media_type_of(content_type) != "application/problem+json") {
    throw UnexpectedResponse(response.status, content_type, response.body, "an error answer without a problem body");
  }
  nlohmann::json body = json_body(response, content_type);
  if (!body.is_object()) {
    throw UnexpectedResponse(response.status, content_type, response.body, "the problem body is not a JSON object");
  }
  throw ProblemError(response.status, std::move(body), parse_retry_after(response.get_header_value("Retry-After")));
}

}  // namespace

std::optional<std::chrono::seconds> parse_retry_after(std::string_view value) {
  while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
  while (!value.empty() && value.back() == ' ') value.remove_suffix(1);
  long long seconds = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), seconds);
  if (value.empty() || error == std::errc::invalid_argument || end != value.data() + value.size() || seconds < 0) {
    return std::nullopt;
  }
  if (error == std::errc::result_out_of_range) seconds = kMaxRetryAfterSeconds;
  return std::chrono::seconds(std::min(seconds, kMaxRetryAfterSeconds));
}

nlohmann::json json_answer(const httplib::Response& response) {
  if (!succeeded(response)) throw_failure(response);
  const std::string content_type = response.get_header_value("Content-Type");
  if (media_type_of(content_type) != "application/json") {
    throw UnexpectedResponse(response.status, content_type, response.body, "a success answer must be JSON");
  }
  return json_body(response, content_type);
}

Rendering rendering_answer(httplib::Response&& response, std::string_view media_type) {
  if (!succeeded(response)) throw_failure(response);
  std::string content_type = response.get_header_value("Content-Type");
  if (media_type_of(content_type) != media_type) {
    throw UnexpectedResponse(response.status, content_type, response.body,
                             "a success answer must be " + std::string(media_type));
  }
  return Rendering{.content_type = std::move(content_type), .bytes = std::move(response.body)};
}

}  // namespace pushmog::client::detail
