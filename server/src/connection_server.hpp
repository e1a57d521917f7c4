// cpp-httplib's server with its own connection loop, so that a request has a time limit as a
// whole. cpp-httplib's socket stream bounds each wait for the client (read and write
// timeouts), never a request: a client that sends one byte per wait holds a worker for as
// long as it likes. Here every request gets `request_timeout` to arrive (its request line,
// headers and body) and, counted from its first byte out, as long again for its answer to be
// taken. cpp-httplib's SSLServer overrides the same hook with its own stream.
#pragma once

#include <chrono>

#include <httplib.h>

namespace pushmog::server {

class ConnectionServer : public httplib::Server {
 public:
  // Also replaces cpp-httplib's listening socket options, which include SO_REUSEPORT: with it a
  // second server on the same port binds without an error and silently takes half the
  // connections.
  explicit ConnectionServer(std::chrono::milliseconds request_timeout);

  // After a bind: cpp-httplib listens with a backlog of 5, which refuses connections in a burst
  // of clients long before the workers are busy.
  void widen_backlog();

 private:
  bool process_and_close_socket(socket_t sock) override;

  std::chrono::milliseconds request_timeout_;
};

// On the thread handling a request: the connection ends once its answer is written. An answer
// that says Connection: close means it (cpp-httplib itself closes only when the request asked),
// since what is left of a refused body would otherwise be read as the next request.
void close_connection_after_answer();

// On the thread handling a request (cpp-httplib serves each connection on one worker): whether
// that request ran out of time while it was being read, so that a body cut short by the limit
// is answered 408 rather than as a broken one.
bool request_time_limit_passed();

}  // namespace pushmog::server
