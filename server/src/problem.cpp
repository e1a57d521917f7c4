#include "pushmog/server/problem.hpp"

#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "pushmog/planner/geometry.hpp"
#include "pushmog/planner/perception.hpp"
#include "pushmog/planner/policy.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::server {
namespace {

struct KindText {
  int status;
  std::string_view type;  // suffix of the type URI
  std::string_view title;
};

KindText text_of(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::malformed_json: return {400, "malformed-json", "Malformed JSON"};
    case ProblemKind::invalid_image: return {400, "invalid-image", "Invalid image"};
    case ProblemKind::bad_request: return {400, "bad-request", "Bad request"};
    case ProblemKind::unauthorized: return {401, "unauthorized", "Unauthorized"};
    case ProblemKind::request_timeout: return {408, "request-timeout", "Request timeout"};
    case ProblemKind::not_found: return {404, "not-found", "Not found"};
    case ProblemKind::method_not_allowed: return {405, "method-not-allowed", "Method not allowed"};
    case ProblemKind::payload_too_large: return {413, "payload-too-large", "Payload too large"};
    case ProblemKind::unsupported_media_type:
      return {415, "unsupported-media-type", "Unsupported media type"};
    case ProblemKind::invalid_request: return {422, "invalid-request", "Invalid request"};
    case ProblemKind::overloaded: return {429, "overloaded", "Too many requests"};
    case ProblemKind::deadline_exceeded: return {503, "deadline-exceeded", "Deadline exceeded"};
    case ProblemKind::unavailable: return {503, "unavailable", "Service unavailable"};
    case ProblemKind::internal: return {500, "internal", "Internal server error"};
    case ProblemKind::other_status: break;
  }
  return {500, "", "Error"};
}

// The statuses cpp-httplib answers by itself besides those the hooks map to kinds.
std::string_view reason_phrase(int status) {
  switch (status) {
    case 414: return "URI Too Long";
    case 416: return "Range Not Satisfiable";
    case 417: return "Expectation Failed";
    default: return "Error";
  }
}

std::string count_text(std::size_t n, std::string_view what) {
  return std::to_string(n) + " " + std::string(what) + (n == 1 ? "" : "s");
}

Problem invalid_request(std::vector<api::FieldError> errors, std::size_t omitted) {
  std::string detail = count_text(errors.size() + omitted, "problem") + " in the request";
  if (omitted > 0) detail += " (" + std::to_string(omitted) + " not listed)";
  return make_problem(ProblemKind::invalid_request, std::move(detail), std::move(errors));
}

// The planner's scene findings, named by pointer as the api reader names them.
Problem scene_problem(const planner::InvalidScene& invalid) {
  std::vector<api::FieldError> errors;
  for (const planner::SceneDefect& defect : invalid.defects()) {
    std::string pointer = defect.object_index >= 0 ? "/objects/" + std::to_string(defect.object_index) : "";
    if (!defect.field.empty()) pointer += "/" + defect.field;
    errors.push_back({std::move(pointer), defect.message});
  }
  return invalid_request(std::move(errors), 0);
}

// Bytes that are no image are the client's malformed content (400), an image over the limits
// is too large (413), and an image perception cannot use is unprocessable (422); each named by
// the part to blame.
Problem image_problem(const perception::PerceptionError& image) {
  const std::string what = image.part() == "depth" ? "the depth image" : "the image";
  std::vector<api::FieldError> errors{{"/" + image.part(), image.what()}};
  switch (image.reason()) {
    case perception::PerceptionError::Reason::unreadable:
      return make_problem(ProblemKind::invalid_image, what + " cannot be decoded", std::move(errors));
    case perception::PerceptionError::Reason::too_large:
      return make_problem(ProblemKind::payload_too_large, what + " is larger than this service takes",
                          std::move(errors));
    case perception::PerceptionError::Reason::unusable:
      break;
  }
  return invalid_request(std::move(errors), 0);
}

Problem internal_problem(std::string log_detail) {
  Problem problem = make_problem(ProblemKind::internal, "the server failed to answer; the log has the details");
  problem.log_detail = std::move(log_detail);
  return problem;
}

constexpr std::string_view kDeadlineDetail = "deadline_ms passed before the answer was ready";

}  // namespace

Problem make_problem(ProblemKind kind, std::string detail, std::vector<api::FieldError> errors) {
  return {kind, text_of(kind).status, std::move(detail), std::move(errors), {}};
}

Problem status_problem(int status, std::string detail) {
  return {ProblemKind::other_status, status, std::move(detail), {}, {}};
}

Problem request_timeout_problem(std::chrono::seconds limit) {
  const std::string seconds = std::to_string(limit.count());
  return make_problem(ProblemKind::request_timeout, "the request did not arrive within " + seconds + " s",
                      {{"", "not sent within the server's limit of " + seconds + " s for a whole request"}});
}

Problem problem_from_exception(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const api::ValidationError& invalid) {
    return invalid_request(invalid.errors(), invalid.omitted());
  } catch (const api::RequestError& malformed) {  // malformed, too deep, not an object
    return make_problem(ProblemKind::malformed_json, malformed.what(), {{"", malformed.what()}});
  } catch (const perception::PerceptionError& image) {
    return image_problem(image);
  } catch (const planner::PlanningInterrupted&) {  // the only interrupt the server sets is the deadline
    return make_problem(ProblemKind::deadline_exceeded, std::string(kDeadlineDetail));
  } catch (const DeadlineExceeded&) {
    return make_problem(ProblemKind::deadline_exceeded, std::string(kDeadlineDetail));
  } catch (const BadQueryParameter& bad) {
    return make_problem(ProblemKind::bad_request, "query parameter " + std::string(bad.what()),
                        {{"", "query parameter " + std::string(bad.what())}});
  } catch (const planner::InvalidScene& invalid) {
    return scene_problem(invalid);
  } catch (const planner::InvalidPolygon& invalid) {
    return invalid_request({{"", invalid.what()}}, 0);
  } catch (const std::invalid_argument& invalid) {
    return invalid_request({{"", invalid.what()}}, 0);
  } catch (const std::exception& failure) {
    return internal_problem(failure.what());
  } catch (...) {
    return internal_problem("an exception that is not a std::exception");
  }
}

std::string problem_body(const Problem& problem, std::string_view instance, std::string_view request_id) {
  const KindText text = text_of(problem.kind);
  const bool generic = problem.kind == ProblemKind::other_status;
  nlohmann::ordered_json errors = nlohmann::ordered_json::array();
  for (const api::FieldError& error : problem.errors) {
    errors.push_back({{"pointer", error.pointer}, {"message", error.message}});
  }
  const nlohmann::ordered_json body = {
      {"type", generic ? std::string("about:blank") : "https://pushmog.dev/problems/" + std::string(text.type)},
      {"title", std::string(generic ? reason_phrase(problem.status) : text.title)},
      {"status", problem.status},
      {"detail", problem.detail},
      {"instance", std::string(instance)},
      {"request_id", std::string(request_id)},
      {"errors", std::move(errors)},
  };
  // The path and some messages echo client bytes, which need not be UTF-8.
  return body.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace pushmog::server
