// What every request's handling shares: the configuration, the log, the metrics, the places for
// planning and perception requests, the id generator and whether shutdown has begun. Nothing in it depends on an earlier request's
// content: the service is stateless.
#pragma once

#include <atomic>
#include <chrono>
#include <ostream>
#include <string>

#include <httplib.h>

#include "pushmog/server/config.hpp"
#include "pushmog/server/inflight_limit.hpp"
#include "pushmog/server/log.hpp"
#include "pushmog/server/metrics_registry.hpp"
#include "pushmog/server/problem.hpp"
#include "pushmog/server/request_id.hpp"

namespace pushmog::server {

struct Service {
  Service(ServerConfig config_, std::ostream& log_stream);

  const ServerConfig config;
  Log log;
  MetricsRegistry metrics;
  InflightLimit work;  // planning and perception requests, --max-inflight of them
  RequestIdGenerator ids;
  std::atomic<bool> stopping{false};
  const std::string version_json;  // GET /v1/version: fixed at build time
};

// The request this thread is handling. cpp-httplib gives handlers a const Request and no
// per-request storage, and handles each connection's requests one after another on one
// pool thread, so the pre-routing hook leaves the id and arrival time here for the handler,
// the error hook and the logger of the same request.
struct Exchange {
  std::string request_id;
  std::chrono::steady_clock::time_point received;
  bool open = false;  // set by the pre-routing hook, cleared by the logger
};
Exchange& current_exchange();

// The path the request names. A request refused before routing has no parsed path: its
// target, without the query, is used instead.
std::string request_path(const httplib::Request& req);

// 404 for an unknown path; 405 with the Allow header for a known one (the method is wrong).
Problem unrouted_problem(const httplib::Request& req, httplib::Response& res);

// Writes `problem` as the answer (problem+json, status, request id: the pre-routing hook's, or
// a new one for a request the HTTP layer refused before routing); a 500's inner detail goes to
// the log only.
void answer_problem(Service& service, const httplib::Request& req, httplib::Response& res, const Problem& problem);

// 429: every --max-inflight place is taken (Retry-After: 1, Connection: close).
void answer_overloaded(Service& service, const httplib::Request& req, httplib::Response& res);

// Every route and hook of the service on `http`.
void add_routes(httplib::Server& http, Service& service);
void add_hooks(httplib::Server& http, Service& service);

}  // namespace pushmog::server
