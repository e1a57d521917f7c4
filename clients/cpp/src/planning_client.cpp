#include "pushmog/client/planning_client.hpp"

#include <httplib.h>

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

#include "pushmog/client/retry_policy.hpp"
#include "render_target.hpp"
#include "request_body.hpp"
#include "request_ids.hpp"
#include "response.hpp"

namespace pushmog::client {
namespace {

constexpr const char* kJsonType = "application/json";
constexpr std::string_view kProblemType = "application/problem+json";

ClientOptions validated(ClientOptions options) {
  validate(options);
  return options;
}

}  // namespace

struct PlanningClient::Impl {
  using Send = std::function<httplib::Result(httplib::Client&, const std::string& path, const httplib::Headers&)>;

  explicit Impl(ClientOptions client_options)
      : options(validated(std::move(client_options))),
        url(parse_base_url(options.base_url)),
        origin("http://" + url.host + ":" + std::to_string(url.port)),
        http(url.host, url.port) {
    // Nagle's algorithm with delayed ACKs costs a POST 40-60 ms on loopback.
    http.set_tcp_nodelay(true);
    // No kept-alive connection between calls: an idle one holds a server worker thread.
    http.set_keep_alive(false);
    http.set_connection_timeout(options.connect_timeout);
    http.set_read_timeout(options.read_timeout);
    http.set_write_timeout(options.write_timeout);
    if (options.bearer_token) http.set_bearer_token_auth(*options.bearer_token);
  }

  // One call: attempts until an answer that is not retried, or until the retries are used up.
  // With `retry_statuses` false only transport failures are retried (an answer is the answer).
  httplib::Response exchange(const std::string& path, const Send& send, bool retry_statuses,
                             const std::string& accept = kJsonType) {
    last_request_id = ids.next();
    last_attempts = 0;
    const httplib::Headers headers{{"X-Request-ID", last_request_id}, {"Accept", accept}};
    std::optional<std::chrono::seconds> retry_after;
    for (int retry = 0;; ++retry) {
      if (retry > 0) std::this_thread::sleep_for(retry_delay(options, retry, retry_after));
      ++last_attempts;
      httplib::Result result = send(http, path, headers);
      const bool may_retry = retry < options.retries;
      if (!result) {
        if (!may_retry) throw TransportError(httplib::to_string(result.error()), origin + path);
        retry_after.reset();
        continue;
      }
      if (retry_statuses && may_retry && is_retryable_status(result->status)) {
        retry_after = detail::parse_retry_after(result->get_header_value("Retry-After"));
        continue;
      }
      return std::move(result.value());
    }
  }

  httplib::Response post_json(const std::string& path, const nlohmann::json& body) {
    return post_json_text(path, detail::json_body_text(body, options.deadline), kJsonType);
  }

  httplib::Response post_json_text(const std::string& path, const std::string& text, const std::string& accept) {
    return exchange(
        path,
        [&text](httplib::Client& client, const std::string& target, const httplib::Headers& headers) {
          return client.Post(target.c_str(), headers, text, kJsonType);
        },
        true, accept);
  }

  nlohmann::json post_image(const std::string& path, const ImageInput& image) {
    const httplib::MultipartFormDataItems parts = detail::image_parts(image, options.deadline);
    return detail::json_answer(exchange(
        path,
        [&parts](httplib::Client& client, const std::string& target, const httplib::Headers& headers) {
          return client.Post(target.c_str(), headers, parts);
        },
        true));
  }

  httplib::Response get(const std::string& path, bool retry_statuses) {
    return exchange(
        path,
        [](httplib::Client& client, const std::string& target, const httplib::Headers& headers) {
          return client.Get(target.c_str(), headers);
        },
        retry_statuses);
  }

  ClientOptions options;
  BaseUrl url;
  std::string origin;  // for error messages
  httplib::Client http;
  detail::RequestIds ids;
  std::string last_request_id;
  int last_attempts = 0;
};

PlanningClient::PlanningClient(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
PlanningClient::~PlanningClient() = default;
PlanningClient::PlanningClient(PlanningClient&&) noexcept = default;
PlanningClient& PlanningClient::operator=(PlanningClient&&) noexcept = default;

nlohmann::json PlanningClient::plan(const nlohmann::json& scene_request) {
  return detail::json_answer(impl_->post_json("/v1/plan", scene_request));
}

nlohmann::json PlanningClient::plan(const ImageInput& image) { return impl_->post_image("/v1/plan", image); }

nlohmann::json PlanningClient::perceive(const ImageInput& image) { return impl_->post_image("/v1/perceive", image); }

nlohmann::json PlanningClient::post(std::string_view path, const nlohmann::json& body) {
  if (!path.starts_with('/')) throw std::invalid_argument("path \"" + std::string(path) + "\" must start with /");
  return detail::json_answer(impl_->post_json(std::string(path), body));
}

Rendering PlanningClient::render(const nlohmann::json& body, RenderFormat format,
                                 std::optional<double> pixels_per_metre) {
  const std::string_view drawing = media_type(format);
  const std::string accept = std::string(drawing) + ", " + std::string(kProblemType);
  return detail::rendering_answer(
      impl_->post_json_text(detail::render_target(format, pixels_per_metre),
                            detail::render_body_text(body, impl_->options.deadline), accept),
      drawing);
}

bool PlanningClient::ready() { return impl_->get("/readyz", false).status == 200; }

nlohmann::json PlanningClient::version() { return detail::json_answer(impl_->get("/v1/version", true)); }

const std::string& PlanningClient::last_request_id() const { return impl_->last_request_id; }

int PlanningClient::last_attempts() const { return impl_->last_attempts; }

}  // namespace pushmog::client
