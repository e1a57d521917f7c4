#include "pushmog/server/metrics_registry.hpp"

#include <algorithm>
#include <charconv>
#include <utility>

namespace pushmog::server {
namespace {

// Label values: backslash, double quote and newline are escaped (exposition format 0.0.4).
std::string label_value(std::string_view text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    if (c == '\\') {
      escaped += "\\\\";
    } else if (c == '"') {
      escaped += "\\\"";
    } else if (c == '\n') {
      escaped += "\\n";
    } else {
      escaped += c;
    }
  }
  return escaped;
}

// Shortest fixed-point text that reads back as the same double: "0.0005" rather than "5e-04".
std::string number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::vector<double> MetricsRegistry::default_buckets() {
  return {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0};
}

MetricsRegistry::MetricsRegistry(std::string version, std::vector<double> buckets)
    : version_(std::move(version)), buckets_(std::move(buckets)) {
  std::sort(buckets_.begin(), buckets_.end());
}

void MetricsRegistry::count_request(std::string_view route, std::string_view method, int status) {
  const std::lock_guard lock(mutex_);
  ++requests_[{std::string(route), std::string(method), status}];
}

void MetricsRegistry::observe_duration(std::string_view route, double seconds) {
  observe(durations_, route, seconds);
}

void MetricsRegistry::observe_perception(std::string_view route, double seconds) {
  observe(perception_, route, seconds);
}

void MetricsRegistry::observe(Histograms& histograms, std::string_view route, double seconds) {
  const std::lock_guard lock(mutex_);
  auto found = histograms.find(route);
  if (found == histograms.end()) {
    found = histograms.emplace(std::string(route), Histogram{std::vector<std::uint64_t>(buckets_.size() + 1, 0)})
                .first;
  }
  Histogram& histogram = found->second;
  const auto bucket = std::lower_bound(buckets_.begin(), buckets_.end(), seconds) - buckets_.begin();
  ++histogram.counts[static_cast<std::size_t>(bucket)];
  histogram.sum += seconds;
  ++histogram.count;
}

void MetricsRegistry::count_overloaded(std::string_view route) {
  const std::lock_guard lock(mutex_);
  auto found = overloaded_.find(route);
  if (found == overloaded_.end()) found = overloaded_.emplace(std::string(route), 0).first;
  ++found->second;
}

void MetricsRegistry::request_started() {
  const std::lock_guard lock(mutex_);
  ++in_flight_;
}

void MetricsRegistry::request_finished() {
  const std::lock_guard lock(mutex_);
  --in_flight_;
}

std::string MetricsRegistry::render() const {
  const std::lock_guard lock(mutex_);
  std::string text;
  text += "# HELP pushmog_http_requests_total HTTP requests answered, by route, method and status.\n";
  text += "# TYPE pushmog_http_requests_total counter\n";
  for (const auto& [key, count] : requests_) {
    const auto& [route, method, status] = key;
    text += "pushmog_http_requests_total{route=\"" + label_value(route) + "\",method=\"" + label_value(method) +
            "\",status=\"" + std::to_string(status) + "\"} " + std::to_string(count) + "\n";
  }
  render_histograms(text, "pushmog_http_request_duration_seconds", "Time from a request's headers to its answer.",
                    durations_);
  render_histograms(text, "pushmog_perception_duration_seconds",
                    "Time an image request's image took to decode and perceive.", perception_);
  text += "# HELP pushmog_http_overloaded_total Requests refused (429) because --max-inflight were worked on.\n";
  text += "# TYPE pushmog_http_overloaded_total counter\n";
  for (const auto& [route, count] : overloaded_) {
    text += "pushmog_http_overloaded_total{route=\"" + label_value(route) + "\"} " + std::to_string(count) + "\n";
  }
  text += "# HELP pushmog_http_requests_in_flight HTTP requests being handled now.\n";
  text += "# TYPE pushmog_http_requests_in_flight gauge\n";
  text += "pushmog_http_requests_in_flight " + std::to_string(in_flight_) + "\n";
  text += "# HELP pushmog_build_info The running build; the value is always 1.\n";
  text += "# TYPE pushmog_build_info gauge\n";
  text += "pushmog_build_info{version=\"" + label_value(version_) + "\"} 1\n";
  return text;
}

void MetricsRegistry::render_histograms(std::string& text, std::string_view name, std::string_view help,
                                        const Histograms& histograms) const {
  const std::string family(name);
  text += "# HELP " + family + " " + std::string(help) + "\n";
  text += "# TYPE " + family + " histogram\n";
  for (const auto& [route, histogram] : histograms) {
    const std::string labels = "route=\"" + label_value(route) + "\"";
    std::uint64_t cumulative = 0;
    for (std::size_t k = 0; k <= buckets_.size(); ++k) {
      cumulative += histogram.counts[k];
      const std::string le = k < buckets_.size() ? number(buckets_[k]) : "+Inf";
      text += family + "_bucket{" + labels + ",le=\"" + le + "\"} " + std::to_string(cumulative) + "\n";
    }
    text += family + "_sum{" + labels + "} " + number(histogram.sum) + "\n";
    text += family + "_count{" + labels + "} " + std::to_string(histogram.count) + "\n";
  }
}

}  // namespace pushmog::server
