#include "pushmog/sim/cell/snapshot_endpoint.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <httplib.h>

namespace pushmog::sim::cell {

namespace {

// Long and odd enough never to occur inside a PNG by chance.
constexpr std::string_view kBoundary = "pushmog-snapshot-5f0c2e9a7b3d41c8";
// A corrupt image keeps its PNG signature and header, so that it fails as a damaged frame
// from a failing sensor or link does, not as something that is no image at all.
constexpr std::size_t kIntactPrefix = 64;

std::string as_text(const std::vector<std::uint8_t>& bytes) { return {bytes.begin(), bytes.end()}; }

void corrupt(std::string& image) {
  for (std::size_t i = kIntactPrefix; i < image.size(); ++i) image[i] = static_cast<char>(~image[i]);
}

void add_part(std::string& body, std::string_view name, const std::string& png) {
  body += "--";
  body += kBoundary;
  body += "\r\nContent-Type: image/png\r\nContent-Disposition: inline; name=\"";
  body += name;
  body += "\"\r\n\r\n";
  body += png;
  body += "\r\n";
}

}  // namespace

struct SnapshotEndpoint::Impl {
  enum class Body { colour, depth, both };

  Impl(std::shared_ptr<FrameProvider> p, SnapshotEndpointConfig c) : provider(std::move(p)), config(std::move(c)) {}

  // Applies the delay and a hang; false when the endpoint is stopping.
  bool wait_for_turn() {
    std::unique_lock lock(mutex);
    if (!changed.wait_for(lock, delay, [&] { return stopping; })) {
      changed.wait(lock, [&] { return stopping || fault != SnapshotFault::hang; });
    }
    return !stopping;
  }

  void answer(Body body, httplib::Response& response) {
    response.set_header("Cache-Control", "no-store");
    if (!wait_for_turn()) return plain(response, 503, "camera endpoint stopping");
    const SnapshotFault now = current_fault();
    if (now == SnapshotFault::fail) return plain(response, 503, "camera failure (injected)");
    std::shared_ptr<const CameraFrame> frame;
    try {
      frame = provider->frame();
    } catch (const std::exception& e) {
      return plain(response, 500, std::string("frame provider failed: ") + e.what());
    }
    if (!frame) return plain(response, 500, "frame provider gave no frame");
    if (body == Body::depth && !frame->depth) return plain(response, 404, "this camera has no depth");

    std::string colour = body == Body::depth ? std::string() : as_text(perception::encode_png(frame->colour));
    std::string depth = body != Body::colour && frame->depth ? as_text(perception::encode_png(*frame->depth)) : "";
    if (now == SnapshotFault::corrupt) {
      corrupt(colour);
      corrupt(depth);
    }
    if (body == Body::colour) return response.set_content(colour, "image/png");
    if (body == Body::depth) return response.set_content(depth, "image/png");
    std::string multipart;
    add_part(multipart, "image", colour);
    if (frame->depth) add_part(multipart, "depth", depth);
    multipart += "--" + std::string(kBoundary) + "--\r\n";
    response.set_content(multipart, "multipart/mixed; boundary=" + std::string(kBoundary));
  }

  SnapshotFault current_fault() {
    std::lock_guard lock(mutex);
    return fault;
  }

  static void plain(httplib::Response& response, int status, const std::string& text) {
    response.status = status;
    response.set_content(text + "\n", "text/plain");
  }

  std::shared_ptr<FrameProvider> provider;
  SnapshotEndpointConfig config;
  httplib::Server http;
  int port = 0;
  std::thread serving;
  std::atomic<bool> listening{false};

  std::mutex mutex;
  std::condition_variable changed;
  SnapshotFault fault = SnapshotFault::none;
  std::chrono::milliseconds delay{0};
  bool stopping = false;
};

SnapshotEndpoint::SnapshotEndpoint(std::shared_ptr<FrameProvider> provider, SnapshotEndpointConfig config)
    : impl_(std::make_unique<Impl>(std::move(provider), std::move(config))) {
  Impl& impl = *impl_;
  const unsigned threads = std::max(1u, impl.config.threads);
  // Debian's httplib is compiled: its pool size and timeouts are set at run time.
  impl.http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  impl.http.set_keep_alive_timeout(impl.config.keep_alive_timeout.count());
  impl.http.set_tcp_nodelay(true);
  impl.http.Get("/snapshot.png", [&impl](const httplib::Request&, httplib::Response& response) {
    impl.answer(Impl::Body::colour, response);
  });
  impl.http.Get("/depth.png", [&impl](const httplib::Request&, httplib::Response& response) {
    impl.answer(Impl::Body::depth, response);
  });
  impl.http.Get("/snapshot", [&impl](const httplib::Request&, httplib::Response& response) {
    impl.answer(Impl::Body::both, response);
  });
  impl.port = impl.config.port == 0 ? impl.http.bind_to_any_port(impl.config.host)
                                    : (impl.http.bind_to_port(impl.config.host, impl.config.port) ? impl.config.port
                                                                                                    : -1);
  if (impl.port <= 0) {
    throw std::runtime_error("camera endpoint cannot listen on " + impl.config.host + ":" +
                             std::to_string(impl.config.port));
  }
  impl.listening = true;
  impl.serving = std::thread([&impl] {
    impl.http.listen_after_bind();
    impl.listening = false;
  });
}

SnapshotEndpoint::~SnapshotEndpoint() { stop(); }

int SnapshotEndpoint::port() const { return impl_->port; }

std::string SnapshotEndpoint::url(std::string_view path) const {
  return "http://" + impl_->config.host + ":" + std::to_string(impl_->port) + std::string(path);
}

void SnapshotEndpoint::set_fault(SnapshotFault fault) {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->fault = fault;
  }
  impl_->changed.notify_all();
}

void SnapshotEndpoint::set_delay(std::chrono::milliseconds delay) {
  std::lock_guard lock(impl_->mutex);
  impl_->delay = delay;
}

void SnapshotEndpoint::stop() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->changed.notify_all();
  // httplib's stop() does nothing before its listener runs (and must be called once): wait
  // for it to run, then stop it.
  bool stopped = false;
  while (impl_->listening) {
    if (!stopped && impl_->http.is_running()) {
      impl_->http.stop();
      stopped = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (impl_->serving.joinable()) impl_->serving.join();
}

}  // namespace pushmog::sim::cell
