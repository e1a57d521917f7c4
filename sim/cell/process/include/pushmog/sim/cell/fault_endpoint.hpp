// The simulated cell's control endpoint: loopback HTTP/JSON for fault injection.
//   POST   /faults/<name>   inject (optional JSON body with the fault's parameters)
//   DELETE /faults/<name>   clear
//   GET    /faults          {"active": {...}, "known": [...]}
//   GET    /state           SimulatedCell::state()
// Answers: 200 with the fault's state or the JSON asked for; 400 bad body or parameters; 404
// unknown fault or path; 409 refused now (a protective stop within its hold).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace pushmog::sim::cell {

class SimulatedCell;

class ControlEndpoint {
 public:
  // Binds (port 0: a free one) and serves on a thread of its own; std::runtime_error when it
  // cannot bind. `cell` must outlive it.
  ControlEndpoint(SimulatedCell& cell, const std::string& host, std::uint16_t port);
  ~ControlEndpoint();  // stop()
  ControlEndpoint(const ControlEndpoint&) = delete;
  ControlEndpoint& operator=(const ControlEndpoint&) = delete;

  std::uint16_t port() const;
  // Closes the listener; returns once the serving thread has ended. Idempotent.
  void stop() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushmog::sim::cell
