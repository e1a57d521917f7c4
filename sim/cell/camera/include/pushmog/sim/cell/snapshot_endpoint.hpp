// The simulated cell's camera on loopback HTTP, as a network camera's snapshot URL:
//   GET /snapshot.png  the colour image (PNG)
//   GET /depth.png     the depth image (16-bit PNG), 404 when the provider has no depth
//   GET /snapshot      both taken together: multipart/mixed, parts named "image" and "depth"
// with fault injection for the cell's fault tests: a failing camera (503), a hanging or slow
// one, corrupt images.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include "pushmog/sim/cell/frame_provider.hpp"

namespace pushmog::sim::cell {

enum class SnapshotFault {
  none,
  fail,     // every request answers 503
  hang,     // requests wait without an answer until the fault changes (then answer) or stop()
  corrupt,  // images keep their first 64 bytes (signature and size) and the rest is inverted
};

struct SnapshotEndpointConfig {
  std::string host = "127.0.0.1";
  int port = 0;  // 0: the system picks a free one, port() says which
  unsigned threads = 4;
  // An idle keep-alive connection holds stop() up to this long.
  std::chrono::seconds keep_alive_timeout{1};
};

class SnapshotEndpoint {
 public:
  // Binds and serves on a thread of its own. Throws std::runtime_error when it cannot bind.
  explicit SnapshotEndpoint(std::shared_ptr<FrameProvider> provider, SnapshotEndpointConfig config = {});
  ~SnapshotEndpoint();  // stop()
  SnapshotEndpoint(const SnapshotEndpoint&) = delete;
  SnapshotEndpoint& operator=(const SnapshotEndpoint&) = delete;

  int port() const;
  // http://<host>:<port><path>
  std::string url(std::string_view path = "/snapshot.png") const;

  // For requests from now on; a hanging request is released (and answered as the new fault
  // says) when the fault changes. Thread-safe.
  void set_fault(SnapshotFault fault);
  // Every answer waits this long first, as a slow camera or network would. Thread-safe.
  void set_delay(std::chrono::milliseconds delay);

  // Releases waiting requests (they answer 503), closes the listener and returns once the
  // serving thread has ended. Idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushmog::sim::cell
