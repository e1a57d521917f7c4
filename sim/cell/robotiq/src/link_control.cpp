#include "link_control.hpp"

namespace pushmog::sim::robotiq {

void LinkControl::set_responding(bool responding) {
  std::lock_guard lock(mutex_);
  responding_ = responding;
}

bool LinkControl::responding() const {
  std::lock_guard lock(mutex_);
  return responding_;
}

void LinkControl::set_response_delay(std::chrono::milliseconds delay) {
  std::lock_guard lock(mutex_);
  delay_ = delay;
}

bool LinkControl::wait_response_delay() {
  std::unique_lock lock(mutex_);
  if (delay_ > std::chrono::milliseconds::zero()) {
    stop_signal_.wait_for(lock, delay_, [this] { return stopping_; });
  }
  return !stopping_;
}

void LinkControl::request_stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  stop_signal_.notify_all();
}

bool LinkControl::stopping() const {
  std::lock_guard lock(mutex_);
  return stopping_;
}

}  // namespace pushmog::sim::robotiq
