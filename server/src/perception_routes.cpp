// The JSON part is read first: it is cheap, and it holds the deadline, which covers perception
// as it covers planning (perception cannot be interrupted, so the deadline is checked before
// and after it). perception_ms is measured here, around decoding and perceiving: perception is
// pure, like the planner.
#include "perception_routes.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>

#include "deadline.hpp"
#include "pushmog/api/perceived_scene.hpp"
#include "pushmog/api/perception_json.hpp"
#include "pushmog/api/perception_request.hpp"
#include "pushmog/server/problem.hpp"

namespace pushmog::server {
namespace {

using Clock = std::chrono::steady_clock;

std::span<const std::uint8_t> bytes_of(const std::string& text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

struct Perceived {
  api::PerceivedScene scene;
  nlohmann::ordered_json answer;
  Deadline deadline;
  double seconds;
};

Perceived perceive(const ImageParts& parts, const ImageLimitsConfig& limits, Received received) {
  const api::PerceptionRequest request =
      parts.request ? api::parse_perception_request_text(*parts.request, limits.request)
                    : api::parse_perception_request(nlohmann::json::object(), limits.request);
  const Deadline deadline(request.scene.deadline, received);
  deadline.check();
  const Clock::time_point start = Clock::now();
  const perception::ColourImage image = perception::decode_colour_image(bytes_of(parts.image), limits.decoded);
  std::optional<perception::DepthImage> depth;
  if (parts.depth) depth = perception::decode_depth_image(bytes_of(*parts.depth), limits.decoded);
  perception::Perception seen =
      perception::perceive(image, depth ? &*depth : nullptr, request.calibration, request.options);
  api::PerceivedScene scene = api::perceived_scene(request, std::move(seen), limits.request);
  const std::chrono::duration<double> elapsed = Clock::now() - start;
  deadline.check();
  nlohmann::ordered_json answer =
      api::perceived_scene_to_json(scene, {image.width, image.height, elapsed.count() * 1e3});
  return {std::move(scene), std::move(answer), deadline, elapsed.count()};
}

}  // namespace

ImageAnswer answer_perceive(const ImageParts& parts, const ImageLimitsConfig& limits, Received received) {
  const Perceived perceived = perceive(parts, limits, received);
  return {answer_text(perceived.answer), perceived.seconds};
}

ImageAnswer answer_plan_image(const ImageParts& parts, const ImageLimitsConfig& limits, Received received) {
  Perceived perceived = perceive(parts, limits, received);
  nlohmann::ordered_json answer = plan_answer(perceived.scene.request, perceived.deadline);
  answer["perceived_scene"] = std::move(perceived.answer);
  return {answer_text(answer), perceived.seconds};
}

}  // namespace pushmog::server
