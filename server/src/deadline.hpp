// A request's deadline_ms as a point in time, counted from when the request's headers arrived:
// what the client waits for includes reading and parsing its body.
#pragma once

#include <chrono>
#include <optional>

#include "pushmog/planner/policy.hpp"
#include "pushmog/server/problem.hpp"

namespace pushmog::server {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  Deadline(std::optional<std::chrono::milliseconds> budget, Clock::time_point received) {
    if (budget) due_ = received + *budget;
  }

  bool passed() const { return due_ && Clock::now() >= *due_; }
  void check() const {
    if (passed()) throw DeadlineExceeded();
  }
  // Empty without a deadline, so that the planner does not read the clock for nothing.
  planner::Interrupt interrupt() const {
    if (!due_) return {};
    return [due = *due_] { return Clock::now() >= due; };
  }

 private:
  std::optional<Clock::time_point> due_;
};

}  // namespace pushmog::server
