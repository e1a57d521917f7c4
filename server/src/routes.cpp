// The handlers of every route. Each one catches everything its request can throw and answers
// a problem: no input reaches the HTTP layer's own exception path, which would answer 500
// with the exception's text in a header.
#include <exception>
#include <optional>
#include <string>
#include <string_view>

#include "planning_routes.hpp"
#include "pushmog/api/openapi.hpp"
#include "request_body.hpp"
#include "service.hpp"

namespace pushmog::server {
namespace {

using PlanningRoute = std::string (*)(std::string_view body, const api::Limits& limits, Received received);

constexpr std::string_view kJson = "application/json";

// Runs `answer`; whatever it throws becomes a problem answer.
template <typename Answer>
void run_guarded(Service& service, const httplib::Request& req, httplib::Response& res, Answer&& answer) {
  const InFlight in_flight(service.metrics);
  try {
    answer();
  } catch (...) {
    answer_problem(service, req, res, problem_from_exception(std::current_exception()));
  }
}

template <typename Answer>
httplib::Server::Handler guarded(Service& service, Answer answer) {
  return [&service, answer](const httplib::Request& req, httplib::Response& res) {
    run_guarded(service, req, res, [&] { answer(req, res); });
  };
}

// A body refused part way (over the limit, or broken framing) leaves its rest in the stream,
// where it would be parsed as the connection's next request: the client is told to close it.
void answer_body_refusal(Service& service, const httplib::Request& req, httplib::Response& res,
                         const Problem& problem) {
  if (problem.kind == ProblemKind::payload_too_large || problem.kind == ProblemKind::bad_request) {
    res.set_header("Connection", "close");
  }
  answer_problem(service, req, res, problem);
}

httplib::Server::HandlerWithContentReader planning(Service& service, PlanningRoute route) {
  return [&service, route](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
    run_guarded(service, req, res, [&] {
      // A request already being handled when shutdown begins is in flight: it is answered.
      const bool after_shutdown = service.stopping;
      std::string body;
      if (std::optional<Problem> refusal = read_json_body(req, res, reader, service.config.max_body_bytes, body)) {
        answer_body_refusal(service, req, res, *refusal);
      } else if (after_shutdown) {
        answer_problem(service, req, res, make_problem(ProblemKind::unavailable, "the server is shutting down"));
      } else {
        res.set_content(route(body, service.config.limits, current_exchange().received), std::string(kJson));
      }
    });
  };
}

// Any other path or method with a body: cpp-httplib would read the body without a limit before
// answering 404 (see request_body.hpp).
httplib::Server::HandlerWithContentReader unrouted(Service& service) {
  return [&service](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
    run_guarded(service, req, res, [&] {
      if (const std::optional<Problem> too_large = drop_body(req, res, reader, service.config.max_body_bytes)) {
        answer_body_refusal(service, req, res, *too_large);
      } else {
        answer_problem(service, req, res, unrouted_problem(req, res));
      }
    });
  };
}

}  // namespace

void add_routes(httplib::Server& http, Service& service) {
  http.Post("/v1/plan", planning(service, answer_plan));
  http.Post("/v1/clusters", planning(service, answer_clusters));
  http.Post("/v1/pushes", planning(service, answer_pushes));
  http.Post("/v1/grasps", planning(service, answer_grasps));

  http.Get("/livez", guarded(service, [](const httplib::Request&, httplib::Response& res) {
             res.set_content(R"({"status":"alive"})", std::string(kJson));
           }));
  http.Get("/readyz", guarded(service, [&service](const httplib::Request&, httplib::Response& res) {
             if (service.stopping) {
               res.status = 503;
               res.set_content(R"({"status":"stopping"})", std::string(kJson));
             } else {
               res.set_content(R"({"status":"ready"})", std::string(kJson));
             }
           }));
  http.Get("/metrics", guarded(service, [&service](const httplib::Request&, httplib::Response& res) {
             res.set_content(service.metrics.render(), "text/plain; version=0.0.4; charset=utf-8");
           }));
  http.Get("/v1/version", guarded(service, [&service](const httplib::Request&, httplib::Response& res) {
             res.set_content(service.version_json, std::string(kJson));
           }));
  http.Get("/v1/openapi.json", guarded(service, [](const httplib::Request&, httplib::Response& res) {
             const std::string_view document = api::openapi_json();
             res.set_content(document.data(), document.size(), std::string(kJson));
           }));

  // After every route: cpp-httplib tries handlers in the order they were added.
  http.Post(".*", unrouted(service));
  http.Put(".*", unrouted(service));
  http.Patch(".*", unrouted(service));
  http.Delete(".*", unrouted(service));
}

}  // namespace pushmog::server
