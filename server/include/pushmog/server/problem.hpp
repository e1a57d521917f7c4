// RFC 9457 problem details: what every error answer of the service carries, with the list of
// bad fields by JSON pointer.
#pragma once

#include <chrono>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pushmog/api/errors.hpp"

namespace pushmog::server {

inline constexpr std::string_view kProblemContentType = "application/problem+json";

enum class ProblemKind {
  malformed_json,          // 400
  invalid_image,           // 400: an image or depth part that will not be decoded
  bad_request,             // 400: the request line or headers could not be read
  unauthorized,            // 401: no bearer token, or not the service's
  request_timeout,         // 408: the request took longer than --request-timeout to arrive
  not_found,               // 404
  method_not_allowed,      // 405
  payload_too_large,       // 413
  unsupported_media_type,  // 415
  invalid_request,         // 422
  overloaded,              // 429: --max-inflight requests are being worked on
  deadline_exceeded,       // 503
  unavailable,             // 503: shutting down
  internal,                // 500
  other_status,            // any other status the HTTP layer answers by itself ("about:blank")
};

struct Problem {
  ProblemKind kind = ProblemKind::internal;
  int status = 500;
  std::string detail;
  std::vector<api::FieldError> errors;
  // For the log only: what went wrong inside, never sent to the client.
  std::string log_detail;
};

// The request body is JSON but not an object: refused like malformed JSON (400), since no
// field of it can be named.
class BodyNotAnObject : public api::RequestError {
 public:
  BodyNotAnObject() : api::RequestError("the body must be a JSON object") {}
};

// A query parameter the route does not take as given: 400, naming the parameter.
class BadQueryParameter : public std::invalid_argument {
 public:
  BadQueryParameter(std::string name, const std::string& message)
      : std::invalid_argument(name + ": " + message), name_(std::move(name)) {}
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

// The request's deadline_ms passed before its answer was ready.
class DeadlineExceeded : public std::runtime_error {
 public:
  DeadlineExceeded() : std::runtime_error("deadline exceeded") {}
};

Problem make_problem(ProblemKind kind, std::string detail, std::vector<api::FieldError> errors = {});
// The same for a status the HTTP layer chose: its RFC 9457 "about:blank" problem.
Problem status_problem(int status, std::string detail);

// 408: the request did not arrive within `limit` (--request-timeout).
Problem request_timeout_problem(std::chrono::seconds limit);

// Maps what a request's handling threw to its problem: the api's request errors to 400 and
// 422; perception's, named by the part (/image, /depth or /calibration), to 400 for bytes that
// are no image, 413 for an image over the limits and 422 for one it cannot use; the planner's
// scene and argument errors to 422; an interrupted plan or DeadlineExceeded to 503; anything
// else to 500 (what() goes to log_detail only).
Problem problem_from_exception(std::exception_ptr error);

// The problem+json body. `instance` is the request's path, `request_id` its X-Request-ID.
std::string problem_body(const Problem& problem, std::string_view instance, std::string_view request_id);

}  // namespace pushmog::server
