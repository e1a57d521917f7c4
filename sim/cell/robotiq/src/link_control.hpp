// The link-level behaviour both transports share: whether the device answers at all, how late
// it answers, and the stop flag their threads watch.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace pushmog::sim::robotiq {

class LinkControl {
 public:
  void set_responding(bool responding);
  bool responding() const;
  void set_response_delay(std::chrono::milliseconds delay);
  // Waits out the response delay; false when the simulator is stopping meanwhile.
  bool wait_response_delay();

  void request_stop();
  bool stopping() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable stop_signal_;
  bool responding_ = true;
  bool stopping_ = false;
  std::chrono::milliseconds delay_{0};
};

}  // namespace pushmog::sim::robotiq
