// How a PlanningClient reaches the service: where, how long it waits, how often it retries, and
// what it sends with every request.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace pushmog::client {

// The service's address, from a base URL.
struct BaseUrl {
  std::string host;
  int port = 80;
  bool operator==(const BaseUrl&) const = default;
};

// Parses `http://host[:port][/]`. Throws std::invalid_argument naming what is wrong: another
// scheme, an empty or unusable host, a port that is not a number in [1, 65535], or a path,
// query, fragment or user name (the service's routes are at its root).
BaseUrl parse_base_url(std::string_view url);

struct ClientOptions {
  std::string base_url = "http://127.0.0.1:8080";
  std::chrono::milliseconds connect_timeout{2000};
  // Per socket read and write: a plan of a large scene or a perception takes a while.
  std::chrono::milliseconds read_timeout{30000};
  std::chrono::milliseconds write_timeout{30000};
  // Retries after the first attempt, on a TransportError and on a 503 or 429 answer.
  int retries = 2;
  // The wait before the first retry; it doubles for each further one, up to max_backoff, which
  // also caps the wait a Retry-After asks for.
  std::chrono::milliseconds backoff{100};
  std::chrono::milliseconds max_backoff{2000};
  // Sent as `Authorization: Bearer <token>`.
  std::optional<std::string> bearer_token;
  // The planning deadline sent as the request's `deadline_ms` (the service's way: it answers 503
  // deadline-exceeded instead of running past it) where the request does not give its own.
  std::optional<std::chrono::milliseconds> deadline;
};

// Throws std::invalid_argument naming the bad option: a bad base URL, a timeout that is not
// positive, negative retries or backoff, max_backoff below backoff, a deadline outside the
// service's [1 ms, 600 s], or a bearer token that is empty or would break its header line.
void validate(const ClientOptions& options);

}  // namespace pushmog::client
