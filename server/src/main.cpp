// pushmog-server: the planning service. Exit codes: 0 after a clean shutdown (SIGINT or
// SIGTERM), 1 when the listener cannot be opened or fails, 2 for bad flags or environment
// (a token file that cannot be read is one).
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "pushmog/server/config.hpp"
#include "pushmog/server/server.hpp"
#include "pushmog/server/token_source.hpp"

namespace {

using namespace pushmog;

constexpr int kExitServeFailed = 1;
constexpr int kExitUsage = 2;

// cpp-httplib holds a worker for as long as a client keeps its connection alive, so one thread
// per core would leave a third idle keep-alive client (a cell between trips) waiting for the
// keep-alive timeout. Threads wait cheaply; planning is bounded by the cores anyway.
unsigned default_threads() {
  const unsigned cores = std::thread::hardware_concurrency();
  return std::max(16u, 4 * (cores == 0 ? 1 : cores));
}

std::optional<std::string> environment(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::nullopt : std::optional<std::string>(value);
}

}  // namespace

int main(int argc, char** argv) {
  server::ServerConfig config;
  config.threads = default_threads();
  std::string log_level = "info";
  std::int64_t max_objects = static_cast<std::int64_t>(config.limits.max_objects);
  std::int64_t max_vertices = static_cast<std::int64_t>(config.limits.max_vertices);
  std::string token_file;
  std::int64_t read_timeout = config.read_timeout.count();
  std::int64_t write_timeout = config.write_timeout.count();
  std::int64_t keep_alive_timeout = config.keep_alive_timeout.count();
  std::int64_t request_timeout = config.request_timeout.count();

  CLI::App app{"pushmog-server: the Push-MOG planning service over HTTP/JSON"};
  app.add_option("--host", config.host, "Address to listen on")->envname("PUSHMOG_HOST")->capture_default_str();
  app.add_option("--port", config.port, "Port to listen on; 0 picks a free one")
      ->envname("PUSHMOG_PORT")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--threads", config.threads, "Worker threads (each serves one connection at a time)")
      ->envname("PUSHMOG_THREADS")
      ->check(CLI::Range(1u, 1024u))
      ->capture_default_str();
  app.add_option("--max-body-bytes", config.max_body_bytes, "Largest request body (bytes); larger is 413")
      ->envname("PUSHMOG_MAX_BODY_BYTES")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 30))
      ->capture_default_str();
  app.add_option("--max-image-bytes", config.max_image_bytes,
                 "Largest image body or multipart body (bytes); larger is 413")
      ->envname("PUSHMOG_MAX_IMAGE_BYTES")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 31))
      ->capture_default_str();
  app.add_option("--max-image-side", config.image_limits.max_side, "Widest or tallest image (pixels) decoded")
      ->envname("PUSHMOG_MAX_IMAGE_SIDE")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app.add_option("--max-image-pixels", config.image_limits.max_pixels,
                 "Most pixels (width x height) in an image decoded")
      ->envname("PUSHMOG_MAX_IMAGE_PIXELS")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 30))
      ->capture_default_str();
  app.add_option("--max-objects", max_objects, "Most objects in one scene")
      ->envname("PUSHMOG_MAX_OBJECTS")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1'000'000}))
      ->capture_default_str();
  app.add_option("--max-vertices", max_vertices, "Most vertices in one polygon")
      ->envname("PUSHMOG_MAX_VERTICES")
      ->check(CLI::Range(std::int64_t{3}, std::int64_t{100'000}))
      ->capture_default_str();
  app.add_option("--max-inflight", config.max_inflight,
                 "Planning and perception requests worked on at once; more are 429 (default: --threads)")
      ->envname("PUSHMOG_MAX_INFLIGHT")
      ->check(CLI::Range(1u, 1024u));
  const CLI::Option* token_file_option =
      app.add_option("--token-file", token_file, "File holding the bearer token every route but the probes then needs (or the token itself in PUSHMOG_TOKEN)")
          ->envname("PUSHMOG_TOKEN_FILE");
  app.add_option("--read-timeout", read_timeout, "Seconds a read from a client may wait; longer closes the connection")
      ->envname("PUSHMOG_READ_TIMEOUT")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{3600}))
      ->capture_default_str();
  app.add_option("--write-timeout", write_timeout,
                 "Seconds a write to a client may wait; longer closes the connection")
      ->envname("PUSHMOG_WRITE_TIMEOUT")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{3600}))
      ->capture_default_str();
  app.add_option("--request-timeout", request_timeout,
                 "Seconds a whole request may take to arrive (and its answer to be taken); longer is 408")
      ->envname("PUSHMOG_REQUEST_TIMEOUT")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{3600}))
      ->capture_default_str();
  app.add_option("--keep-alive-timeout", keep_alive_timeout, "Seconds an idle keep-alive connection is kept")
      ->envname("PUSHMOG_KEEP_ALIVE_TIMEOUT")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{3600}))
      ->capture_default_str();
  app.add_option("--keep-alive-max-count", config.keep_alive_max_count,
                 "Requests on one connection before the server closes it")
      ->envname("PUSHMOG_KEEP_ALIVE_MAX_COUNT")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000}))
      ->capture_default_str();
  app.add_option("--log-level", log_level, "error, warn, info (one line per request) or debug")
      ->envname("PUSHMOG_LOG_LEVEL")
      ->check(CLI::IsMember({"error", "warn", "info", "debug"}))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : kExitUsage;
  }
  config.log_level = *server::log_level_from_string(log_level);
  config.limits.max_objects = static_cast<std::size_t>(max_objects);
  config.limits.max_vertices = static_cast<std::size_t>(max_vertices);
  config.read_timeout = std::chrono::seconds(read_timeout);
  config.write_timeout = std::chrono::seconds(write_timeout);
  config.keep_alive_timeout = std::chrono::seconds(keep_alive_timeout);
  config.request_timeout = std::chrono::seconds(request_timeout);
  try {
    // CLI11 takes an empty environment variable for an unset one; an empty PUSHMOG_TOKEN_FILE
    // is refused rather than leaving the service open.
    const std::optional<std::string> file =
        token_file_option->empty() ? environment("PUSHMOG_TOKEN_FILE") : std::optional(token_file);
    config.token = server::resolve_token(file, environment("PUSHMOG_TOKEN"));
  } catch (const server::TokenError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return kExitUsage;
  }

  // Blocked before any thread starts, so that every thread inherits the mask and the signals
  // wait for sigwait below instead of interrupting a request.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  server::Server server(config);
  int port = 0;
  try {
    port = server.bind();
  } catch (const server::BindError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return kExitServeFailed;
  }
  // Scripts started with --port 0 read the port from this line, whatever the log level.
  std::cerr << "listening on " << config.host << ":" << port << std::endl;

  std::atomic<bool> serve_failed{false};
  std::thread serving([&] {
    serve_failed = !server.serve();
    // Wakes the sigwait below when the listener ends by itself.
    kill(getpid(), SIGTERM);
  });
  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  server.stop();
  serving.join();
  if (serve_failed) {
    std::cerr << "error: the listener on " << config.host << ":" << port << " failed\n";
    return kExitServeFailed;
  }
  return 0;
}
