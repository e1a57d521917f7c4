// The service's Prometheus metrics: requests by route, method and status, a latency histogram
// per route, a histogram of perception's time per route, the requests refused as overloaded per
// route, the requests in flight and the build.
// Rendered as text exposition format 0.0.4.
// Thread-safe: every request thread records into one registry.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace pushmog::server {

class MetricsRegistry {
 public:
  // Upper bounds of the latency buckets (seconds): from a fast health check to a huge scene.
  static std::vector<double> default_buckets();

  explicit MetricsRegistry(std::string version, std::vector<double> buckets = default_buckets());

  // `route` and `method` must come from small fixed sets (route templates, known methods):
  // every distinct label value is a time series kept for the life of the process.
  void count_request(std::string_view route, std::string_view method, int status);
  void observe_duration(std::string_view route, double seconds);
  // Decoding and perceiving an image request's image, seconds.
  void observe_perception(std::string_view route, double seconds);
  // A planning or perception request refused (429) because --max-inflight were being worked on.
  void count_overloaded(std::string_view route);
  void request_started();
  void request_finished();

  std::string render() const;

 private:
  struct Histogram {
    std::vector<std::uint64_t> counts;  // per bucket, not cumulative; one more for +Inf
    double sum = 0.0;
    std::uint64_t count = 0;
  };
  using Histograms = std::map<std::string, Histogram, std::less<>>;

  void observe(Histograms& histograms, std::string_view route, double seconds);
  void render_histograms(std::string& text, std::string_view name, std::string_view help,
                         const Histograms& histograms) const;

  std::string version_;
  std::vector<double> buckets_;
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, std::uint64_t> requests_;
  Histograms durations_;
  Histograms perception_;
  std::map<std::string, std::uint64_t, std::less<>> overloaded_;
  std::int64_t in_flight_ = 0;
};

// Counts a request in flight for the life of the guard.
class InFlight {
 public:
  explicit InFlight(MetricsRegistry& metrics) : metrics_(metrics) { metrics_.request_started(); }
  ~InFlight() { metrics_.request_finished(); }
  InFlight(const InFlight&) = delete;
  InFlight& operator=(const InFlight&) = delete;

 private:
  MetricsRegistry& metrics_;
};

}  // namespace pushmog::server
