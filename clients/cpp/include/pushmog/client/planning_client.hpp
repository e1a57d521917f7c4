// The C++ client of pushmog-server: typed calls over its HTTP/JSON routes, with request ids,
// retries and RFC 9457 problems as exceptions (see clients/cpp/README.md).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "pushmog/client/client_options.hpp"
#include "pushmog/client/errors.hpp"
#include "pushmog/client/image_input.hpp"
#include "pushmog/client/rendering.hpp"

namespace pushmog::client {

// Not thread-safe: one owner thread calls it (the id and attempt count of the last call are
// state of the client). Give each thread a client of its own; they are cheap, since no
// connection is kept between calls.
//
// Every call sends one X-Request-ID, the same on each of its retries, and throws
// TransportError, ProblemError or UnexpectedResponse once its attempts are used up.
class PlanningClient {
 public:
  // Throws std::invalid_argument for bad options (see validate()).
  explicit PlanningClient(ClientOptions options = {});
  ~PlanningClient();
  PlanningClient(PlanningClient&&) noexcept;
  PlanningClient& operator=(PlanningClient&&) noexcept;

  // POST /v1/plan of a scene request: the plan.
  nlohmann::json plan(const nlohmann::json& scene_request);
  // POST /v1/plan of an image: the plan of the perceived scene, with it as `perceived_scene`.
  nlohmann::json plan(const ImageInput& image);
  // POST /v1/perceive: the perceived scene, in the form of a scene request.
  nlohmann::json perceive(const ImageInput& image);
  // POST of a JSON body to another route (/v1/clusters, /v1/pushes, /v1/grasps): its answer.
  nlohmann::json post(std::string_view path, const nlohmann::json& body);
  // POST /v1/render: a drawing of a plan. `body` is a scene request (planned, then drawn), a
  // scene request with the plan to draw as `plan`, or a plan answer of an image (drawn over its
  // `perceived_scene`). `pixels_per_metre` (SVG user units and PNG pixels per table metre) is the
  // service's default when absent; throws std::invalid_argument, before anything is sent, when
  // it is not finite.
  Rendering render(const nlohmann::json& body, RenderFormat format = RenderFormat::svg,
                   std::optional<double> pixels_per_metre = std::nullopt);

  // GET /readyz answered 200. Any other answer (503 while the replica shuts down) is false and
  // is not retried; a TransportError still throws.
  bool ready();
  // GET /v1/version.
  nlohmann::json version();

  // The X-Request-ID of the last call (empty before the first), to find it in the server's log.
  const std::string& last_request_id() const;
  // How many attempts the last call made, retries included.
  int last_attempts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushmog::client
