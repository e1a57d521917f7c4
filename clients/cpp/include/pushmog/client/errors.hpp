// What a PlanningClient call throws. Every kind derives from ClientError, so a caller that only
// needs "the call failed" catches one type; the concrete type says whether the service answered.
#pragma once

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pushmog::client {

class ClientError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// No answer: the connection was refused or timed out, or it dropped before the answer was read.
// `error_name` is cpp-httplib's name of the failure ("Connection", "Read", "ConnectionTimeout").
class TransportError : public ClientError {
 public:
  TransportError(std::string error_name, std::string url);
  const std::string& error_name() const { return error_name_; }
  const std::string& url() const { return url_; }

 private:
  std::string error_name_;
  std::string url_;
};

// One bad field of the request, as the service names it in a problem's `errors`.
struct FieldError {
  std::string pointer;  // RFC 6901; "" is the whole body
  std::string message;
  bool operator==(const FieldError&) const = default;
};

// A non-2xx answer with an RFC 9457 problem body (application/problem+json). what() is one
// line: the status, the title and the first few bad fields.
class ProblemError : public ClientError {
 public:
  ProblemError(int status, nlohmann::json body, std::optional<std::chrono::seconds> retry_after);
  int status() const { return status_; }
  const std::string& type() const { return type_; }
  const std::string& title() const { return title_; }
  const std::string& detail() const { return detail_; }
  const std::vector<FieldError>& errors() const { return errors_; }
  const nlohmann::json& body() const { return body_; }
  // The answer's Retry-After in seconds; absent when it had none or gave an HTTP date.
  const std::optional<std::chrono::seconds>& retry_after() const { return retry_after_; }

 private:
  int status_;
  std::string type_;
  std::string title_;
  std::string detail_;
  std::vector<FieldError> errors_;
  nlohmann::json body_;
  std::optional<std::chrono::seconds> retry_after_;
};

// An answer the contract does not allow: a non-2xx without a problem body, or a 2xx whose body
// is not JSON.
class UnexpectedResponse : public ClientError {
 public:
  UnexpectedResponse(int status, std::string content_type, std::string body, const std::string& why);
  int status() const { return status_; }
  const std::string& content_type() const { return content_type_; }
  const std::string& body() const { return body_; }

 private:
  int status_;
  std::string content_type_;
  std::string body_;
};

}  // namespace pushmog::client
