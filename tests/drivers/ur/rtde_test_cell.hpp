// A simulated controller on a free loopback port for the client tests, and a deadline-bounded
// wait, so that no test can hang.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <thread>

#include "pushmog/sim/ur/controller_state.hpp"
#include "pushmog/sim/ur/rtde_server.hpp"

namespace pushmog::sim::ur::test {

struct SimulatedController {
  explicit SimulatedController(RtdeServerOptions options = {}) : server(state, std::move(options)) {}
  std::shared_ptr<ControllerState> state = std::make_shared<ControllerState>();
  RtdeServer server;
};

// Polls until `condition` holds; false if it still does not after `timeout`.
inline bool eventually(const std::function<bool()>& condition,
                       std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace pushmog::sim::ur::test
