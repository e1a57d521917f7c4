// Why a request was refused. Every kind derives from RequestError, so a caller that only needs
// "the client sent something bad" catches one type; the server maps the concrete type to a
// status (MalformedJson and NestingTooDeep: 400, ValidationError: 422).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace pushmog::api {

class RequestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The text is not JSON. `byte_position` is nlohmann's: 1-based index of the last byte read.
class MalformedJson : public RequestError {
 public:
  MalformedJson(std::size_t byte_position, const std::string& reason);
  std::size_t byte_position() const { return byte_position_; }

 private:
  std::size_t byte_position_;
};

// Arrays and objects nest deeper than the limit; refused while parsing, before a value is
// built, because copying or dumping a deeply nested value recurses.
class NestingTooDeep : public RequestError {
 public:
  explicit NestingTooDeep(std::size_t max_depth);
  std::size_t max_depth() const { return max_depth_; }

 private:
  std::size_t max_depth_;
};

// One bad field: an RFC 6901 JSON pointer into the request ("" is the whole document) and
// what is wrong with it.
struct FieldError {
  std::string pointer;
  std::string message;
  bool operator==(const FieldError&) const = default;
};

// Well-formed JSON that is not a valid request. Carries every problem found, in document
// order, up to Limits::max_problems; `omitted` counts the ones beyond that.
class ValidationError : public RequestError {
 public:
  ValidationError(std::vector<FieldError> errors, std::size_t omitted);
  const std::vector<FieldError>& errors() const { return errors_; }
  std::size_t omitted() const { return omitted_; }

 private:
  std::vector<FieldError> errors_;
  std::size_t omitted_;
};

}  // namespace pushmog::api
