#include "pushmog/server/server.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include <httplib.h>

#include "connection_server.hpp"
#include "service.hpp"

namespace pushmog::server {

struct Server::Impl {
  Impl(ServerConfig config, std::ostream& log)
      : service(std::move(config), log), http(service.config.request_timeout) {}

  Service service;
  ConnectionServer http;
  std::atomic<bool> serving{false};
  std::atomic<bool> listener_closed{false};
};

Server::Server(ServerConfig config, std::ostream& log) : impl_(std::make_unique<Impl>(std::move(config), log)) {
  httplib::Server& http = impl_->http;
  const ServerConfig& c = impl_->service.config;
  const unsigned threads = c.threads == 0 ? 1 : c.threads;
  // Compile-time CPPHTTPLIB_* settings are baked into Debian's compiled library: the pool and
  // the limits are set at run time.
  http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  // The routes count every body against their own limit; this one only refuses a declared
  // Content-Length that no route would take.
  http.set_payload_max_length(std::max(c.max_body_bytes, c.max_image_bytes));
  http.set_tcp_nodelay(true);  // without it a small answer waits 40 ms for the client's delayed ACK
  http.set_read_timeout(c.read_timeout.count(), 0);
  http.set_write_timeout(c.write_timeout.count(), 0);
  http.set_keep_alive_timeout(c.keep_alive_timeout.count());
  http.set_keep_alive_max_count(c.keep_alive_max_count);
  add_hooks(http, impl_->service);
  add_routes(http, impl_->service);
}

Server::~Server() { stop(); }

int Server::bind() {
  const ServerConfig& c = impl_->service.config;
  const int port = c.port == 0 ? impl_->http.bind_to_any_port(c.host)
                               : (impl_->http.bind_to_port(c.host, c.port) ? c.port : -1);
  if (port <= 0) throw BindError("cannot listen on " + c.host + ":" + std::to_string(c.port));
  impl_->http.widen_backlog();
  return port;
}

bool Server::serve() {
  impl_->serving = true;
  const bool ok = impl_->service.stopping ? true : impl_->http.listen_after_bind();
  impl_->serving = false;
  return ok;
}

bool Server::is_running() const { return impl_->http.is_running(); }

void Server::begin_shutdown() { impl_->service.stopping = true; }

void Server::stop() {
  begin_shutdown();
  // httplib's stop() does nothing before listen_after_bind() is running, and asserts when
  // called twice while it runs: it is called once, as soon as the listener runs.
  while (impl_->serving) {
    if (impl_->http.is_running() && !impl_->listener_closed.exchange(true)) impl_->http.stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace pushmog::server
