#include "device_thread.hpp"

#include <condition_variable>
#include <mutex>
#include <utility>

namespace pushmog::drivers::camera::detail {

namespace {
// Long enough for a normal frame read to end (a 30 fps device delivers every 33 ms).
constexpr std::chrono::milliseconds kShutdownGrace{500};
}  // namespace

struct DeviceThread::State {
  std::mutex mutex;
  std::condition_variable changed;
  std::function<void()> job;  // posted, not yet taken
  bool busy = false;          // a job is posted or running
  bool stopping = false;
  bool finished = false;
};

DeviceThread::DeviceThread() : state_(std::make_shared<State>()) {
  thread_ = std::thread([state = state_] {
    std::unique_lock lock(state->mutex);
    for (;;) {
      state->changed.wait(lock, [&] { return state->job || state->stopping; });
      if (!state->job) break;
      std::function<void()> job = std::exchange(state->job, nullptr);
      lock.unlock();
      job();
      job = nullptr;  // what the job holds is released on this thread, outside the lock
      lock.lock();
      state->busy = false;
      state->changed.notify_all();
    }
    state->finished = true;
    state->changed.notify_all();
  });
}

DeviceThread::~DeviceThread() {
  std::unique_lock lock(state_->mutex);
  state_->stopping = true;
  state_->changed.notify_all();
  const bool finished = state_->changed.wait_for(lock, kShutdownGrace, [&] { return state_->finished; });
  lock.unlock();
  if (finished) {
    thread_.join();
  } else {
    thread_.detach();
  }
}

bool DeviceThread::run(std::function<void()> job, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(state_->mutex);
  if (!state_->changed.wait_until(lock, deadline, [&] { return !state_->busy; })) return false;
  state_->job = std::move(job);
  state_->busy = true;
  state_->changed.notify_all();
  return state_->changed.wait_until(lock, deadline, [&] { return !state_->busy; });
}

}  // namespace pushmog::drivers::camera::detail
