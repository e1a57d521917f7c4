#include "pushmog/sim/ur/controller_state.hpp"

#include <utility>

namespace pushmog::sim::ur {

ControllerState::ControllerState(ControllerSnapshot initial) : started_(Clock::now()), state_(std::move(initial)) {}

ControllerSnapshot ControllerState::snapshot() const {
  std::lock_guard lock(mutex_);
  ControllerSnapshot copy = state_;
  copy.timestamp = std::chrono::duration<double>(Clock::now() - started_).count();
  return copy;
}

void ControllerState::update(const std::function<void(ControllerSnapshot&)>& change) {
  {
    std::lock_guard lock(mutex_);
    change(state_);
    ++generation_;
  }
  updated_.notify_all();
}

std::uint64_t ControllerState::generation() const {
  std::lock_guard lock(mutex_);
  return generation_;
}

std::optional<std::uint64_t> ControllerState::wait_for_update(std::uint64_t after,
                                                              std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  if (!updated_.wait_for(lock, timeout, [&] { return generation_ > after; })) return std::nullopt;
  return generation_;
}

}  // namespace pushmog::sim::ur
