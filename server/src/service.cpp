#include "service.hpp"

#include <nlohmann/json.hpp>

#include "route_table.hpp"

namespace pushmog::server {
namespace {

std::string compiler() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "gcc " __VERSION__;
#else
  return "unknown";
#endif
}

std::string version_json() {
  const nlohmann::ordered_json version = {
      {"name", "pushmog"},
      {"version", PUSHMOG_VERSION},
      {"api", "v1"},
      {"build",
       {{"build_type", PUSHMOG_BUILD_TYPE},
        {"compiler", compiler()},
        {"cpp_httplib", CPPHTTPLIB_VERSION},
        {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_PATCH)}}},
  };
  return version.dump();
}

std::string answer_request_id(Service& service, httplib::Response& res) {
  std::string id = res.get_header_value("X-Request-ID");
  if (id.empty()) {
    id = service.ids.next();
    res.set_header("X-Request-ID", id);
  }
  return id;
}

}  // namespace

Service::Service(ServerConfig config_, std::ostream& log_stream)
    : config(std::move(config_)),
      log(config.log_level, log_stream),
      metrics(PUSHMOG_VERSION),
      work(config.max_inflight == 0 ? config.threads : config.max_inflight),
      version_json(server::version_json()) {}

Exchange& current_exchange() {
  thread_local Exchange exchange;
  return exchange;
}

std::string request_path(const httplib::Request& req) {
  if (!req.path.empty()) return req.path;
  return req.target.substr(0, req.target.find('?'));
}

Problem unrouted_problem(const httplib::Request& req, httplib::Response& res) {
  const std::string path = request_path(req);
  const RouteSpec* route = find_route(path);
  if (route == nullptr) {
    return make_problem(ProblemKind::not_found, "no route " + path + "; GET /v1/openapi.json lists them");
  }
  res.set_header("Allow", std::string(route->allow));
  return make_problem(ProblemKind::method_not_allowed, req.method + " is not allowed on " + path +
                                                           " (allowed: " + std::string(route->allow) + ")");
}

// Refused before the body is read, which would cost the time the limit is there to save: the
// connection is closed after the answer, since the body's rest would be the next request.
void answer_overloaded(Service& service, const httplib::Request& req, httplib::Response& res) {
  service.metrics.count_overloaded(request_path(req));
  res.set_header("Retry-After", "1");
  res.set_header("Connection", "close");
  const unsigned limit = service.work.limit();
  answer_problem(service, req, res,
                 make_problem(ProblemKind::overloaded,
                              std::to_string(limit) + (limit == 1 ? " planning or perception request is" :
                                                                    " planning and perception requests are") +
                                  " being worked on; retry, or ask another replica"));
}

void answer_problem(Service& service, const httplib::Request& req, httplib::Response& res, const Problem& problem) {
  const std::string request_id = answer_request_id(service, res);
  if (problem.kind == ProblemKind::internal) {
    service.log.write(LogLevel::error, "request failed",
                      {{"request_id", request_id}, {"path", request_path(req)}, {"error", problem.log_detail}});
  } else if (problem.status < 500 && service.log.enabled(LogLevel::debug)) {
    // Why a client's request was refused, for whoever debugs that client.
    const api::FieldError first = problem.errors.empty() ? api::FieldError{} : problem.errors.front();
    service.log.write(LogLevel::debug, "request refused",
                      {{"request_id", request_id}, {"detail", problem.detail}, {"pointer", first.pointer},
                       {"message", first.message}});
  }
  res.status = problem.status;
  res.set_content(problem_body(problem, request_path(req), request_id), std::string(kProblemContentType));
}

}  // namespace pushmog::server
