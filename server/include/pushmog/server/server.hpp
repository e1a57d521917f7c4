// pushmog-server's HTTP service, startable in-process (tests) or from main(): bind, serve on
// one thread, stop from another.
#pragma once

#include <iostream>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "pushmog/server/config.hpp"

namespace pushmog::server {

class BindError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Server {
 public:
  // Access and error lines go to `log` (stderr in production).
  explicit Server(ServerConfig config, std::ostream& log = std::cerr);
  ~Server();  // stops first
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Opens the listener and returns its port (the picked one when config.port is 0). Throws
  // BindError.
  int bind();
  // Answers requests until stop(); false when the listener failed. Call once, after bind().
  bool serve();
  bool is_running() const;

  // /readyz answers 503 and planning routes 503 (unavailable) from now on; serve() goes on,
  // so that a load balancer sees the replica leave before its listener closes.
  void begin_shutdown();
  // begin_shutdown(), closes the listener and returns once serve() has returned, that is once
  // the requests in flight are answered (an idle keep-alive connection holds it up to
  // config.keep_alive_timeout). Thread-safe and idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushmog::server
