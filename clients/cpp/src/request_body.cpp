#include "request_body.hpp"

namespace pushmog::client {

std::string_view media_type(ImageType type) { return type == ImageType::jpeg ? "image/jpeg" : "image/png"; }

namespace detail {

std::string json_body_text(const nlohmann::json& body, std::optional<std::chrono::milliseconds> deadline) {
  if (!deadline || !body.is_object() || body.contains("deadline_ms")) return body.dump();
  nlohmann::json with_deadline = body;
  with_deadline["deadline_ms"] = deadline->count();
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
