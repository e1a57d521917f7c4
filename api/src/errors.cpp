#include "pushmog/api/errors.hpp"

#include <utility>

namespace pushmog::api {
namespace {

// The first problem, and how many more: a log line must stay short however bad the input.
std::string summary(const std::vector<FieldError>& errors, std::size_t omitted) {
  if (errors.empty()) return "invalid request";
  const FieldError& first = errors.front();
  std::string text = "invalid request: " + (first.pointer.empty() ? "(root)" : first.pointer) +
                     ": " + first.message;
  const std::size_t more = errors.size() - 1 + omitted;
  if (more > 0) text += " (and " + std::to_string(more) + " more)";
  return text;
}

}  // namespace

MalformedJson::MalformedJson(std::size_t byte_position, const std::string& reason)
    : RequestError("malformed JSON at byte " + std::to_string(byte_position) + ": " + reason),
      byte_position_(byte_position) {}

NestingTooDeep::NestingTooDeep(std::size_t max_depth)
    : RequestError("JSON nests deeper than " + std::to_string(max_depth) + " levels"),
      max_depth_(max_depth) {}

ValidationError::ValidationError(std::vector<FieldError> errors, std::size_t omitted)
    : RequestError(summary(errors, omitted)), errors_(std::move(errors)), omitted_(omitted) {}

}  // namespace pushmog::api
