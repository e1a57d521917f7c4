// pushmog-server in-process for tests: a real listener on a free loopback port, serving on its
// own thread for the life of the object.
#pragma once

#include <httplib.h>

#include <chrono>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "pushmog/server/server.hpp"

namespace pushmog::testing {

inline server::ServerConfig test_config() {
  server::ServerConfig config;
  config.host = "127.0.0.1";
  config.port = 0;
  config.threads = 4;
  return config;
}

class RunningServer {
 public:
  explicit RunningServer(server::ServerConfig config = test_config()) : server_(config, log_) {
    using namespace std::chrono_literals;
    port_ = server_.bind();
    thread_ = std::thread([this] { server_.serve(); });
    const auto give_up = std::chrono::steady_clock::now() + 5s;
    while (!server_.is_running() && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(1ms);
    EXPECT_TRUE(server_.is_running());
  }
  ~RunningServer() { stop(); }

  httplib::Client client() const {
    httplib::Client client("127.0.0.1", port_);
    client.set_tcp_nodelay(true);
    client.set_read_timeout(30, 0);
    return client;
  }
  server::Server& server() { return server_; }
  int port() const { return port_; }

  void stop() {
    server_.stop();
    if (thread_.joinable()) thread_.join();
  }
  // Everything the server logged; stops it first, so that no thread still writes.
  std::string log() {
    stop();
    return log_.str();
  }

 private:
  std::ostringstream log_;  // before server_, which writes to it
  server::Server server_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace pushmog::testing
