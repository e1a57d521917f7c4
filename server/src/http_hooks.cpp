// The hooks cpp-httplib runs around every request: Expect: 100-continue (a 401 or 429 before
// the body is invited), pre-routing (request id, arrival time, the bearer token, the bodies it
// would not read), the error hook (a problem body for whatever the HTTP layer refused
// by itself: unknown paths and methods, unreadable requests) and the logger (access log and
// metrics).
// The error hook and the logger run outside cpp-httplib's exception guard, where an escaping
// exception would end the process: they catch everything.
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <exception>
#include <optional>
#include <string>
#include <string_view>

#include "connection_server.hpp"
#include "pushmog/server/bearer_auth.hpp"
#include "request_body.hpp"
#include "route_table.hpp"
#include "service.hpp"

namespace pushmog::server {
namespace {

using Clock = std::chrono::steady_clock;

// cpp-httplib reads a body only for POST, PUT, PATCH and DELETE.
bool body_is_read(std::string_view method) {
  return method == "POST" || method == "PUT" || method == "PATCH" || method == "DELETE";
}

// The declared length of a body cpp-httplib will not read; nullopt when there is none.
std::optional<std::uint64_t> unread_body_length(const httplib::Request& req) {
  if (body_is_read(req.method)) return std::nullopt;
  if (req.has_header("Transfer-Encoding")) return std::numeric_limits<std::uint64_t>::max();
  const std::string declared = req.get_header_value("Content-Length");
  std::uint64_t length = 0;
  const auto parsed = std::from_chars(declared.data(), declared.data() + declared.size(), length);
  if (declared.empty() || parsed.ec != std::errc{}) return std::nullopt;
  return length > 0 ? std::optional(length) : std::nullopt;
}

bool declares_body(const httplib::Request& req) {
  if (req.has_header("Transfer-Encoding")) return true;
  const std::string declared = req.get_header_value("Content-Length");
  return !declared.empty() && declared != "0";
}

// The 401 problem when the server has a token and the request needs it but lacks it; the
// token itself is in neither the answer nor the log.
std::optional<Problem> unauthorised(const Service& service, const httplib::Request& req, httplib::Response& res) {
  if (!service.config.token) return std::nullopt;
  const RouteSpec* route = find_route(request_path(req));
  if (route != nullptr && route->access == Access::open) return std::nullopt;
  if (!req.has_header("Authorization")) {
    res.set_header("WWW-Authenticate", "Bearer");
    return make_problem(ProblemKind::unauthorized, "this route needs an Authorization: Bearer header");
  }
  if (bearer_matches(req.get_header_value("Authorization"), *service.config.token)) return std::nullopt;
  // RFC 6750, section 3.1: credentials were sent, and they are wrong.
  res.set_header("WWW-Authenticate", R"(Bearer error="invalid_token")");
  return make_problem(ProblemKind::unauthorized, "the Authorization header does not hold this service's bearer token");
}

// The request's arrival and id: the client's X-Request-ID when it is a valid one.
void open_exchange(Service& service, const httplib::Request& req, httplib::Response& res) {
  Exchange& exchange = current_exchange();
  exchange.received = Clock::now();
  exchange.open = true;
  const std::string sent = req.get_header_value("X-Request-ID");
  exchange.request_id = is_valid_request_id(sent) ? sent : service.ids.next();
  res.set_header("X-Request-ID", exchange.request_id);
}

// A planning or perception request that --max-inflight would refuse now.
bool would_be_overloaded(const Service& service, const httplib::Request& req) {
  const RouteSpec* route = find_route(request_path(req));
  return req.method == "POST" && route != nullptr && allows(*route, req.method) &&
         service.work.taken() >= service.work.limit();
}

// cpp-httplib asks whether to invite the body (Expect: 100-continue) before the pre-routing
// hook: a request that would be refused without its body read is refused here, so that the
// client is spared sending it. Another answer (the final status) instead of 100 ends the
// exchange, and the connection with it.
int answer_expect_continue(Service& service, const httplib::Request& req, httplib::Response& res) {
  std::optional<Problem> refusal = unauthorised(service, req, res);
  if (!refusal && !would_be_overloaded(service, req)) return 100;
  open_exchange(service, req, res);
  if (refusal) {
    res.set_header("Connection", "close");
    answer_problem(service, req, res, *refusal);
  } else {
    answer_overloaded(service, req, res);
  }
  return res.status;
}

httplib::Server::HandlerResponse begin_exchange(Service& service, const httplib::Request& req,
                                                httplib::Response& res) {
  // The request is its own non-const object, handed to this hook as const. Every answer is
  // whole: RFC 9110 has a server ignore Range on POST, and a part of a problem body means
  // nothing, but cpp-httplib would cut every answer to the requested range.
  auto& request = const_cast<httplib::Request&>(req);
  request.ranges.clear();
  normalise_content_type(request);
  open_exchange(service, req, res);
  if (const std::optional<Problem> refusal = unauthorised(service, req, res)) {
    // Answered before cpp-httplib reads any body, which would be parsed as the next request.
    if (declares_body(req)) res.set_header("Connection", "close");
    answer_problem(service, req, res, *refusal);
    return httplib::Server::HandlerResponse::Handled;
  }
  if (const std::optional<std::uint64_t> unread = unread_body_length(req)) {
    // Left in the stream, the body would be parsed as the connection's next request: the
    // client is told to close it. An oversized one is refused as on any other route.
    res.set_header("Connection", "close");
    if (*unread > service.config.max_body_bytes) {
      answer_problem(service, req, res, too_large_problem(service.config.max_body_bytes));
      return httplib::Server::HandlerResponse::Handled;
    }
  }
  return httplib::Server::HandlerResponse::Unhandled;
}

bool is_http1_request_line(const httplib::Request& req) {
  return !req.target.empty() && (req.version == "HTTP/1.1" || req.version == "HTTP/1.0");
}

// The problem for a status the HTTP layer set without a handler answering: the routes with a
// body answer for themselves (routes.cpp), so what is left has none.
Problem refused(const Service& service, const httplib::Request& req, httplib::Response& res) {
  if (request_time_limit_passed()) {
    res.set_header("Connection", "close");  // what is left of the request would be read as the next
    return request_timeout_problem(service.config.request_timeout);
  }
  if (res.status == 404) return unrouted_problem(req, res);
  // The HTTP layer stopped reading the request part way (after its request line, or in its
  // headers): the rest would be read as the connection's next request.
  res.set_header("Connection", "close");
  if (res.status != 400) return status_problem(res.status, "the request could not be answered");
  // A method with no handler table: cpp-httplib refuses the ones outside its whitelist before
  // reading the headers and TRACE and CONNECT after routing, both as 400.
  if (has_no_handlers(req.method) && is_http1_request_line(req)) return unrouted_problem(req, res);
  return make_problem(ProblemKind::bad_request, "the request could not be read as HTTP/1.1");
}

httplib::Server::HandlerResponse answer_refusal(Service& service, const httplib::Request& req,
                                                httplib::Response& res) {
  if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;  // a handler's answer
  try {
    answer_problem(service, req, res, refused(service, req, res));
  } catch (...) {
    res.status = 500;
    res.set_content(R"({"type":"https://pushmog.dev/problems/internal","title":"Internal server error","status":500})",
                    std::string(kProblemContentType));
  }
  return httplib::Server::HandlerResponse::Handled;
}

LogLevel access_level(int status) {
  if (status == 503) return LogLevel::warn;  // a deadline or a shutdown: expected, but worth seeing
  return status >= 500 ? LogLevel::error : LogLevel::info;
}

void end_exchange(Service& service, const httplib::Request& req, const httplib::Response& res) {
  if (res.get_header_value("Connection") == "close") close_connection_after_answer();
  Exchange& exchange = current_exchange();
  const std::string request_id = res.get_header_value("X-Request-ID");
  // A request refused before routing never opened an exchange; the one here is an earlier
  // request's, so this request has no arrival time to measure from.
  const bool timed = exchange.open && exchange.request_id == request_id;
  exchange.open = false;
  const std::chrono::duration<double> elapsed = timed ? Clock::now() - exchange.received : Clock::duration{};

  const std::string path = request_path(req);
  const RouteSpec* route = find_route(path);
  const std::string_view route_label = route != nullptr ? route->path : kUnmatchedRoute;
  service.metrics.count_request(route_label, method_label(req.method), res.status);
  if (timed) service.metrics.observe_duration(route_label, elapsed.count());

  const LogLevel level = access_level(res.status);
  if (!service.log.enabled(level)) return;
  char latency[32];
  std::snprintf(latency, sizeof latency, "%.3f", elapsed.count() * 1e3);
  service.log.write(level, "request",
                    {{"request_id", request_id},
                     {"method", req.method},
                     {"route", path},
                     {"status", std::to_string(res.status)},
                     {"bytes", std::to_string(res.body.size())},
                     {"latency_ms", timed ? latency : "-"}});
}

}  // namespace

void add_hooks(httplib::Server& http, Service& service) {
  http.set_pre_routing_handler(
      [&service](const httplib::Request& req, httplib::Response& res) { return begin_exchange(service, req, res); });
  http.set_expect_100_continue_handler([&service](const httplib::Request& req, httplib::Response& res) {
    try {
      return answer_expect_continue(service, req, res);
    } catch (...) {
      return 100;  // the request goes on to the hooks and the handler, which answer it
    }
  });
  // Wrapped explicitly: a lambda converts to both of set_error_handler's overloads.
  http.set_error_handler(httplib::Server::HandlerWithResponse(
      [&service](const httplib::Request& req, httplib::Response& res) { return answer_refusal(service, req, res); }));
  // Handlers catch everything themselves; this is for a throw in the hooks cpp-httplib guards.
  http.set_exception_handler([&service](const httplib::Request& req, httplib::Response& res, std::exception_ptr error) {
    try {
      answer_problem(service, req, res, problem_from_exception(error));
    } catch (...) {
      res.status = 500;  // cpp-httplib would otherwise answer 200 with whatever res holds
    }
  });
  http.set_logger([&service](const httplib::Request& req, const httplib::Response& res) {
    try {
      end_exchange(service, req, res);
    } catch (...) {
      // Neither the log nor the metrics can be written: nothing more useful can be done.
    }
  });
}

}  // namespace pushmog::server
