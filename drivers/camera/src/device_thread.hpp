// One thread that runs a device's blocking calls (open, read) so that the caller can stop
// waiting: OpenCV's backends block in the kernel (a device that never delivers, a FIFO or
// stream that never opens) and honour no timeout of their own there.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <thread>

namespace pushmog::drivers::camera::detail {

class DeviceThread {
 public:
  DeviceThread();
  // Asks the thread to finish and joins it if it does within a short grace; a thread still
  // blocked in a device call is detached instead, so destruction never hangs (jobs must own,
  // through shared pointers, whatever they touch).
  ~DeviceThread();
  DeviceThread(const DeviceThread&) = delete;
  DeviceThread& operator=(const DeviceThread&) = delete;

  // Runs `job` on the thread and waits for it until `timeout`. False when it did not finish in
  // time: it goes on running, and a later call first waits for it within its own timeout, so
  // that the device is never used by two calls at once. `job` must not throw.
  bool run(std::function<void()> job, std::chrono::milliseconds timeout);

 private:
  struct State;
  std::shared_ptr<State> state_;
  std::thread thread_;
};

}  // namespace pushmog::drivers::camera::detail
