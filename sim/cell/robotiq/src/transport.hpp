// A transport thread's lifetime: started by the transport's constructor once its endpoint
// exists, stopped through LinkControl, joined by the destructor. A failure that ends the thread
// is kept and rethrown by rethrow_failure(), never dropped.
#pragma once

#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace pushmog::sim::robotiq {

class TransportThread {
 public:
  TransportThread() = default;
  ~TransportThread() { join(); }
  TransportThread(const TransportThread&) = delete;
  TransportThread& operator=(const TransportThread&) = delete;

  void start(std::function<void()> body) {
    thread_ = std::thread([this, body = std::move(body)] {
      try {
        body();
      } catch (...) {
        std::lock_guard lock(mutex_);
        failure_ = std::current_exception();
      }
    });
  }
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  void rethrow_failure() const {
    std::lock_guard lock(mutex_);
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  mutable std::mutex mutex_;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace pushmog::sim::robotiq
