// What pushmog-server is started with: the listener, the worker pool, the input limits (bodies,
// requests, images), the bearer token, the connection timeouts and the log level. main() fills
// it from flags and PUSHMOG_* environment variables.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "pushmog/api/limits.hpp"
#include "pushmog/planner/perception.hpp"

namespace pushmog::server {

enum class LogLevel { error, warn, info, debug };

std::optional<LogLevel> log_level_from_string(std::string_view text);
std::string_view to_string(LogLevel level);

struct ServerConfig {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: the system picks a free one (Server::bind returns it)
  unsigned threads = 1;
  std::size_t max_body_bytes = 8 * 1024 * 1024;   // a JSON body, and the JSON part of an image request
  std::size_t max_image_bytes = 32 * 1024 * 1024;  // an image body or a whole multipart body
  api::Limits limits;
  perception::ImageLimits image_limits;  // an image's sides and pixels, read before it is decoded
  LogLevel log_level = LogLevel::info;
  // When set, every route but /livez and /readyz needs `Authorization: Bearer <token>`.
  std::optional<std::string> token;
  // Planning and perception requests worked on at once; more are refused (429). 0: `threads`,
  // which never refuses, since each thread handles one request at a time.
  unsigned max_inflight = 0;
  // cpp-httplib's socket timeouts: a read or a write that waits longer ends the connection, so
  // that a client that stalls cannot hold a worker. They bound each wait, not a whole request.
  std::chrono::seconds read_timeout{5};
  std::chrono::seconds write_timeout{5};
  // A whole request's time to arrive (request line, headers, body), and as long again for its
  // answer to be taken: what stops a client that trickles a byte per wait. A body cut short by
  // it is answered 408.
  std::chrono::seconds request_timeout{60};
  // How long an idle keep-alive connection is kept (stop() ends idle ones at once).
  std::chrono::seconds keep_alive_timeout{5};
  // Requests on one connection before the server closes it.
  std::size_t keep_alive_max_count = 5;
};

}  // namespace pushmog::server
