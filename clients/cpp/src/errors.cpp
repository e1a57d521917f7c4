#include "pushmog/client/errors.hpp"

#include <algorithm>
#include <cstddef>
#include <utility>

namespace pushmog::client {
namespace {

// The first bad fields a one-line message names; the rest are counted.
constexpr std::size_t kFieldsInMessage = 3;

std::string string_field(const nlohmann::json& body, const char* name, std::string fallback = {}) {
  const auto field = body.find(name);
  return field != body.end() && field->is_string() ? field->get<std::string>() : fallback;
}

std::vector<FieldError> field_errors(const nlohmann::json& body) {
  std::vector<FieldError> errors;
  const auto list = body.find("errors");
  if (list == body.end() || !list->is_array()) return errors;
  for (const nlohmann::json& entry : *list) {
    if (entry.is_object()) errors.push_back({string_field(entry, "pointer"), string_field(entry, "message")});
  }
  return errors;
}

// what() goes into log lines: a server text with a line break must not split one.
std::string one_line(std::string text) {
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return text;
}

std::string problem_message(int status, const std::string& title, const std::string& detail,
                            const std::vector<FieldError>& errors) {
  std::string message = "HTTP " + std::to_string(status) + " " + title;
  if (!detail.empty()) message += ": " + detail;
  if (!errors.empty()) {
    message += " [";
    const std::size_t named = std::min(errors.size(), kFieldsInMessage);
    for (std::size_t i = 0; i < named; ++i) {
      if (i > 0) message += "; ";
      message += (errors[i].pointer.empty() ? std::string("(body)") : errors[i].pointer) + ": " + errors[i].message;
    }
    if (errors.size() > named) message += "; and " + std::to_string(errors.size() - named) + " more";
    message += "]";
  }
  return one_line(std::move(message));
}

}  // namespace

TransportError::TransportError(std::string error_name, std::string url)
    : ClientError("no answer from " + url + " (" + error_name + ")"),
      error_name_(std::move(error_name)),
      url_(std::move(url)) {}

ProblemError::ProblemError(int status, nlohmann::json body, std::optional<std::chrono::seconds> retry_after)
    : ClientError(problem_message(status, string_field(body, "title", "(no title)"), string_field(body, "detail"),
                                  field_errors(body))),
      status_(status),
      type_(string_field(body, "type", "about:blank")),
      title_(string_field(body, "title")),
      detail_(string_field(body, "detail")),
      errors_(field_errors(body)),
      body_(std::move(body)),
      retry_after_(retry_after) {}

UnexpectedResponse::UnexpectedResponse(int status, std::string content_type, std::string body, const std::string& why)
    : ClientError(one_line("unexpected answer: HTTP " + std::to_string(status) + " (" +
                           (content_type.empty() ? std::string("no Content-Type") : content_type) + "): " + why)),
      status_(status),
      content_type_(std::move(content_type)),
      body_(std::move(body)) {}

}  // namespace pushmog::client
