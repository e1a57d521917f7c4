#include "request_body.hpp"

namespace pushmog::client {

std::string_view media_type(ImageType type) { return type == ImageType::jpeg ? "image/jpeg" : "image/png"; }

namespace detail {
namespace {

bool takes_deadline(const nlohmann::json& body, std::optional<std::chrono::milliseconds> deadline) {
  return deadline && body.is_object() && !body.contains("deadline_ms");
}

}  // namespace

std::string json_body_text(const nlohmann::json& body, std::optional<std::chrono::milliseconds> deadline) {
  if (!takes_deadline(body, deadline)) return body.dump();
  nlohmann::json with_deadline = body;
  with_deadline["deadline_ms"] = deadline->count();
  return with_deadline.dump();
}

std::string render_body_text(const nlohmann::json& body, std::optional<std::chrono::milliseconds> deadline) {
  const auto perceived = body.is_object() ? body.find("perceived_scene") : body.end();
  if (perceived == body.end() || !perceived->is_object() || !body.contains("steps")) {
    return json_body_text(body, deadline);
  }
  if (!takes_deadline(*perceived, deadline)) return body.dump();
  nlohmann::json with_deadline = body;
  with_deadline["perceived_scene"]["deadline_ms"] = deadline->count();
  return with_deadline.dump();
}

httplib::MultipartFormDataItems image_parts(const ImageInput& input,
                                            std::optional<std::chrono::milliseconds> deadline) {
  const bool jpeg = input.image_type == ImageType::jpeg;
  httplib::MultipartFormDataItems parts{
      {"image", input.image, jpeg ? "image.jpg" : "image.png", std::string(media_type(input.image_type))}};
  if (input.depth) parts.push_back({"depth", *input.depth, "depth.png", "image/png"});
  if (input.request || deadline) {
    parts.push_back({"request", json_body_text(input.request.value_or(nlohmann::json::object()), deadline), "",
                     "application/json"});
  }
  return parts;
}

}  // namespace detail
}  // namespace pushmog::client
